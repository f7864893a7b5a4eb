// The hull pipeline: rasterize + close (FiberVolume.cpp), extract (MarchingTets.cpp), drop
// cavities, smooth with the fiber volume as an obstacle, normals; per bundle and component.
#include "be/FiberHull.h"

#include "MeshOps.h"
#include "VdbHull.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>

namespace be {
namespace detail {

namespace {

/// Pairs of triangles sharing an edge (closed manifold: every edge has exactly two).
std::vector<std::array<int64_t, 2>> edgeTrianglePairs(const TriangleMesh& m)
{
  struct H {
    int64_t lo, hi, t;
    bool operator<(const H& o) const { return lo != o.lo ? lo < o.lo : hi < o.hi; }
  };
  std::vector<H> h;
  h.reserve(m.triangles.size());
  for (size_t t = 0; t < m.numTriangles(); ++t) {
    for (int e = 0; e < 3; ++e) {
      const int64_t a = m.triangles[3 * t + e], b = m.triangles[3 * t + (e + 1) % 3];
      h.push_back({ std::min(a, b), std::max(a, b), int64_t(t) });
    }
  }
  std::sort(h.begin(), h.end());
  std::vector<std::array<int64_t, 2>> pairs;
  for (size_t i = 0; i + 1 < h.size(); ++i) {
    if (h[i].lo == h[i + 1].lo && h[i].hi == h[i + 1].hi) {
      pairs.push_back({ h[i].t, h[i + 1].t });
      ++i;
    }
  }
  return pairs;
}

void triangleNormals(const TriangleMesh& m, const std::vector<float>& P, std::vector<float>& n)
{
  n.resize(m.triangles.size());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, m.numTriangles(), 4096), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t t = r.begin(); t < r.end(); ++t) {
      const int64_t* i = &m.triangles[3 * t];
      double e1[3], e2[3];
      for (int a = 0; a < 3; ++a) {
        e1[a] = double(P[3 * i[1] + a]) - P[3 * i[0] + a];
        e2[a] = double(P[3 * i[2] + a]) - P[3 * i[0] + a];
      }
      const double c[3] = { e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0] };
      const double l = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
      for (int a = 0; a < 3; ++a) {
        n[3 * t + a] = l > 0 ? float(c[a] / l) : 0.f;
      }
    }
  });
}

/// Undoes the moves of the vertices of triangles that turned over (normal rotated by more than
/// 90 degrees) or that fold against a neighbour (dihedral sharper than 120 degrees and sharper
/// than before), until none is left. n0 holds the triangle normals of `before` on entry and
/// those of the final `after` on return (the next pass's `before`). Returns the number of
/// vertex moves undone.
size_t revertFolds(const TriangleMesh& m, const std::vector<std::array<int64_t, 2>>& edgePairs,
  const std::vector<float>& before, std::vector<float>& after, std::vector<float>* phiBefore,
  std::vector<float>* phiAfter, std::vector<float>& n0)
{
  size_t reverted = 0;
  std::vector<float> n1;
  const size_t nt = m.numTriangles();
  std::vector<char> badTri(nt), badEdge(edgePairs.size());
  auto dot3 = [](const float* a, const float* b) { return double(a[0]) * b[0] + double(a[1]) * b[1] + double(a[2]) * b[2]; };
  bool settled = false;
  for (int round = 0; round < 100; ++round) {
    triangleNormals(m, after, n1);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, nt, 8192), [&](const tbb::blocked_range<size_t>& r) {
      for (size_t t = r.begin(); t < r.end(); ++t) {
        badTri[t] = dot3(&n0[3 * t], &n1[3 * t]) <= 0 ? 1 : 0;
      }
    });
    tbb::parallel_for(tbb::blocked_range<size_t>(0, edgePairs.size(), 8192), [&](const tbb::blocked_range<size_t>& r) {
      for (size_t i = r.begin(); i < r.end(); ++i) {
        const auto& e = edgePairs[i];
        const double cNew = dot3(&n1[3 * size_t(e[0])], &n1[3 * size_t(e[1])]);
        badEdge[i] = cNew < -0.5 && cNew < dot3(&n0[3 * size_t(e[0])], &n0[3 * size_t(e[1])]) - 1e-6 ? 1 : 0;
      }
    });
    for (size_t i = 0; i < edgePairs.size(); ++i) {
      if (badEdge[i]) {
        badTri[size_t(edgePairs[i][0])] = badTri[size_t(edgePairs[i][1])] = 1;
      }
    }
    if (std::find(badTri.begin(), badTri.end(), char(1)) == badTri.end()) {
      settled = true;
      break;
    }
    for (size_t t = 0; t < nt; ++t) {
      if (!badTri[t]) {
        continue;
      }
      for (int k = 0; k < 3; ++k) {
        const size_t v = size_t(m.triangles[3 * t + k]);
        if (std::equal(&after[3 * v], &after[3 * v] + 3, &before[3 * v])) {
          continue;
        }
        std::copy(&before[3 * v], &before[3 * v] + 3, &after[3 * v]);
        if (phiAfter) {
          (*phiAfter)[v] = (*phiBefore)[v];
        }
        ++reverted;
      }
    }
  }
  if (settled) {
    n0.swap(n1);
  } else {
    triangleNormals(m, after, n0);
  }
  return reverted;
}

} // namespace

