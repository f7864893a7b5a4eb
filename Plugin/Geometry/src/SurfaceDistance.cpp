#include "be/SurfaceDistance.h"

#include "MeshOps.h"
#include "Progress.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <emmintrin.h>
#include <atomic>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

namespace be {

namespace {

enum Feature : uint8_t { kFace = 0, kV0, kV1, kV2, kE01, kE12, kE20 };

struct Tri {
  float a[3], ab[3], ac[3]; // exact differences of float points are not guaranteed, so the
  uint32_t degenerate;      // query recomputes in double from these (4 MB per 100k triangles)
};

struct Node {
  float lo[3], hi[3]; ///< world box (for building)
  /// Oriented box the queries test: frame n (the triangles' mean normal), u, v = n x u, and
  /// the extents of the node's points along each; the world axes where the normals disagree.
  float n[3], u[3];
  float elo[3], ehi[3];
  uint32_t first; ///< leaf: first triangle; internal: left child (right = first + 1)
  uint32_t count; ///< leaf: triangle count; internal: 0
};

/// Four children per node, their bounds side by side for SSE (the binary tree collapsed:
/// half the depth, one cache-friendly test for four boxes and slabs).
struct alignas(16) QNode {
  float nx[4], ny[4], nz[4], ux[4], uy[4], uz[4];
  float lon[4], hin[4], lou[4], hiu[4], lov[4], hiv[4];
  int32_t child[4]; ///< >= 0: QNode; < 0: leaf -(first * 8 + count) - 1; kEmpty: unused
};
constexpr int32_t kEmpty = std::numeric_limits<int32_t>::min();

template <typename T>
inline T dot3(const T* a, const T* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

template <typename T>
inline T segment2(const T* p, const T* a, const T* d, T* q)
{
  const T w[3] = { p[0] - a[0], p[1] - a[1], p[2] - a[2] };
  const T dd = dot3(d, d);
  T t = dd > 0 ? dot3(w, d) / dd : T(0);
  t = t < 0 ? T(0) : (t > 1 ? T(1) : t);
  T s = 0;
  for (int k = 0; k < 3; ++k) {
    q[k] = a[k] + t * d[k];
    s += (p[k] - q[k]) * (p[k] - q[k]);
  }
  return s;
}

/// Closest point on a triangle (Ericson, Real-Time Collision Detection 5.1.5), with the
/// Voronoi feature it lies on; squared distance returned.
template <typename T>
inline T closestOnTriangle(const T* p, const Tri& t, T* q, uint8_t& feature)
{
  const T a[3] = { T(t.a[0]), T(t.a[1]), T(t.a[2]) };
  const T ab[3] = { T(t.ab[0]), T(t.ab[1]), T(t.ab[2]) };
  const T ac[3] = { T(t.ac[0]), T(t.ac[1]), T(t.ac[2]) };
  if (t.degenerate) {
    // A sliver with no area: its three edges.
    const T b[3] = { a[0] + ab[0], a[1] + ab[1], a[2] + ab[2] };
    const T bc[3] = { ac[0] - ab[0], ac[1] - ab[1], ac[2] - ab[2] };
    T q1[3], q2[3];
    T best = segment2(p, a, ab, q);
    feature = kE01;
    const T s2 = segment2(p, b, bc, q1);
    if (s2 < best) {
      best = s2;
      std::copy(q1, q1 + 3, q);
      feature = kE12;
    }
    const T s3 = segment2(p, a, ac, q2);
    if (s3 < best) {
      best = s3;
      std::copy(q2, q2 + 3, q);
      feature = kE20;
    }
    return best;
  }
  const T ap[3] = { p[0] - a[0], p[1] - a[1], p[2] - a[2] };
  const T d1 = dot3(ab, ap), d2 = dot3(ac, ap);
  auto set = [&](T u, T v, uint8_t f) {
    for (int k = 0; k < 3; ++k) {
      q[k] = a[k] + u * ab[k] + v * ac[k];
    }
    feature = f;
  };
  if (d1 <= 0 && d2 <= 0) {
    set(0, 0, kV0);
  } else {
    const T bp[3] = { ap[0] - ab[0], ap[1] - ab[1], ap[2] - ab[2] };
    const T d3 = dot3(ab, bp), d4 = dot3(ac, bp);
    if (d3 >= 0 && d4 <= d3) {
      set(1, 0, kV1);
    } else {
      const T vc = d1 * d4 - d3 * d2;
      if (vc <= 0 && d1 >= 0 && d3 <= 0) {
        set(d1 / (d1 - d3), 0, kE01);
      } else {
        const T cp[3] = { ap[0] - ac[0], ap[1] - ac[1], ap[2] - ac[2] };
        const T d5 = dot3(ab, cp), d6 = dot3(ac, cp);
        if (d6 >= 0 && d5 <= d6) {
          set(0, 1, kV2);
        } else {
          const T vb = d5 * d2 - d1 * d6;
          if (vb <= 0 && d2 >= 0 && d6 <= 0) {
            set(0, d2 / (d2 - d6), kE20);
          } else {
            const T va = d3 * d6 - d5 * d4;
            if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
              const T w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
              set(1 - w, w, kE12);
            } else {
              const T denom = T(1) / (va + vb + vc);
              set(vb * denom, vc * denom, kFace);
            }
          }
        }
      }
    }
  }
  T s = 0;
  for (int k = 0; k < 3; ++k) {
    s += (p[k] - q[k]) * (p[k] - q[k]);
  }
  return s;
}

} // namespace

struct SurfaceDistance::Impl {
  TriangleMesh mesh;             // merged and oriented
  std::vector<Tri> tris;         // in BVH leaf order
  std::vector<std::array<float, 4>> planes; // unit normal and offset per leaf-order triangle (zero for slivers)
  std::vector<uint32_t> leafOf;  // leaf-order triangle -> (first << 3 | count) of its leaf
  std::vector<uint32_t> triId;   // leaf order -> mesh triangle
  std::vector<Node> nodes;   // binary tree (leaves referenced by the QNodes)
  std::vector<QNode> qnodes; // the 4-wide tree the queries walk
  std::vector<std::array<float, 3>> faceN, vertexN;
  std::vector<std::array<std::array<float, 3>, 3>> edgeN; // per mesh triangle: ab, bc, ca
  bool isSigned = false;
  std::string whyUnsigned, orientation;

