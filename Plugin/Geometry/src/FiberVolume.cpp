// Fiber rasterization and volume filtering on sparse OpenVDB grids.
//
// Rasterization computes the exact distance from voxel centres to the fiber polylines in a
// band around them: every segment first stamps the voxels it passes through with its own
// (distance^2, segment id), packed in one int64 so that "closer" is integer "smaller"; the
// band is then grown and each voxel repeatedly takes the closest of the segments its 26
// neighbours know (a closest-feature propagation, exact distances to real segments, no
// eikonal approximation). Memory is the band around the fibers, never the bounding box.
//
// Volume filtering works on signed distances: dilating the tubes by c+d voxels is an offset of
// that exact field; eroding by c needs the distance inside the dilated set, which OpenVDB's
// fast sweeping (sdfToSdf) recomputes. The result is a morphological closing by a ball (not
// the diamond that voxel-neighbour erosion gives), united with the tubes themselves.
#include "VdbHull.h"

#include <openvdb/tools/FastSweeping.h>
#include <openvdb/tools/LevelSetUtil.h>
#include <openvdb/tools/Morphology.h>
#include <openvdb/tools/Prune.h>
#include <openvdb/tree/LeafManager.h>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <tbb/partitioner.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <sstream>
#include <unordered_map>

namespace be {
namespace detail {

namespace {

using PackedTree = openvdb::Int64Tree;
constexpr int64_t kNone = std::numeric_limits<int64_t>::max();

inline int64_t pack(double d2, uint32_t id)
{
  const float f = float(d2);
  uint32_t bits;
  std::memcpy(&bits, &f, 4);
  return int64_t((uint64_t(bits) << 32) | id);
}
inline uint32_t idOf(int64_t v) { return uint32_t(uint64_t(v) & 0xffffffffu); }
inline float d2Of(int64_t v)
{
  const uint32_t b = uint32_t(uint64_t(v) >> 32);
  float f;
  std::memcpy(&f, &b, 4);
  return f;
}

inline bool finite3(const float* p) { return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]); }

inline double segDist2(double x, double y, double z, const double* a, const double* b)
{
  const double d0 = b[0] - a[0], d1 = b[1] - a[1], d2 = b[2] - a[2];
  const double w0 = x - a[0], w1 = y - a[1], w2 = z - a[2];
  const double dd = d0 * d0 + d1 * d1 + d2 * d2;
  double t = dd > 0 ? (w0 * d0 + w1 * d1 + w2 * d2) / dd : 0.0;
  t = t < 0 ? 0 : (t > 1 ? 1 : t);
  const double e0 = w0 - t * d0, e1 = w1 - t * d1, e2 = w2 - t * d2;
  return e0 * e0 + e1 * e1 + e2 * e2;
}

/// Segment s runs from fiber vertex s to s+1, or is the single point s of a one-point fiber.
struct Segments {
  const FiberView& f;
  double invH;
  std::vector<uint64_t> pointBits;