/// Taubin (or Laplacian) smoothing with the umbrella operator. With an obstacle, a vertex may
/// not end where the obstacle's level set is below min(half a voxel, its value before the
/// move): such a move is shortened (bisection). Moves that would turn a triangle over or fold
/// it against a neighbour are undone, so the constraint cannot fold the surface where
/// vertices stick to the fibers.
void smoothSurface(TriangleMesh& m, const FiberHullParams& p, const openvdb::FloatGrid* obstacle, Progress& prog)
{
  const size_t n = m.numPoints();
  if (p.smoothingIterations <= 0 || n == 0) {
    return;
  }
  const VertexAdjacency adj = vertexAdjacency(n, m.triangles);
  std::vector<std::array<int64_t, 2>> edgePairs = edgeTrianglePairs(m);
  prog.stage("adjacency");
  std::vector<float> pos = m.points, next(pos.size());
  std::vector<float> phi, phiNext;
  const double h = obstacle ? obstacle->voxelSize()[0] : 1.0;
  const double invH = 1.0 / h;
  const float margin = float(0.5 * h);
  if (obstacle) {
    phi.resize(n);
    phiNext.resize(n);
    auto acc = obstacle->getConstAccessor();
    for (size_t v = 0; v < n; ++v) {
      phi[v] = sampleWorld(acc, invH, &pos[3 * v]);
    }
  }
  const double lambda = p.smoothingStrength;
  const double kPB = 0.1; // Taubin's pass-band frequency: 1/lambda + 1/mu = kPB
  const double mu = 1.0 / (kPB - 1.0 / lambda);
  std::vector<double> factors{ lambda };
  if (p.smoothing == FiberHullParams::Smoothing::Taubin) {
    factors.push_back(mu);
  }
  std::vector<float> normals; // of the triangles at pos
  triangleNormals(m, pos, normals);
  for (int it = 0; it < p.smoothingIterations; ++it) {
    for (double f : factors) {
      tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 2048), [&](const tbb::blocked_range<size_t>& r) {
        std::unique_ptr<openvdb::FloatGrid::ConstAccessor> acc;
        if (obstacle) {
          acc.reset(new openvdb::FloatGrid::ConstAccessor(obstacle->getConstAccessor()));
        }
        for (size_t v = r.begin(); v < r.end(); ++v) {
          const int64_t b = adj.start[v], e = adj.start[v + 1];
          const float* pv = &pos[3 * v];
          float* q = &next[3 * v];
          if (e == b) {
            std::copy(pv, pv + 3, q);
            if (obstacle) {
              phiNext[v] = phi[v];
            }
            continue;
          }
          double c[3] = { 0, 0, 0 };
          for (int64_t k = b; k < e; ++k) {
            const float* pn = &pos[3 * size_t(adj.nbr[size_t(k)])];
            c[0] += pn[0];
            c[1] += pn[1];
            c[2] += pn[2];
          }
          const double inv = 1.0 / double(e - b);
          const double d[3] = { f * (c[0] * inv - pv[0]), f * (c[1] * inv - pv[1]), f * (c[2] * inv - pv[2]) };
          for (int a = 0; a < 3; ++a) {
            q[a] = float(pv[a] + d[a]);
          }
          if (!obstacle) {
            continue;
          }
          // A vertex keeps half a voxel of clearance from the fiber tubes (or what it had, when
          // it started closer): with triangles about a voxel wide, no triangle can then reach
          // a fiber's centre line. Moves are shortened, never slid along the tubes (sliding
          // carries vertices around thin tubes and lets the edges cut across them).
          const float limit = std::min(margin, phi[v]);
          float ph = sampleWorld(*acc, invH, q);
          if (ph < limit) {
            // The largest fraction of the move that keeps the clearance, by bisection; the
            // value at the point kept is the one sampled there (the same float operations).
            double lo = 0, hi = 1;
            float phLo = phi[v];
            auto at = [&](double t) {
              float t3[3];
              for (int a = 0; a < 3; ++a) {
                t3[a] = float(pv[a] + t * d[a]);
              }
              return sampleWorld(*acc, invH, t3);
            };
            for (int s = 0; s < 10; ++s) {
              const double t = 0.5 * (lo + hi);
              const float pt = at(t);
              if (pt >= limit) {
                lo = t;
                phLo = pt;
              } else {
                hi = t;
              }
            }
            for (int a = 0; a < 3; ++a) {
              q[a] = float(pv[a] + lo * d[a]);
            }
            ph = phLo; // >= limit: sampled there, or phi[v] when the vertex stays
          }
          phiNext[v] = ph;
        }
      });
      revertFolds(m, edgePairs, pos, next, obstacle ? &phi : nullptr, obstacle ? &phiNext : nullptr, normals);
      pos.swap(next);
      if (obstacle) {
        phi.swap(phiNext);
      }
    }
    prog.report(double(it + 1) / p.smoothingIterations);
  }
  // Smoothing moves are checked locally (folds); sheets that pass through each other further
  // apart are caught here: the vertices around intersecting triangles go back to where the
  // extraction put them (which intersects nowhere) until nothing intersects.
  prog.stage("smoothing passes");
  // what only the passes needed goes before the intersection test allocates its cells
  std::vector<std::array<int64_t, 2>>().swap(edgePairs);
  std::vector<float>().swap(next);
  std::vector<float>().swap(normals);
  std::vector<float>().swap(phi);
  std::vector<float>().swap(phiNext);
  const std::vector<float> original = m.points;
  m.points = std::move(pos);
  for (int round = 0; round < 20; ++round) {
    std::vector<std::pair<int64_t, int64_t>> pairs;
    if (countSelfIntersections(m, 100000, &pairs) == 0) {
      return;
    }
    for (const auto& pr : pairs) {
      for (int64_t t : { pr.first, pr.second }) {
        for (int k = 0; k < 3; ++k) {
          const size_t v = size_t(m.triangles[3 * size_t(t) + k]);
          for (int64_t j = adj.start[v] - 1; j < adj.start[v + 1]; ++j) {
            const size_t u = j < adj.start[v] ? v : size_t(adj.nbr[size_t(j)]);
            std::copy(&original[3 * u], &original[3 * u] + 3, &m.points[3 * u]);
          }
        }
      }
    }
  }
  if (countSelfIntersections(m, 1) != 0) {
    m.points = original;
  }
}

} // namespace detail