  void build();
  int32_t collapse(uint32_t binary);
  double query(const double* p, uint32_t& hint) const;
};

namespace {
void setEmpty(QNode& q, int i)
{
  q.nx[i] = 1;
  q.ny[i] = q.nz[i] = 0;
  q.uy[i] = 1;
  q.ux[i] = q.uz[i] = 0;
  q.lon[i] = q.lou[i] = q.lov[i] = std::numeric_limits<float>::max();
  q.hin[i] = q.hiu[i] = q.hiv[i] = -std::numeric_limits<float>::max();
}
void setChild(QNode& q, int i, const Node& n)
{
  q.nx[i] = n.n[0];
  q.ny[i] = n.n[1];
  q.nz[i] = n.n[2];
  q.ux[i] = n.u[0];
  q.uy[i] = n.u[1];
  q.uz[i] = n.u[2];
  q.lon[i] = n.elo[0];
  q.hin[i] = n.ehi[0];
  q.lou[i] = n.elo[1];
  q.hiu[i] = n.ehi[1];
  q.lov[i] = n.elo[2];
  q.hiv[i] = n.ehi[2];
}
} // namespace

int32_t SurfaceDistance::Impl::collapse(uint32_t b)
{
  std::vector<uint32_t> kids{ nodes[b].first, nodes[b].first + 1 };
  while (kids.size() < 4) {
    // open the internal child with the largest box
    int pick = -1;
    double area = -1;
    for (size_t i = 0; i < kids.size(); ++i) {
      const Node& n = nodes[kids[i]];
      if (n.count) {
        continue;
      }
      const double dx = n.hi[0] - n.lo[0], dy = n.hi[1] - n.lo[1], dz = n.hi[2] - n.lo[2];
      const double a = dx * dy + dy * dz + dz * dx;
      if (a > area) {
        area = a;
        pick = int(i);
      }
    }
    if (pick < 0) {
      break;
    }
    const uint32_t open = kids[size_t(pick)];
    kids[size_t(pick)] = nodes[open].first;
    kids.push_back(nodes[open].first + 1);
  }
  const int32_t self = int32_t(qnodes.size());
  qnodes.push_back(QNode{});
  for (int i = 0; i < 4; ++i) {
    QNode& q = qnodes[size_t(self)];
    if (size_t(i) >= kids.size()) {
      setEmpty(q, i);
      q.child[i] = kEmpty;
      continue;
    }
    const Node& n = nodes[kids[size_t(i)]];
    setChild(q, i, n);
    q.child[i] = n.count ? -int32_t(n.first * 8 + n.count) - 1 : 0; // internal: filled below
  }
  for (int i = 0; i < int(kids.size()); ++i) {
    if (!nodes[kids[size_t(i)]].count) {
      const int32_t c = collapse(kids[size_t(i)]);
      qnodes[size_t(self)].child[i] = c;
    }
  }
  return self;
}

void SurfaceDistance::Impl::build()
{
  const size_t nt = mesh.numTriangles();
  if (nt >= (size_t(1) << 27)) {
    throw GeometryError("the surface has more than 2^27 triangles");
  }
  std::vector<std::array<float, 6>> box(nt);
  std::vector<std::array<float, 3>> cen(nt);
  for (size_t t = 0; t < nt; ++t) {
    for (int k = 0; k < 3; ++k) {
      float lo = std::numeric_limits<float>::max(), hi = -lo;
      for (int c = 0; c < 3; ++c) {
        const float x = mesh.points[3 * size_t(mesh.triangles[3 * t + c]) + k];
        lo = std::min(lo, x);
        hi = std::max(hi, x);
      }
      box[t][k] = lo;
      box[t][3 + k] = hi;
      cen[t][k] = 0.5f * (lo + hi);
    }
  }
  std::vector<uint32_t> idx(nt);
  std::iota(idx.begin(), idx.end(), 0u);
  // Leaves of up to four triangles; built with an explicit job stack so that a node's two
  // children occupy consecutive slots.
  nodes.clear();
  nodes.reserve(2 * nt / 3 + 8);
  struct Job {
    uint32_t node;
    size_t b, e;
  };
  std::vector<Job> jobs{ { 0, 0, nt } };
  nodes.push_back(Node{});
  while (!jobs.empty()) {
    const Job j = jobs.back();
    jobs.pop_back();
    Node n;
    float clo[3], chi[3];
    for (int k = 0; k < 3; ++k) {
      n.lo[k] = clo[k] = std::numeric_limits<float>::max();
      n.hi[k] = chi[k] = -std::numeric_limits<float>::max();
    }
    for (size_t i = j.b; i < j.e; ++i) {
      for (int k = 0; k < 3; ++k) {
        n.lo[k] = std::min(n.lo[k], box[idx[i]][k]);
        n.hi[k] = std::max(n.hi[k], box[idx[i]][3 + k]);
        clo[k] = std::min(clo[k], cen[idx[i]][k]);
        chi[k] = std::max(chi[k], cen[idx[i]][k]);
      }
    }
    if (j.e - j.b <= 4) {
      n.first = uint32_t(j.b);
      n.count = uint32_t(j.e - j.b);
      nodes[j.node] = n;
      continue;
    }
    // Binned surface-area heuristic (16 bins per axis): tighter boxes than a median split,
    // hence fewer nodes a distance query cannot rule out.
    constexpr int kBins = 16;
    double bestCost = std::numeric_limits<double>::max();
    int axis = -1, split = 0;
    auto area = [](const float* lo, const float* hi) {
      const double dx = hi[0] - lo[0], dy = hi[1] - lo[1], dz = hi[2] - lo[2];
      return dx < 0 ? 0.0 : dx * dy + dy * dz + dz * dx;
    };
    for (int k = 0; k < 3; ++k) {
      const float extent = chi[k] - clo[k];
      if (!(extent > 0)) {
        continue;
      }
      struct Bin {
        float lo[3], hi[3];
        size_t n = 0;
      } bins[kBins];
      for (auto& b : bins) {
        for (int c = 0; c < 3; ++c) {
          b.lo[c] = std::numeric_limits<float>::max();
          b.hi[c] = -std::numeric_limits<float>::max();
        }
      }
      const float scale = kBins / extent;
      for (size_t i = j.b; i < j.e; ++i) {
        const int bi = std::min(kBins - 1, int((cen[idx[i]][k] - clo[k]) * scale));
        Bin& b = bins[bi];
        ++b.n;
        for (int c = 0; c < 3; ++c) {
          b.lo[c] = std::min(b.lo[c], box[idx[i]][c]);
          b.hi[c] = std::max(b.hi[c], box[idx[i]][3 + c]);
        }
      }
      // sweep: right-side areas, then left
      double rightArea[kBins];
      size_t rightN[kBins];
      float lo[3], hi[3];
      for (int c = 0; c < 3; ++c) {
        lo[c] = std::numeric_limits<float>::max();
        hi[c] = -std::numeric_limits<float>::max();
      }
      size_t cnt = 0;
      for (int bi = kBins - 1; bi > 0; --bi) {
        for (int c = 0; c < 3; ++c) {
          lo[c] = std::min(lo[c], bins[bi].lo[c]);
          hi[c] = std::max(hi[c], bins[bi].hi[c]);
        }
        cnt += bins[bi].n;
        rightArea[bi] = area(lo, hi);
        rightN[bi] = cnt;
      }
      for (int c = 0; c < 3; ++c) {
        lo[c] = std::numeric_limits<float>::max();
        hi[c] = -std::numeric_limits<float>::max();
      }
      cnt = 0;
      for (int bi = 0; bi + 1 < kBins; ++bi) {
        for (int c = 0; c < 3; ++c) {
          lo[c] = std::min(lo[c], bins[bi].lo[c]);
          hi[c] = std::max(hi[c], bins[bi].hi[c]);
        }
        cnt += bins[bi].n;
        if (cnt == 0 || rightN[bi + 1] == 0) {
          continue;
        }
        const double cost = area(lo, hi) * double(cnt) + rightArea[bi + 1] * double(rightN[bi + 1]);
        if (cost < bestCost) {
          bestCost = cost;
          axis = k;
          split = bi + 1;
        }
      }
    }
    size_t m;
    if (axis >= 0) {
      const float scale = kBins / (chi[axis] - clo[axis]);
      const float c0 = clo[axis];
      const int ax = axis, sp = split;
      m = size_t(std::partition(idx.begin() + long(j.b), idx.begin() + long(j.e), [&](uint32_t x) {
            return std::min(kBins - 1, int((cen[x][ax] - c0) * scale)) < sp;
          }) - idx.begin());
    } else {
      m = j.b; // all centroids coincide
    }
    if (m == j.b || m == j.e) {
      // no useful split: the median of the longest axis
      axis = 0;
      for (int k = 1; k < 3; ++k) {
        if (chi[k] - clo[k] > chi[axis] - clo[axis]) {
          axis = k;
        }
      }
      m = j.b + (j.e - j.b) / 2;
      std::nth_element(idx.begin() + long(j.b), idx.begin() + long(m), idx.begin() + long(j.e),
        [&](uint32_t x, uint32_t y) { return cen[x][axis] < cen[y][axis]; });
    }
    n.first = uint32_t(nodes.size());
    n.count = 0;
    nodes[j.node] = n;
    nodes.push_back(Node{});
    nodes.push_back(Node{});
    jobs.push_back({ n.first + 1, m, j.e });
    jobs.push_back({ n.first, j.b, m });
  }
  tris.resize(nt);
  planes.resize(nt);
  triId = idx;
  // Oriented boxes, bottom-up (children follow their parent in the node array): the mean
  // normal of a node's triangles (signed area sum) as one axis where the normals agree (a
  // near-planar patch: the box is then as thin as the patch, which is what makes points near
  // a medial axis cheap), the world axes where they do not.
  std::vector<std::array<double, 3>> nsum(nodes.size(), { 0, 0, 0 });
  std::vector<double> asum(nodes.size(), 0.0);
  for (size_t k = nodes.size(); k-- > 0;) {
    Node& n = nodes[k];
    if (n.count) {
      for (uint32_t i = n.first; i < n.first + n.count; ++i) {
        const int64_t* v = &mesh.triangles[3 * size_t(idx[i])];
        double e1[3], e2[3];
        for (int c = 0; c < 3; ++c) {
          e1[c] = double(mesh.points[3 * v[1] + c]) - mesh.points[3 * v[0] + c];
          e2[c] = double(mesh.points[3 * v[2] + c]) - mesh.points[3 * v[0] + c];
        }
        const double cr[3] = { e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0] };
        for (int c = 0; c < 3; ++c) {
          nsum[k][size_t(c)] += cr[c];
        }
        asum[k] += std::sqrt(dot3(cr, cr));
      }
    } else {
      for (int c = 0; c < 3; ++c) {
        nsum[k][size_t(c)] = nsum[n.first][size_t(c)] + nsum[n.first + 1][size_t(c)];
      }
      asum[k] = asum[n.first] + asum[n.first + 1];
    }
  }
  std::vector<std::pair<uint32_t, uint32_t>> range(nodes.size());
  for (size_t k = nodes.size(); k-- > 0;) {
    const Node& n = nodes[k];
    range[k] = n.count ? std::make_pair(n.first, n.first + n.count)
                       : std::make_pair(range[n.first].first, range[n.first + 1].second);
  }
  for (size_t k = 0; k < nodes.size(); ++k) {
    Node& n = nodes[k];
    const double l = std::sqrt(dot3(nsum[k].data(), nsum[k].data()));
    float N[3] = { 1, 0, 0 }, U[3] = { 0, 1, 0 };
    if (l > 0.5 * asum[k] && l > 0) {
      for (int c = 0; c < 3; ++c) {
        N[c] = float(nsum[k][size_t(c)] / l);
      }
      // u: the world axis least aligned with n, made orthogonal to it
      int a = 0;
      for (int c = 1; c < 3; ++c) {
        if (std::abs(N[c]) < std::abs(N[a])) {
          a = c;
        }
      }
      double uu[3] = { 0, 0, 0 };
      uu[a] = 1;
      const double dn = N[a];
      for (int c = 0; c < 3; ++c) {
        uu[c] -= dn * N[c];
      }
      const double ul = std::sqrt(dot3(uu, uu));
      for (int c = 0; c < 3; ++c) {
        U[c] = float(uu[c] / ul);
      }
    }
    // v exactly as the query computes it, in float
    const float V[3] = { N[1] * U[2] - N[2] * U[1], N[2] * U[0] - N[0] * U[2], N[0] * U[1] - N[1] * U[0] };
    const float* F[3] = { N, U, V };
    double lo[3], hi[3];
    for (int c = 0; c < 3; ++c) {
      lo[c] = std::numeric_limits<double>::max();
      hi[c] = -lo[c];
    }
    double mag = 1.0;
    for (uint32_t i = range[k].first; i < range[k].second; ++i) {
      const int64_t* v = &mesh.triangles[3 * size_t(idx[i])];
      for (int c = 0; c < 3; ++c) {
        const float* q = &mesh.points[3 * size_t(v[c])];
        for (int ax = 0; ax < 3; ++ax) {
          const double h = double(F[ax][0]) * q[0] + double(F[ax][1]) * q[1] + double(F[ax][2]) * q[2];
          lo[ax] = std::min(lo[ax], h);
          hi[ax] = std::max(hi[ax], h);
        }
        mag = std::max({ mag, std::abs(double(q[0])), std::abs(double(q[1])), std::abs(double(q[2])) });
      }
    }
    // Padded for float rounding of the projections (query points may be far away: the
    // bound then errs a little low, never high, within the padding).
    const double pad = 4e-7 * mag;
    for (int c = 0; c < 3; ++c) {
      n.n[c] = N[c];
      n.u[c] = U[c];
      n.elo[c] = float(lo[c] - pad);
      n.ehi[c] = float(hi[c] + pad);
    }
  }
  qnodes.clear();
  if (nodes[0].count) {
    // a single leaf: a root whose only child is that leaf
    qnodes.push_back(QNode{});
    QNode& q = qnodes[0];
    setChild(q, 0, nodes[0]);
    q.child[0] = -int32_t(nodes[0].first * 8 + nodes[0].count) - 1;
    for (int i = 1; i < 4; ++i) {
      setEmpty(q, i);
      q.child[i] = kEmpty;
    }
  } else {
    collapse(0);
  }
  leafOf.assign(nt, 0);
  for (const Node& n : nodes) {
    if (n.count) {
      for (uint32_t i = n.first; i < n.first + n.count; ++i) {
        leafOf[i] = n.first * 8 + n.count;
      }
    }
  }
  for (size_t i = 0; i < nt; ++i) {
    const int64_t* v = &mesh.triangles[3 * size_t(idx[i])];
    Tri& t = tris[i];
    const float* A = &mesh.points[3 * size_t(v[0])];
    const float* B = &mesh.points[3 * size_t(v[1])];
    const float* C = &mesh.points[3 * size_t(v[2])];
    double ab[3], ac[3];
    for (int k = 0; k < 3; ++k) {
      t.a[k] = A[k];
      ab[k] = double(B[k]) - A[k];
      ac[k] = double(C[k]) - A[k];
      t.ab[k] = float(ab[k]);
      t.ac[k] = float(ac[k]);
    }
    const double cr[3] = { ab[1] * ac[2] - ab[2] * ac[1], ab[2] * ac[0] - ab[0] * ac[2], ab[0] * ac[1] - ab[1] * ac[0] };
    const double l2 = std::max(dot3(ab, ab), dot3(ac, ac));
    t.degenerate = !(dot3(cr, cr) > 1e-12 * l2 * l2);
    const double cl = std::sqrt(dot3(cr, cr));
    std::array<float, 4>& pl = planes[i];
    if (t.degenerate || !(cl > 0)) {
      pl = { 0, 0, 0, 0 };
    } else {
      for (int k = 0; k < 3; ++k) {
        pl[size_t(k)] = float(cr[k] / cl);
      }
      // offset from the float normal, padded so that rounding never overstates the bound
      const double off = double(pl[0]) * A[0] + double(pl[1]) * A[1] + double(pl[2]) * A[2];
      pl[3] = float(off);
    }
  }
}