  bool isPoint(uint32_t s) const { return (pointBits[s >> 6] >> (s & 63)) & 1u; }
  void get(uint32_t s, double* a, double* b) const
  {
    const float* pa = f.vertex(s);
    const float* pb = isPoint(s) ? pa : f.vertex(size_t(s) + 1);
    for (int k = 0; k < 3; ++k) {
      a[k] = pa[k] * invH;
      b[k] = pb[k] * invH;
    }
  }
  double dist2(const openvdb::Coord& c, uint32_t s) const
  {
    double a[3], b[3];
    get(s, a, b);
    return segDist2(c[0], c[1], c[2], a, b);
  }
};

/// floor() for |x| < 2^31 (grid coordinates are checked to stay below 2^19), without the
/// library call the baseline x86-64 target makes of std::floor.
inline int floorInt(double x)
{
  const int i = int(x);
  return i - (double(i) > x ? 1 : 0);
}

template <typename Acc>
void stampSegment(Acc& acc, uint32_t s, const double* a, const double* b)
{
  const double d[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
  const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  const int n = std::max(1, int(std::ceil(len * 2.0))); // samples at most half a voxel apart
  openvdb::Coord prev(std::numeric_limits<int>::max());
  for (int k = 0; k <= n; ++k) {
    const double t = double(k) / n;
    const openvdb::Coord c(floorInt(a[0] + t * d[0] + 0.5), floorInt(a[1] + t * d[1] + 0.5), floorInt(a[2] + t * d[2] + 0.5));
    if (c == prev) {
      continue;
    }
    prev = c;
    const int64_t v = pack(segDist2(c[0], c[1], c[2], a, b), s);
    if (v < acc.getValue(c)) {
      acc.setValue(c, v);
    }
  }
}

openvdb::math::Transform::Ptr gridTransform(double h)
{
  return openvdb::math::Transform::createLinearTransform(h);
}

/// Closest-segment propagation (Jacobi: every iteration reads the previous one's values).
/// A voxel takes the closest of the segments its 26 neighbours hold. Only neighbours whose
/// value changed in the previous iteration can offer anything new (the others were weighed
/// when they last changed), so an iteration visits the leaves next to a change and, in them,
/// weighs only the changed neighbours: the same result as weighing all 26 every time, with
/// work that shrinks to the moving front (the band's outer layers) after the first passes.
/// The new values wait in per-thread lists (a change is at most a sixth of the band per
/// iteration, in the benchmark bundle) instead of a second value buffer for every leaf.
void sweepClosestSegments(PackedTree& tree, const Segments& seg, int maxIterations, Progress& prog)
{
  using LeafT = PackedTree::LeafNodeType;
  using Mask = std::array<uint64_t, LeafT::SIZE / 64>;
  openvdb::tree::LeafManager<PackedTree> mgr(tree);
  const size_t n = mgr.leafCount();
  if (n == 0) {
    return;
  }
  // the 27 leaves around each leaf (itself included), -1 where there is none
  std::unordered_map<openvdb::Coord, int32_t> index; // OpenVDB provides std::hash<Coord>
  index.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    index.emplace(mgr.leaf(i).origin(), int32_t(i));
  }
  std::vector<std::array<int32_t, 27>> around(n);
  for (size_t i = 0; i < n; ++i) {
    const openvdb::Coord o = mgr.leaf(i).origin();
    for (int k = 0; k < 27; ++k) {
      const auto it = index.find(o + openvdb::Coord(LeafT::DIM * (k / 9 - 1), LeafT::DIM * (k / 3 % 3 - 1), LeafT::DIM * (k % 3 - 1)));
      around[i][size_t(k)] = it == index.end() ? -1 : it->second;
    }
  }
  index.clear();
  // changed[i]: voxels of leaf i whose value changed in the previous iteration; at the start
  // the stamped voxels (every value there is)
  std::vector<Mask> changed(n), next(n);
  std::vector<char> anyChanged(n, 0), anyNext(n, 0);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 16), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t i = r.begin(); i < r.end(); ++i) {
      Mask m{};
      for (auto it = mgr.leaf(i).cbeginValueOn(); it; ++it) {
        if (*it != kNone) {
          m[it.pos() >> 6] |= uint64_t(1) << (it.pos() & 63);
        }
      }
      changed[i] = m;
      anyChanged[i] = std::any_of(m.begin(), m.end(), [](uint64_t b) { return b != 0; });
    }
  });
  struct Change {
    uint32_t leaf;
    uint32_t pos;
    int64_t value;
  };
  tbb::enumerable_thread_specific<std::vector<Change>> changes;
  for (int iter = 0; iter < maxIterations; ++iter) {
    for (auto& list : changes) {
      list.clear();
    }
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 4), [&](const tbb::blocked_range<size_t>& r) {
      if (prog.aborted()) {
        return;
      }
      int64_t pad[10][10][10];
      bool flag[10][10][10];
      std::vector<Change>& list = changes.local();
      for (size_t i = r.begin(); i < r.end(); ++i) {
        next[i] = Mask{};
        anyNext[i] = 0;
        const auto& nb = around[i];
        bool near = false;
        for (int k = 0; k < 27 && !near; ++k) {
          near = nb[size_t(k)] >= 0 && anyChanged[size_t(nb[size_t(k)])];
        }
        if (!near) {
          continue;
        }
        for (int x = -1; x <= 8; ++x) {
          for (int y = -1; y <= 8; ++y) {
            for (int z = -1; z <= 8; ++z) {
              const int k = ((x >> 3) + 1) * 9 + ((y >> 3) + 1) * 3 + ((z >> 3) + 1);
              const int32_t li = nb[size_t(k)];
              const openvdb::Index off = openvdb::Index(((x & 7) << 6) | ((y & 7) << 3) | (z & 7));
              if (li < 0) {
                pad[x + 1][y + 1][z + 1] = kNone;
                flag[x + 1][y + 1][z + 1] = false;
              } else {
                pad[x + 1][y + 1][z + 1] = mgr.leaf(size_t(li)).getValue(off);
                flag[x + 1][y + 1][z + 1] = (changed[size_t(li)][off >> 6] >> (off & 63)) & 1u;
              }
            }
          }
        }
        // dirty[x][y] bit z: some neighbour of local voxel (x, y, z) changed (the flags
        // dilated by one voxel along z, y and x, as bit rows)
        uint16_t rowZ[10][10], rowYZ[10][10];
        for (int x = 0; x < 10; ++x) {
          for (int y = 0; y < 10; ++y) {
            uint16_t b = 0;
            for (int z = 0; z < 10; ++z) {
              b = uint16_t(b | (flag[x][y][z] ? 1u << z : 0u));
            }
            rowZ[x][y] = uint16_t(b | (b << 1) | (b >> 1));
          }
        }
        for (int x = 0; x < 10; ++x) {
          for (int y = 1; y < 9; ++y) {
            rowYZ[x][y] = uint16_t(rowZ[x][y - 1] | rowZ[x][y] | rowZ[x][y + 1]);
          }
        }
        uint16_t dirty[8][8];
        bool anyDirty = false;
        for (int x = 0; x < 8; ++x) {
          for (int y = 0; y < 8; ++y) {
            dirty[x][y] = uint16_t(((rowYZ[x][y + 1] | rowYZ[x + 1][y + 1] | rowYZ[x + 2][y + 1]) >> 1) & 0xffu);
            anyDirty = anyDirty || dirty[x][y] != 0;
          }
        }
        if (!anyDirty) {
          continue;
        }
        const LeafT& L = mgr.leaf(i);
        Mask& out = next[i];
        for (auto it = L.cbeginValueOn(); it; ++it) {
          const openvdb::Index pos = it.pos();
          if (!((dirty[pos >> 6][(pos >> 3) & 7] >> (pos & 7)) & 1u)) {
            continue;
          }
          const openvdb::Coord c = it.getCoord();
          const int x = int(pos >> 6) + 1, y = int((pos >> 3) & 7) + 1, z = int(pos & 7) + 1;
          const int64_t cur = pad[x][y][z];
          int64_t best = cur;
          uint32_t seen[27];
          int ns = 0;
          if (cur != kNone) {
            seen[ns++] = idOf(cur);
          }
          for (int dx = -1; dx <= 1; ++dx) {
            for (int dy = -1; dy <= 1; ++dy) {
              for (int dz = -1; dz <= 1; ++dz) {
                if (!flag[x + dx][y + dy][z + dz]) {
                  continue;
                }
                const int64_t nv = pad[x + dx][y + dy][z + dz];
                if (nv == kNone) {
                  continue;
                }
                const uint32_t id = idOf(nv);
                bool dup = false;
                for (int q = 0; q < ns && !dup; ++q) {
                  dup = seen[q] == id;
                }
                if (dup) {
                  continue;
                }
                seen[ns++] = id;
                best = std::min(best, pack(seg.dist2(c, id), id));
              }
            }
          }
          if (best != cur) {
            list.push_back({ uint32_t(i), uint32_t(pos), best });
            out[pos >> 6] |= uint64_t(1) << (pos & 63);
            anyNext[i] = 1;
          }
        }
      }
    });
    prog.check();
    size_t total = 0;
    for (const auto& list : changes) {
      for (const Change& c : list) {
        mgr.leaf(c.leaf).setValueOnly(openvdb::Index(c.pos), c.value);
      }
      total += list.size();
    }
    changed.swap(next);
    anyChanged.swap(anyNext);
    prog.report(0.35 + 0.3 * double(iter + 1) / double(maxIterations));
    if (total == 0) {
      break;
    }
  }
}

