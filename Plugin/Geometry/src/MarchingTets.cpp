// Marching tetrahedra on a sparse level set. Kuhn's split of each cube into six tetrahedra
// around the main diagonal conforms across neighbouring cubes, so the surface is the zero set
// of one piecewise-linear function on a tetrahedral mesh: closed, 2-manifold and free of
// self-intersections by construction (any placement of the vertices strictly inside their
// edges keeps that: each tetrahedron holds its own planar-or-skew patch, and patches meet
// only on shared faces). Marching cubes' ambiguous faces cannot occur.
#include "VdbHull.h"

#include "MeshOps.h"

#include <openvdb/tools/Interpolation.h>
#include <openvdb/tools/VolumeToMesh.h>

#include <array>
#include <cmath>
#include <limits>
#include <unordered_map>

namespace be {
namespace detail {

namespace {

constexpr int kKeyBits = 20; // per axis, offset binary
constexpr int64_t kKeyHalf = int64_t(1) << (kKeyBits - 1);

/// Tetrahedra as cube-corner codes (bit 0: +x, bit 1: +y, bit 2: +z), each a monotone path
/// 000 -> 111; every edge therefore runs from a corner to a componentwise larger one.
constexpr int kTets[6][4] = { { 0, 1, 3, 7 }, { 0, 1, 5, 7 }, { 0, 2, 3, 7 }, { 0, 2, 6, 7 },
  { 0, 4, 5, 7 }, { 0, 4, 6, 7 } };

struct Corner {
  std::array<int, 3> g; // grid coordinate
  float v;
};

inline uint64_t edgeKey(const std::array<int, 3>& lo, int offsetCode)
{
  uint64_t k = 0;
  for (int a = 0; a < 3; ++a) {
    k = (k << kKeyBits) | uint64_t(int64_t(lo[a]) + kKeyHalf);
  }
  return (k << 3) | uint64_t(offsetCode);
}

struct Builder {
  TriangleMesh& mesh;
  double h;
  std::unordered_map<uint64_t, int64_t> index;