double SurfaceDistance::Impl::query(const double* p, uint32_t& hint) const
{
  // Nodes are skipped when they cannot beat the best by more than kSlack (mm): the result is
  // within kSlack of the exact distance (the requirement is 0.05 mm), and the many nearly equidistant triangles seen from a medial axis need not
  // all be visited.
  constexpr double kSlack = 0.02;
  double best = std::numeric_limits<double>::max(), bq[3] = { 0, 0, 0 };
  float thr = std::numeric_limits<float>::max();
  auto setBest = [&](double d2) {
    best = d2;
    const double r = std::sqrt(d2) - kSlack;
    thr = r > 0 ? float(r * r) : 0.f;
  };
  uint8_t f = 0, bf = 0;
  uint32_t bt = 0;
  // Points come in polyline order: the previous point's closest triangle and its leaf give a
  // tight first bound, so the walk below visits little beyond what proves it.
  // Candidates are screened in float (rounding ~1e-5 mm here, far below kSlack); the winner
  // is recomputed in double below.
  const float pf[3] = { float(p[0]), float(p[1]), float(p[2]) };
  float qf[3];
  auto testLeaf = [&](uint32_t first, uint32_t count) {
    for (uint32_t i = first; i < first + count; ++i) {
      const std::array<float, 4>& pl = planes[i];
      const float h = pl[0] * pf[0] + pl[1] * pf[1] + pl[2] * pf[2] - pl[3];
      if (double(h) * h >= best) {
        continue; // the triangle's plane is already farther than the best
      }
      const float d = closestOnTriangle(pf, tris[i], qf, f);
      if (d < best) {
        setBest(d);
        bt = i;
        bf = f;
      }
    }
  };
  uint32_t hintLeaf = std::numeric_limits<uint32_t>::max();
  if (hint < tris.size()) {
    hintLeaf = leafOf[hint];
    testLeaf(hintLeaf >> 3, hintLeaf & 7u);
  }
  struct Item {
    int32_t node;
    float d;
  };
  Item stack[256];
  int sp = 0;
  stack[sp++] = { 0, 0.f };
  const __m128 px = _mm_set1_ps(float(p[0])), py = _mm_set1_ps(float(p[1])), pz = _mm_set1_ps(float(p[2]));
  const __m128 zero = _mm_setzero_ps();
  alignas(16) float d4[4];
  while (sp > 0) {
    const Item it = stack[--sp];
    if (it.d >= thr) {
      continue;
    }
    if (it.node < 0) {
      const uint32_t code = uint32_t(-(it.node + 1));
      if (code != hintLeaf) {
        testLeaf(code >> 3, code & 7u);
      }
      continue;
    }
    const QNode& Q = qnodes[size_t(it.node)];
    // Distance to each child's oriented box: along n, u and v = n x u, how far p's
    // projection lies outside the child's extent.
    const __m128 nx = _mm_load_ps(Q.nx), ny = _mm_load_ps(Q.ny), nz = _mm_load_ps(Q.nz);
    const __m128 ux = _mm_load_ps(Q.ux), uy = _mm_load_ps(Q.uy), uz = _mm_load_ps(Q.uz);
    const __m128 vx = _mm_sub_ps(_mm_mul_ps(ny, uz), _mm_mul_ps(nz, uy));
    const __m128 vy = _mm_sub_ps(_mm_mul_ps(nz, ux), _mm_mul_ps(nx, uz));
    const __m128 vz = _mm_sub_ps(_mm_mul_ps(nx, uy), _mm_mul_ps(ny, ux));
    const __m128 hn = _mm_add_ps(_mm_add_ps(_mm_mul_ps(nx, px), _mm_mul_ps(ny, py)), _mm_mul_ps(nz, pz));
    const __m128 hu = _mm_add_ps(_mm_add_ps(_mm_mul_ps(ux, px), _mm_mul_ps(uy, py)), _mm_mul_ps(uz, pz));
    const __m128 hv = _mm_add_ps(_mm_add_ps(_mm_mul_ps(vx, px), _mm_mul_ps(vy, py)), _mm_mul_ps(vz, pz));
    const __m128 dn = _mm_add_ps(_mm_max_ps(_mm_sub_ps(_mm_load_ps(Q.lon), hn), zero), _mm_max_ps(_mm_sub_ps(hn, _mm_load_ps(Q.hin)), zero));
    const __m128 du = _mm_add_ps(_mm_max_ps(_mm_sub_ps(_mm_load_ps(Q.lou), hu), zero), _mm_max_ps(_mm_sub_ps(hu, _mm_load_ps(Q.hiu)), zero));
    const __m128 dv = _mm_add_ps(_mm_max_ps(_mm_sub_ps(_mm_load_ps(Q.lov), hv), zero), _mm_max_ps(_mm_sub_ps(hv, _mm_load_ps(Q.hiv)), zero));
    _mm_store_ps(d4, _mm_add_ps(_mm_add_ps(_mm_mul_ps(dn, dn), _mm_mul_ps(du, du)), _mm_mul_ps(dv, dv)));
    // push the live children farthest first, so the nearest is taken next
    int order[4], live = 0;
    for (int i = 0; i < 4; ++i) {
      if (Q.child[i] == kEmpty || !(d4[i] < thr)) {
        continue;
      }
      int j = live++;
      while (j > 0 && d4[order[j - 1]] < d4[i]) {
        order[j] = order[j - 1];
        --j;
      }
      order[j] = i;
    }
    for (int k = 0; k < live; ++k) {
      stack[sp++] = { Q.child[order[k]], d4[order[k]] };
    }
  }
  hint = bt;
  if (bt >= tris.size()) {
    return std::sqrt(best);
  }
  best = closestOnTriangle(p, tris[bt], bq, bf);
  const double d = std::sqrt(best);
  if (!isSigned || d == 0) {
    return d;
  }
  // Sign from the pseudonormal of the closest feature.
  const uint32_t t = triId[bt];
  const int64_t* v = &mesh.triangles[3 * size_t(t)];
  const float* N;
  switch (bf) {
    case kFace: N = faceN[t].data(); break;
    case kV0: N = vertexN[size_t(v[0])].data(); break;
    case kV1: N = vertexN[size_t(v[1])].data(); break;
    case kV2: N = vertexN[size_t(v[2])].data(); break;
    case kE01: N = edgeN[t][0].data(); break;
    case kE12: N = edgeN[t][1].data(); break;
    default: N = edgeN[t][2].data(); break;
  }
  const double s = (p[0] - bq[0]) * N[0] + (p[1] - bq[1]) * N[1] + (p[2] - bq[2]) * N[2];
  return s < 0 ? -d : d;
}