FiberHullResult computeFiberHull(
  const FiberView& fibers, const FiberHullParams& params, const int32_t* labels, const ProgressCallback& cb)
{
  using namespace detail;
  Progress prog(cb);
  FiberHullResult res;
  if (fibers.numFibers == 0 || fibers.numVertices() == 0 || !fibers.points || !fibers.offsets) {
    throw GeometryError("the input has no fibers (no polyline cells)");
  }
  const FiberHullParams p = resolveHullParams(fibers, params, res.warnings);
  res.voxelSize = p.voxelSize;
  prog.stage("check parameters");
  res.fiberRadius = p.fiberRadius;

  std::map<int32_t, std::vector<int64_t>> groups;
  if (labels) {
    for (size_t f = 0; f < fibers.numFibers; ++f) {
      groups[labels[f]].push_back(int64_t(f));
    }
  } else {
    groups[0] = {};
  }
  double doneFibers = 0;
  const double total = double(fibers.numFibers);
  int component = 0;
  bool anyFinite = false;
  for (const auto& g : groups) {
    const double share = (g.second.empty() ? total : double(g.second.size())) / total;
    const double lo = doneFibers / total;
    auto range = [&](double a, double b) { prog.setRange(lo + a * share, lo + b * share); };
    doneFibers += share * total;

    range(0.0, 0.55);
    std::vector<std::string> w;
    FiberVolume vol = rasterizeFibers(fibers, g.second, p, prog, w);
    for (const auto& s : w) {
      if (std::find(res.warnings.begin(), res.warnings.end(), s) == res.warnings.end()) {
        res.warnings.push_back(s);
      }
    }
    if (!vol.hullSdf) {
      continue;
    }
    anyFinite = true;
    res.fiberVolume += vol.fiberVolume;
    res.activeVoxels = std::max(res.activeVoxels, vol.activeVoxels);
    res.peakGridBytes = std::max(res.peakGridBytes, vol.peakGridBytes);
    range(0.55, 0.65);
    TriangleMesh m;
    bool fellBack = true;
    if (p.extraction == FiberHullParams::Extraction::MarchingTetrahedra) {
      marchingTetrahedra(*vol.hullSdf, m, &prog);
    } else {
      extractSurface(*vol.hullSdf, m, &prog, &fellBack);
    }
    prog.stage(fellBack ? "extract (marching tetrahedra)" : "extract (dual contouring)");
    vol.hullSdf.reset();
    if (m.numTriangles() == 0) {
      continue;
    }

    // Components; the surfaces of voids (negative volume) go. (In a block: its copies of the
    // mesh are gone before smoothing allocates.)
    std::vector<int32_t> sortedComp;
    std::vector<int> order;
    {
      std::vector<int32_t> comp;
      const int nc = triangleComponents(m.numPoints(), m.triangles, comp);
      std::vector<double> cvol(size_t(nc), 0.0);
      for (size_t t = 0; t < m.numTriangles(); ++t) {
        cvol[size_t(comp[t])] += signedVolume(m.points.data(), &m.triangles[3 * t], 1);
      }
      for (int c = 0; c < nc; ++c) {
        if (cvol[size_t(c)] > 0 || !p.fillCavities) {
          order.push_back(c);
        }
      }
      std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return cvol[size_t(a)] > cvol[size_t(b)]; });
      std::vector<int> rank(size_t(nc), -1);
      for (size_t i = 0; i < order.size(); ++i) {
        rank[size_t(order[i])] = int(i);
      }
      // Triangles grouped by component in output order.
      std::vector<size_t> tri(m.numTriangles());
      std::iota(tri.begin(), tri.end(), size_t(0));
      std::stable_sort(tri.begin(), tri.end(), [&](size_t a, size_t b) { return rank[size_t(comp[a])] < rank[size_t(comp[b])]; });
      TriangleMesh sorted;
      sorted.points = std::move(m.points);
      sorted.triangles.reserve(m.triangles.size());
      sortedComp.reserve(m.numTriangles());
      for (size_t t : tri) {
        if (rank[size_t(comp[t])] < 0) {
          continue;
        }
        sorted.triangles.insert(sorted.triangles.end(), m.triangles.begin() + 3 * t, m.triangles.begin() + 3 * t + 3);
        sortedComp.push_back(rank[size_t(comp[t])]);
      }
      m = TriangleMesh();
      std::vector<char> keep(sorted.numTriangles(), 1);
      m = subMesh(sorted, keep); // drops the points of removed cavities
    }
    prog.stage("components");

    range(0.65, 0.98);
    smoothSurface(m, p, p.keepOutsideFibers ? vol.fiberSdf.get() : nullptr, prog);
    vol.fiberSdf.reset();
    prog.stage("self-intersection repair");
    computePointNormals(m);
    prog.stage("normals");

    const int64_t base = int64_t(res.mesh.numPoints());
    res.hullVolume += signedVolume(m.points.data(), m.triangles.data(), m.numTriangles());
    if (res.mesh.numTriangles() == 0 && res.mesh.numPoints() == 0) {
      res.mesh = std::move(m); // the first (usually only) bundle: no copy
    } else {
      res.mesh.points.insert(res.mesh.points.end(), m.points.begin(), m.points.end());
      res.mesh.normals.insert(res.mesh.normals.end(), m.normals.begin(), m.normals.end());
      res.mesh.triangles.reserve(res.mesh.triangles.size() + m.triangles.size());
      for (int64_t v : m.triangles) {
        res.mesh.triangles.push_back(v + base);
      }
    }
    for (int32_t c : sortedComp) {
      res.triangleComponent.push_back(component + c);
      res.triangleBundle.push_back(g.first);
    }
    component += int(order.size());
  }
  res.numComponents = component;
  if (!anyFinite) {
    throw GeometryError("the fibers have no finite points");
  }
  if (res.mesh.numTriangles() == 0) {
    res.warnings.push_back("no hull: the fibers rasterize to nothing (is the radius far below the voxel size?)");
  }
  prog.setRange(0, 1);
  prog.report(1.0);
  return res;
}

} // namespace be