  // Vertex on the tetrahedron edge between corners (codes ca < cb in the subset order).
  int64_t vertex(const std::array<int, 3>& base, int ca, int cb, float va, float vb)
  {
    std::array<int, 3> lo{ base[0] + (ca & 1), base[1] + ((ca >> 1) & 1), base[2] + ((ca >> 2) & 1) };
    const uint64_t key = edgeKey(lo, cb & ~ca);
    auto it = index.emplace(key, int64_t(mesh.points.size() / 3));
    if (it.second) {
      double t = double(va) / (double(va) - double(vb));
      t = std::min(0.99, std::max(0.01, t));
      for (int a = 0; a < 3; ++a) {
        const double d = double(((cb >> a) & 1) - ((ca >> a) & 1));
        mesh.points.push_back(float((lo[a] + t * d) * h));
      }
    }
    return it.first->second;
  }
};

inline std::array<double, 3> mid(const std::array<int, 3>& a, const std::array<int, 3>& b)
{
  return { 0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.5 * (a[2] + b[2]) };
}
inline std::array<double, 3> sub(const std::array<double, 3>& a, const std::array<double, 3>& b)
{
  return { a[0] - b[0], a[1] - b[1], a[2] - b[2] };
}
inline std::array<double, 3> cross(const std::array<double, 3>& a, const std::array<double, 3>& b)
{
  return { a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0] };
}
inline double dot(const std::array<double, 3>& a, const std::array<double, 3>& b)
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

} // namespace

void marchingTetrahedra(const openvdb::FloatGrid& sdf, TriangleMesh& mesh, Progress* prog)
{
  const double h = sdf.voxelSize()[0];
  Builder b{ mesh, h, {} };
  auto acc = sdf.getConstAccessor();
  const openvdb::CoordBBox box = sdf.evalActiveVoxelBoundingBox();
  for (int a = 0; a < 3; ++a) {
    if (box.min()[a] - 1 < -kKeyHalf || box.max()[a] + 1 >= kKeyHalf) {
      throw GeometryError("the volume spans more than 2^19 voxels from the origin: use a larger voxel size");
    }
  }
  const size_t leafCount = sdf.tree().leafCount();
  size_t leafNo = 0;
  for (auto leaf = sdf.tree().cbeginLeaf(); leaf; ++leaf, ++leafNo) {
    if (prog && (leafNo & 255) == 0) {
      prog->report(double(leafNo) / double(std::max<size_t>(1, leafCount)));
    }
    for (auto it = leaf->cbeginValueOn(); it; ++it) {
      const openvdb::Coord c = it.getCoord();
      Corner k[8];
      int inside = 0;
      for (int code = 0; code < 8; ++code) {
        k[code].g = { c[0] + (code & 1), c[1] + ((code >> 1) & 1), c[2] + ((code >> 2) & 1) };
        k[code].v = code == 0 ? *it : acc.getValue(openvdb::Coord(k[code].g[0], k[code].g[1], k[code].g[2]));
        inside += k[code].v < 0 ? 1 : 0;
      }
      if (inside == 0 || inside == 8) {
        continue;
      }
      const std::array<int, 3> base{ c[0], c[1], c[2] };
      for (const auto& tet : kTets) {
        int in[4], out[4], ni = 0, no = 0;
        for (int q = 0; q < 4; ++q) {
          (k[tet[q]].v < 0 ? in[ni++] : out[no++]) = tet[q];
        }
        if (ni == 0 || no == 0) {
          continue;
        }
        // Vertex on the edge between an inside and an outside corner, in subset order.
        auto vtx = [&](int ci, int co) {
          return ci < co ? b.vertex(base, ci, co, k[ci].v, k[co].v) : b.vertex(base, co, ci, k[co].v, k[ci].v);
        };
        auto emit = [&](int64_t x, int64_t y, int64_t z) { mesh.triangles.insert(mesh.triangles.end(), { x, y, z }); };
        if (ni == 1 || no == 1) {
          // One corner alone on its side: a triangle across its three edges. Orientation from
          // the edge midpoints (exact, independent of where the vertices sit on the edges).
          const int lone = ni == 1 ? in[0] : out[0];
          const int* others = ni == 1 ? out : in;
          std::array<double, 3> m[3];
          for (int q = 0; q < 3; ++q) {
            m[q] = mid(k[lone].g, k[others[q]].g);
          }
          const auto n = cross(sub(m[1], m[0]), sub(m[2], m[0]));
          const std::array<double, 3> lg{ double(k[lone].g[0]), double(k[lone].g[1]), double(k[lone].g[2]) };
          double s = dot(n, sub(m[0], lg)); // > 0: normal points away from the lone corner
          if (ni == 3) {
            s = -s; // the lone corner is outside: the normal must point toward it
          }
          int64_t v0 = vtx(ni == 1 ? lone : others[0], ni == 1 ? others[0] : lone);
          int64_t v1 = vtx(ni == 1 ? lone : others[1], ni == 1 ? others[1] : lone);
          int64_t v2 = vtx(ni == 1 ? lone : others[2], ni == 1 ? others[2] : lone);
          if (s > 0) {
            emit(v0, v1, v2);
          } else {
            emit(v0, v2, v1);
          }
        } else {
          // Two and two: the quad cycle (in0,out0) (in0,out1) (in1,out1) (in1,out0).
          const int A = in[0], B = in[1], C = out[0], D = out[1];
          std::array<double, 3> m[4] = { mid(k[A].g, k[C].g), mid(k[A].g, k[D].g), mid(k[B].g, k[D].g),
            mid(k[B].g, k[C].g) };
          std::array<double, 3> n{ 0, 0, 0 };
          for (int q = 0; q < 4; ++q) {
            const auto cq = cross(m[q], m[(q + 1) % 4]);
            n = { n[0] + cq[0], n[1] + cq[1], n[2] + cq[2] };
          }
          const auto dir = sub(mid(k[C].g, k[D].g), mid(k[A].g, k[B].g));
          int64_t q4[4] = { vtx(A, C), vtx(A, D), vtx(B, D), vtx(B, C) };
          if (dot(n, dir) < 0) {
            std::swap(q4[1], q4[3]);
          }
          // Split along the shorter diagonal (better triangles; both splits are valid).
          auto dist2 = [&](int64_t x, int64_t y) {
            double s2 = 0;
            for (int a = 0; a < 3; ++a) {
              const double d = double(mesh.points[3 * x + a]) - mesh.points[3 * y + a];
              s2 += d * d;
            }
            return s2;
          };
          if (dist2(q4[0], q4[2]) <= dist2(q4[1], q4[3])) {
            emit(q4[0], q4[1], q4[2]);
            emit(q4[0], q4[2], q4[3]);
          } else {
            emit(q4[0], q4[1], q4[3]);
            emit(q4[1], q4[2], q4[3]);
          }
        }
      }
    }
  }
}

void extractSurface(const openvdb::FloatGrid& sdf, TriangleMesh& mesh, Progress* prog, bool* fellBack)
{
  if (fellBack) {
    *fellBack = false;
  }
  std::vector<openvdb::Vec3s> pts;
  std::vector<openvdb::Vec3I> tris;
  std::vector<openvdb::Vec4I> quads;
  openvdb::tools::volumeToMesh(sdf, pts, tris, quads, 0.0, 0.0, true);
  if (prog) {
    prog->report(0.5);
  }
  TriangleMesh m;
  m.points.reserve(3 * pts.size());
  for (const auto& p : pts) {
    m.points.insert(m.points.end(), { p[0], p[1], p[2] });
  }
  // OpenVDB orients its polygons toward the inside (negative values): reversed here.
  bool degenerate = false;
  auto put = [&](uint32_t a, uint32_t b, uint32_t c) {
    degenerate = degenerate || a == b || b == c || a == c;
    m.triangles.insert(m.triangles.end(), { int64_t(a), int64_t(c), int64_t(b) });
  };
  for (const auto& t : tris) {
    put(t[0], t[1], t[2]);
  }
  auto d2 = [&](uint32_t a, uint32_t b) {
    const auto d = pts[a] - pts[b];
    return d.lengthSqr();
  };
  for (const auto& q : quads) {
    // the shorter diagonal
    if (d2(q[0], q[2]) <= d2(q[1], q[3])) {
      put(q[0], q[1], q[2]);
      put(q[0], q[2], q[3]);
    } else {
      put(q[0], q[1], q[3]);
      put(q[1], q[2], q[3]);
    }
  }
  // OpenVDB's lists are copied: gone before the checks allocate theirs
  std::vector<openvdb::Vec3s>().swap(pts);
  std::vector<openvdb::Vec3I>().swap(tris);
  std::vector<openvdb::Vec4I>().swap(quads);
  bool ok = !degenerate && m.numTriangles() > 0;
  if (ok) {
    const EdgeTopology topo = edgeTopology(m.triangles);
    ok = topo.closedManifold() && topo.misorientedEdges == 0 && manifoldVertices(m.numPoints(), m.triangles) &&
      countSelfIntersections(m, 1) == 0;
  }
  if (ok) {
    mesh = std::move(m);
    return;
  }
  if (fellBack) {
    *fellBack = true;
  }
  mesh = TriangleMesh();
  marchingTetrahedra(sdf, mesh, nullptr);
}

float sampleWorld(const openvdb::FloatGrid::ConstAccessor& acc, double invH, const float* p)
{
  // openvdb::tools::BoxSampler::sample's arithmetic (the same values), but when the 2x2x2
  // corners lie in one leaf (343 of 512 cells) they are read from its buffer after one probe,
  // not by eight accessor lookups; without a leaf there, they all share one tile value.
  using LeafT = openvdb::FloatTree::LeafNodeType;
  const double x = p[0] * invH, y = p[1] * invH, z = p[2] * invH;
  const openvdb::Coord ijk(int(std::floor(x)), int(std::floor(y)), int(std::floor(z)));
  const double u = x - ijk[0], v = y - ijk[1], w = z - ijk[2];
  float d[2][2][2];
  constexpr int last = int(LeafT::DIM) - 1;
  if ((ijk[0] & last) != last && (ijk[1] & last) != last && (ijk[2] & last) != last) {
    if (const LeafT* leaf = acc.probeConstLeaf(ijk)) {
      const float* b = leaf->buffer().data();
      const openvdb::Index o = LeafT::coordToOffset(ijk);
      constexpr openvdb::Index dx = LeafT::DIM * LeafT::DIM, dy = LeafT::DIM;
      d[0][0][0] = b[o];
      d[0][0][1] = b[o + 1];
      d[0][1][0] = b[o + dy];
      d[0][1][1] = b[o + dy + 1];
      d[1][0][0] = b[o + dx];
      d[1][0][1] = b[o + dx + 1];
      d[1][1][0] = b[o + dx + dy];
      d[1][1][1] = b[o + dx + dy + 1];
    } else {
      const float t = acc.getValue(ijk);
      std::fill(&d[0][0][0], &d[0][0][0] + 8, t);
    }
  } else {
    for (int a = 0; a < 2; ++a) {
      for (int b = 0; b < 2; ++b) {
        for (int c = 0; c < 2; ++c) {
          d[a][b][c] = acc.getValue(ijk.offsetBy(a, b, c));
        }
      }
    }
  }
  auto lerp = [](float a, float b, double t) { return float(a + float((b - a) * t)); };
  return lerp(lerp(lerp(d[0][0][0], d[0][0][1], w), lerp(d[0][1][0], d[0][1][1], w), v),
    lerp(lerp(d[1][0][0], d[1][0][1], w), lerp(d[1][1][0], d[1][1][1], w), v), u);
}

} // namespace detail
} // namespace be