/// The part of the band the closing's fast sweepings need for the surface: the voxels within
/// `inner` voxels (L-infinity: an eroded bit mask) inside, and `outer` voxels outside, the
/// boundary of the dilated set {phi < r voxels}; the rest becomes inactive inside / outside
/// (signed background). The sweeps reach a voxel from the side nearer the iso level, so the
/// values near the closing's zero crossing (about c voxels inside that boundary) do not
/// depend on the voxels left out: within 2 voxels of the surface they equal the whole-band
/// sweep's (VdbStages.ClosingNearTheBoundaryEqualsTheWholeBandSweep); farther away the
/// magnitudes may differ (the signs do not). *bytes: the grids this adds while it runs.
openvdb::FloatGrid::Ptr sweepDomain(const openvdb::FloatGrid& phi, int r, int inner, int outer, size_t* bytes)
{
  const float h = float(phi.voxelSize()[0]);
  const float iso = float(r) * h, far = float(r + outer) * h;
  const float bg = phi.background();
  openvdb::BoolTree deep(phi.tree(), false, openvdb::TopologyCopy());
  {
    openvdb::tree::LeafManager<openvdb::BoolTree> mgr(deep);
    mgr.foreach([&](openvdb::BoolTree::LeafNodeType& leaf, size_t) {
      const auto* src = phi.tree().probeConstLeaf(leaf.origin());
      for (auto it = leaf.beginValueOn(); it; ++it) {
        if (!src || src->getValue(it.pos()) >= iso) {
          it.setValueOff();
        }
      }
    });
  }
  openvdb::tools::erodeActiveValues(deep, inner, openvdb::tools::NN_FACE_EDGE_VERTEX, openvdb::tools::IGNORE_TILES);
  openvdb::FloatGrid::Ptr dom = phi.deepCopy();
  openvdb::tree::LeafManager<openvdb::FloatTree> mgr(dom->tree());
  mgr.foreach([&](openvdb::FloatTree::LeafNodeType& leaf, size_t) {
    const auto* in = deep.probeConstLeaf(leaf.origin());
    for (auto it = leaf.beginValueOn(); it; ++it) {
      if (in && in->isValueOn(it.pos())) {
        leaf.setValueOff(it.pos(), -bg);
      } else if (*it > far) {
        leaf.setValueOff(it.pos(), bg);
      }
    }
  });
  if (bytes) {
    *bytes = size_t(deep.memUsage() + dom->memUsage());
  }
  openvdb::tools::pruneLevelSet(dom->tree());
  return dom;
}

} // namespace