SurfaceDistance::SurfaceDistance(const MeshView& surface)
  : impl_(new Impl)
{
  Impl& I = *impl_;
  if (!surface.points || !surface.triangles || surface.numTriangles == 0) {
    throw GeometryError("the surface has no triangles");
  }
  for (size_t i = 0; i < 3 * surface.numTriangles; ++i) {
    if (surface.triangles[i] < 0 || size_t(surface.triangles[i]) >= surface.numPoints) {
      throw GeometryError("the surface has a triangle with a point index out of range");
    }
  }
  for (size_t i = 0; i < 3 * surface.numPoints; ++i) {
    if (!std::isfinite(surface.points[i])) {
      throw GeometryError("the surface has non-finite (NaN or infinite) points");
    }
  }
  I.mesh = detail::mergeCoincidentPoints(surface);
  if (I.mesh.numTriangles() == 0) {
    throw GeometryError("the surface has only degenerate triangles");
  }
  const detail::EdgeTopology topo = detail::edgeTopology(I.mesh.triangles);
  if (!topo.closedManifold()) {
    std::ostringstream s;
    s << "the surface is not closed";
    if (topo.boundaryEdges) {
      s << " (" << topo.boundaryEdges << " boundary edges";
      s << (topo.nonManifoldEdges ? ", " : ")");
    }
    if (topo.nonManifoldEdges) {
      s << (topo.boundaryEdges ? "" : " (") << topo.nonManifoldEdges << " edges shared by more than two triangles)";
    }
    s << ": distances are unsigned";
    I.whyUnsigned = s.str();
  } else {
    bool ok = true;
    if (topo.misorientedEdges) {
      ok = detail::orientConsistently(I.mesh);
      I.orientation = "the surface's triangles were not consistently oriented and have been reoriented";
    }
    if (ok && detail::signedVolume(I.mesh.points.data(), I.mesh.triangles.data(), I.mesh.numTriangles()) < 0) {
      for (size_t t = 0; t < I.mesh.numTriangles(); ++t) {
        std::swap(I.mesh.triangles[3 * t + 1], I.mesh.triangles[3 * t + 2]);
      }
      I.orientation = "the surface's normals pointed inward and have been flipped";
    }
    if (ok) {
      I.isSigned = true;
    } else {
      I.whyUnsigned = "the surface cannot be oriented consistently: distances are unsigned";
    }
  }
  I.build();
  if (!I.isSigned) {
    return;
  }
  // Pseudonormals: faces, edges (sum of the two faces), vertices (angle-weighted).
  const size_t nt = I.mesh.numTriangles(), np = I.mesh.numPoints();
  I.faceN.resize(nt);
  I.edgeN.resize(nt);
  std::vector<std::array<double, 3>> vn(np, { 0, 0, 0 });
  const float* P = I.mesh.points.data();
  for (size_t t = 0; t < nt; ++t) {
    const int64_t* v = &I.mesh.triangles[3 * t];
    double e[3][3];
    for (int c = 0; c < 3; ++c) {
      for (int k = 0; k < 3; ++k) {
        e[c][k] = double(P[3 * v[(c + 1) % 3] + k]) - P[3 * v[c] + k];
      }
    }
    double n[3] = { e[0][1] * -e[2][2] - e[0][2] * -e[2][1], e[0][2] * -e[2][0] - e[0][0] * -e[2][2],
      e[0][0] * -e[2][1] - e[0][1] * -e[2][0] };
    const double l = std::sqrt(dot3(n, n));
    for (int k = 0; k < 3; ++k) {
      n[k] = l > 0 ? n[k] / l : 0;
      I.faceN[t][size_t(k)] = float(n[k]);
    }
    for (int c = 0; c < 3; ++c) {
      // interior angle at corner c between edges c->c+1 and c->c-1
      const double* u = e[c];
      const double w[3] = { -e[(c + 2) % 3][0], -e[(c + 2) % 3][1], -e[(c + 2) % 3][2] };
      const double cu = std::sqrt(dot3(u, u)), cw = std::sqrt(dot3(w, w));
      const double ang = cu > 0 && cw > 0 ? std::acos(std::max(-1.0, std::min(1.0, dot3(u, w) / (cu * cw)))) : 0.0;
      for (int k = 0; k < 3; ++k) {
        vn[size_t(v[c])][size_t(k)] += ang * n[k];
      }
    }
  }
  I.vertexN.resize(np);
  for (size_t i = 0; i < np; ++i) {
    for (int k = 0; k < 3; ++k) {
      I.vertexN[i][size_t(k)] = float(vn[i][size_t(k)]);
    }
  }
  // Edge pseudonormals through the sorted edge list.
  struct HE {
    int64_t lo, hi;
    uint32_t t;
    uint8_t e;
    bool operator<(const HE& o) const { return lo != o.lo ? lo < o.lo : hi < o.hi; }
  };
  std::vector<HE> he;
  he.reserve(3 * nt);
  for (size_t t = 0; t < nt; ++t) {
    for (int c = 0; c < 3; ++c) {
      const int64_t a = I.mesh.triangles[3 * t + c], b = I.mesh.triangles[3 * t + (c + 1) % 3];
      he.push_back({ std::min(a, b), std::max(a, b), uint32_t(t), uint8_t(c) });
    }
  }
  std::sort(he.begin(), he.end());
  for (size_t i = 0; i + 1 < he.size(); i += 2) {
    const HE& x = he[i];
    const HE& y = he[i + 1];
    for (int k = 0; k < 3; ++k) {
      const float s = I.faceN[x.t][size_t(k)] + I.faceN[y.t][size_t(k)];
      I.edgeN[x.t][x.e][size_t(k)] = s;
      I.edgeN[y.t][y.e][size_t(k)] = s;
    }
  }
}