void clampLevelSet(openvdb::FloatGrid& grid, float bg)
{
  openvdb::tree::LeafManager<openvdb::FloatTree> mgr(grid.tree());
  mgr.foreach([bg](openvdb::FloatTree::LeafNodeType& leaf, size_t) {
    float* v = leaf.buffer().data();
    for (openvdb::Index i = 0; i < openvdb::FloatTree::LeafNodeType::SIZE; ++i) {
      v[i] = std::max(-bg, std::min(bg, v[i]));
    }
  });
  openvdb::tools::changeLevelSetBackground(grid.tree(), bg);
}

FiniteBox finiteBox(const FiberView& fibers)
{
  // in parallel: a pass over every point (10M in the benchmark)
  return tbb::parallel_reduce(tbb::blocked_range<size_t>(0, fibers.numVertices(), 1 << 16), FiniteBox(),
    [&](const tbb::blocked_range<size_t>& r, FiniteBox acc) {
      for (size_t v = r.begin(); v < r.end(); ++v) {
        const float* q = fibers.vertex(v);
        if (finite3(q)) {
          for (size_t k = 0; k < 3; ++k) {
            acc.lo[k] = std::min(acc.lo[k], double(q[k]));
            acc.hi[k] = std::max(acc.hi[k], double(q[k]));
          }
        }
      }
      return acc;
    },
    [](FiniteBox x, const FiniteBox& y) {
      for (size_t k = 0; k < 3; ++k) {
        x.lo[k] = std::min(x.lo[k], y.lo[k]);
        x.hi[k] = std::max(x.hi[k], y.hi[k]);
      }
      return x;
    });
}

FiberHullParams resolveHullParams(const FiberView& fibers, const FiberHullParams& in, std::vector<std::string>& warnings)
{
  FiberHullParams p = in;
  auto bad = [](const std::string& s) { throw GeometryError(s); };
  if (std::isnan(p.voxelSize) || std::isinf(p.voxelSize)) {
    bad("VoxelSize is not a finite number");
  }
  if (std::isnan(p.fiberRadius) || std::isinf(p.fiberRadius)) {
    bad("the fiber rasterization radius is not a finite number");
  }
  if (p.closingSteps < 0 || p.closingSteps > 64) {
    bad("ClosingSteps must lie in 0..64 voxels (got " + std::to_string(p.closingSteps) + ")");
  }
  if (p.dilationSteps < 0 || p.dilationSteps > 64) {
    bad("DilationSteps must lie in 0..64 voxels (got " + std::to_string(p.dilationSteps) + ")");
  }
  if (p.smoothingIterations < 0 || p.smoothingIterations > 100000) {
    bad("SmoothingIterations must lie in 0..100000 (got " + std::to_string(p.smoothingIterations) + ")");
  }
  if (p.smoothingIterations > 0 && !(p.smoothingStrength > 0 && p.smoothingStrength <= 1)) {
    std::ostringstream s;
    s << "SmoothingStrength must lie in (0, 1] (got " << p.smoothingStrength << ")";
    bad(s.str());
  }
  if (!(p.voxelSize > 0)) {
    p.voxelSize = automaticVoxelSize(fibers);
  }
  if (!(p.fiberRadius > 0)) {
    p.fiberRadius = p.voxelSize;
  } else if (p.fiberRadius < 0.5 * p.voxelSize) {
    warnings.push_back("the rasterization radius is below half a voxel: thin fibers may fall between voxel centres");
  }
  // Grid coordinates must stay inside the marching-tetrahedra key range (2^19 per axis).
  const FiniteBox box = finiteBox(fibers);
  const bool any = box.any();
  const double lo = any ? std::min({ box.lo[0], box.lo[1], box.lo[2] }) : 0.0;
  const double hi = any ? std::max({ box.hi[0], box.hi[1], box.hi[2] }) : 0.0;
  const double reach = std::max(std::abs(lo), std::abs(hi)) / p.voxelSize +
    p.fiberRadius / p.voxelSize + p.closingSteps + p.dilationSteps + 16;
  if (reach > double(1 << 19)) {
    std::ostringstream s;
    s << "VoxelSize " << p.voxelSize << " mm is too small for fibers reaching " << std::max(std::abs(lo), std::abs(hi))
      << " mm from the origin (at most 2^19 voxels per axis)";
    bad(s.str());
  }
  return p;
}