SurfaceDistance::~SurfaceDistance() = default;

bool SurfaceDistance::isSigned() const { return impl_->isSigned; }
const std::string& SurfaceDistance::unsignedReason() const { return impl_->whyUnsigned; }
const std::string& SurfaceDistance::orientationNote() const { return impl_->orientation; }
size_t SurfaceDistance::numTriangles() const { return impl_->mesh.numTriangles(); }

double SurfaceDistance::distance(const double p[3]) const
{
  if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  uint32_t hint = std::numeric_limits<uint32_t>::max();
  return impl_->query(p, hint);
}

void SurfaceDistance::distances(const float* pts, size_t n, float* out, const ProgressCallback& cb) const
{
  detail::Progress prog(cb);
  std::atomic<size_t> done{ 0 };
  const size_t grain = 4096;
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, grain), [&](const tbb::blocked_range<size_t>& r) {
    if (prog.aborted()) {
      return;
    }
    uint32_t hint = std::numeric_limits<uint32_t>::max();
    for (size_t i = r.begin(); i < r.end(); ++i) {
      const double p[3] = { pts[3 * i], pts[3 * i + 1], pts[3 * i + 2] };
      if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) {
        out[i] = std::numeric_limits<float>::quiet_NaN();
        continue;
      }
      out[i] = float(impl_->query(p, hint));
    }
    const size_t d = done += r.size();
    prog.update(double(d) / double(n));
  });
  prog.check();
}

} // namespace be