FiberVolume rasterizeFibers(const FiberView& fibers, const std::vector<int64_t>& fiberIds,
  const FiberHullParams& p, Progress& prog, std::vector<std::string>& warnings, bool narrowClosing)
{
  FiberVolume out;
  const double h = p.voxelSize, invH = 1.0 / h;
  out.voxelSize = h;
  out.radius = p.fiberRadius;
  const size_t nfib = fiberIds.empty() ? fibers.numFibers : fiberIds.size();
  if (fibers.numVertices() >= size_t(std::numeric_limits<uint32_t>::max())) {
    throw GeometryError("more than 2^32 fiber points");
  }
  // Fibers in a spatially coherent order (Morton code of their middle point's leaf): each
  // thread then stamps a compact region, and consecutive fibers hit the same cached leaves.
  // The stamped minimum does not depend on the order.
  std::vector<int64_t> order(nfib);
  {
    std::vector<std::pair<uint64_t, int64_t>> keyed(nfib);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, nfib, 1024), [&](const tbb::blocked_range<size_t>& r) {
      for (size_t i = r.begin(); i < r.end(); ++i) {
        const int64_t f = fiberIds.empty() ? int64_t(i) : fiberIds[i];
        const int64_t v0 = fibers.offsets[f], v1 = fibers.offsets[f + 1];
        const float* q = v1 > v0 ? fibers.vertex(size_t((v0 + v1) / 2)) : nullptr; // empty cells: key 0
        uint64_t key = 0;
        if (q && finite3(q)) {
          for (int k = 0; k < 3; ++k) {
            // leaf (8 voxels) coordinates, offset into 21 bits per axis
            const double g = std::floor(double(q[k]) * invH / 8.0) + double(1 << 20);
            const uint64_t u = uint64_t(std::min(std::max(g, 0.0), double((1 << 21) - 1)));
            for (int b = 0; b < 21; ++b) {
              key |= ((u >> b) & 1u) << (3 * b + k);
            }
          }
        }
        keyed[i] = { key, f };
      }
    });
    std::sort(keyed.begin(), keyed.end());
    for (size_t i = 0; i < nfib; ++i) {
      order[i] = keyed[i].second;
    }
  }
  auto fiberAt = [&](size_t i) { return order[i]; };
  prog.stage("order fibers");

  // --- stamp the segments (parallel, one tree per thread) ---------------------------------
  Segments seg{ fibers, invH, std::vector<uint64_t>(fibers.numVertices() / 64 + 1, 0) };
  std::atomic<size_t> nonFinite{ 0 }, singles{ 0 };
  for (size_t i = 0; i < nfib; ++i) {
    const int64_t f = fiberAt(i);
    if (fibers.offsets[f + 1] - fibers.offsets[f] == 1) {
      const uint32_t s = uint32_t(fibers.offsets[f]);
      seg.pointBits[s >> 6] |= uint64_t(1) << (s & 63);
    }
  }
  tbb::enumerable_thread_specific<std::unique_ptr<PackedTree>> trees(
    [] { return std::unique_ptr<PackedTree>(new PackedTree(kNone)); });
  std::atomic<size_t> done{ 0 };
  // A static partition: each thread stamps one contiguous run of the ordered fibers, so the
  // thread trees overlap only where their regions meet.
  tbb::parallel_for(tbb::blocked_range<size_t>(0, nfib, 64), [&](const tbb::blocked_range<size_t>& r) {
    if (prog.aborted()) {
      return;
    }
    openvdb::tree::ValueAccessor<PackedTree> acc(*trees.local());
    size_t bad = 0, single = 0;
    for (size_t i = r.begin(); i < r.end(); ++i) {
      if ((i & 255) == 0 && prog.aborted()) {
        return;
      }
      const int64_t f = fiberAt(i);
      const int64_t v0 = fibers.offsets[f], v1 = fibers.offsets[f + 1];
      double a[3], b[3];
      if (v1 - v0 == 1) {
        const float* q = fibers.vertex(size_t(v0));
        if (finite3(q)) {
          ++single;
          seg.get(uint32_t(v0), a, b);
          stampSegment(acc, uint32_t(v0), a, b);
        } else {
          ++bad;
        }
        continue;
      }
      for (int64_t v = v0; v < v1; ++v) {
        bad += finite3(fibers.vertex(size_t(v))) ? 0 : 1;
      }
      for (int64_t v = v0; v + 1 < v1; ++v) {
        if (!finite3(fibers.vertex(size_t(v))) || !finite3(fibers.vertex(size_t(v + 1)))) {
          continue;
        }
        seg.get(uint32_t(v), a, b);
        stampSegment(acc, uint32_t(v), a, b);
      }
    }
    nonFinite += bad;
    singles += single;
    done += r.size();
  }, tbb::static_partitioner());
  std::vector<int64_t>().swap(order);
  prog.report(0.3);
  prog.stage("stamp segments");
  if (nonFinite) {
    warnings.push_back(std::to_string(nonFinite.load()) +
      " fiber points are not finite (NaN or infinite); the segments touching them are skipped");
  }
  if (singles) {
    warnings.push_back(std::to_string(singles.load()) +
      " fibers have a single point; each is rasterized as a ball of the rasterization radius");
  }
  std::unique_ptr<PackedTree> packed;
  for (auto& t : trees) {
    if (!packed) {
      packed = std::move(t);
      continue;
    }
    // Leaves only this thread touched move over; shared ones merge (the smaller value wins).
    std::vector<PackedTree::LeafNodeType*> leaves;
    t->stealNodes(leaves, kNone, false);
    t.reset();
    for (PackedTree::LeafNodeType* leaf : leaves) {
      PackedTree::LeafNodeType* dst = packed->probeLeaf(leaf->origin());
      if (!dst) {
        packed->addLeaf(leaf);
        continue;
      }
      for (auto it = leaf->cbeginValueOn(); it; ++it) {
        const openvdb::Index i = it.pos();
        if (!dst->isValueOn(i) || *it < dst->getValue(i)) {
          dst->setValueOn(i, *it);
        }
      }
      delete leaf;
    }
  }
  if (!packed || packed->empty()) {
    return out; // no finite fiber point
  }
  prog.report(0.35);
  prog.stage("merge thread trees");

  // --- grow the band and propagate the closest segment ------------------------------------
  const double bandVox = p.fiberRadius * invH + p.closingSteps + p.dilationSteps + 3.0;
  const int layers = int(std::ceil(bandVox + 0.87));
  {
    const double estimate = double(packed->activeVoxelCount()) * (2.0 * layers + 1);
    if (estimate > 4e9) {
      std::ostringstream s;
      s << "VoxelSize " << h << " mm is too small for these fibers (a band of about " << estimate
        << " voxels); increase it";
      throw GeometryError(s.str());
    }
  }
  openvdb::tools::dilateActiveValues(*packed, layers, openvdb::tools::NN_FACE_EDGE_VERTEX, openvdb::tools::IGNORE_TILES);
  prog.check();
  prog.stage("dilate band");
  out.activeVoxels = size_t(packed->activeVoxelCount());
  sweepClosestSegments(*packed, seg, layers + 2, prog);
  prog.check();
  prog.stage("closest-segment sweeps");

  // --- the fibers' signed distance (mm) ---------------------------------------------------
  const float bg = float(bandVox * h);
  const float radius = float(p.fiberRadius);
  // Leaf by leaf, each packed leaf freed as its float leaf is made: the two trees never exist
  // whole at the same time.
  openvdb::FloatTree::Ptr ftree(new openvdb::FloatTree(bg));
  std::atomic<size_t> insideCount{ 0 };
  {
    using FLeaf = openvdb::FloatTree::LeafNodeType;
    const size_t packedBytes = size_t(packed->memUsage());
    std::vector<PackedTree::LeafNodeType*> stolen;
    packed->stealNodes(stolen, kNone, false);
    packed.reset();
    // owned, so that nothing leaks if an allocation fails
    std::vector<std::unique_ptr<PackedTree::LeafNodeType>> leaves(stolen.begin(), stolen.end());
    std::vector<std::unique_ptr<FLeaf>> converted(leaves.size());
    tbb::parallel_for(tbb::blocked_range<size_t>(0, leaves.size(), 64), [&](const tbb::blocked_range<size_t>& r) {
      size_t in = 0;
      for (size_t i = r.begin(); i < r.end(); ++i) {
        const PackedTree::LeafNodeType* src = leaves[i].get();
        std::unique_ptr<FLeaf> leaf(new FLeaf(src->origin(), bg, false));
        leaf->setValueMask(src->getValueMask());
        float* v = leaf->buffer().data();
        for (auto it = src->cbeginValueOn(); it; ++it) {
          const int64_t pv = *it;
          const float d = pv == kNone ? bg : std::min(bg, float(std::sqrt(double(d2Of(pv))) * h) - radius);
          v[it.pos()] = d;
          in += d < 0 ? 1 : 0;
        }
        leaves[i].reset();
        converted[i] = std::move(leaf);
      }
      insideCount += in;
    });
    for (std::unique_ptr<FLeaf>& leaf : converted) {
      ftree->addLeaf(leaf.get());
      leaf.release();
    }
    out.peakGridBytes = packedBytes; // (float leaves replace packed ones as they are made)
  }
  out.fiberVolume = double(insideCount.load()) * h * h * h;
  out.fiberSdf = openvdb::FloatGrid::create(ftree);
  out.fiberSdf->setTransform(gridTransform(h));
  out.fiberSdf->setGridClass(openvdb::GRID_LEVEL_SET);
  prog.report(0.7);
  prog.stage("fiber distance grid");

  // --- closing by c voxels and dilation by d ----------------------------------------------
  const int c = p.closingSteps, d = p.dilationSteps;
  if (c + d > 0 && insideCount > 0) {
    // With narrowClosing, the sweeps run only near the dilated boundary (values exact near the
    // hull's surface, which is all the mesh needs); otherwise over the whole band (values
    // exact to +-band everywhere, for callers that read them away from the surface).
    openvdb::FloatGrid::Ptr psi;
    if (narrowClosing) {
      size_t domainBytes = 0;
      openvdb::FloatGrid::Ptr dom = sweepDomain(*out.fiberSdf, c + d, c + 3, 3, &domainBytes);
      out.peakGridBytes = std::max(out.peakGridBytes, size_t(out.fiberSdf->memUsage()) + domainBytes);
      psi = openvdb::tools::sdfToSdf(*dom, float((c + d) * h));
    } else {
      psi = openvdb::tools::sdfToSdf(*out.fiberSdf, float((c + d) * h));
    }
    clampLevelSet(*psi, bg);
    prog.report(0.85);
    if (c > 0) {
      psi = openvdb::tools::sdfToSdf(*psi, float(-c * h));
      clampLevelSet(*psi, bg);
    }
    out.peakGridBytes = std::max(out.peakGridBytes, size_t(out.fiberSdf->memUsage() + psi->memUsage()));
    // United with the tubes: the hull contains the rasterized fibers by construction.
    openvdb::tree::LeafManager<openvdb::FloatTree> mgr(psi->tree());
    mgr.foreach([&](openvdb::FloatTree::LeafNodeType& leaf, size_t) {
      const auto* f = out.fiberSdf->tree().probeConstLeaf(leaf.origin());
      if (!f) {
        return;
      }
      float* v = leaf.buffer().data();
      for (auto it = leaf.beginValueOn(); it; ++it) {
        v[it.pos()] = std::min(v[it.pos()], f->getValue(it.pos()));
      }
    });
    out.hullSdf = psi;
  } else {
    out.hullSdf = out.fiberSdf->deepCopy();
  }
  out.hullSdf->setTransform(gridTransform(h));
  out.hullSdf->setGridClass(openvdb::GRID_LEVEL_SET);
  prog.report(1.0);
  prog.stage("closing (fast sweeping)");
  return out;
}

} // namespace detail

double automaticVoxelSize(const FiberView& fibers)
{
  const detail::FiniteBox b = detail::finiteBox(fibers);
  const double side = b.any() ? std::max({ b.hi[0] - b.lo[0], b.hi[1] - b.lo[1], b.hi[2] - b.lo[2] }) : 0.0;
  if (!b.any() || !(side > 1e-6)) {
    return 1.0;
  }
  return std::max(0.05, side / 100.0);
}

} // namespace be
