#include "MeshOps.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <unordered_map>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

namespace be {
namespace detail {

VertexAdjacency vertexAdjacency(size_t numPoints, const std::vector<int64_t>& tris)
{
  VertexAdjacency adj;
  adj.start.assign(numPoints + 1, 0);
  for (int64_t v : tris) {
    adj.start[size_t(v) + 1] += 2; // each triangle corner contributes two half-edges
  }
  for (size_t i = 0; i < numPoints; ++i) {
    adj.start[i + 1] += adj.start[i];
  }
  std::vector<int64_t> fill(adj.start.begin(), adj.start.end() - 1);
  adj.nbr.resize(size_t(adj.start.back()));
  for (size_t t = 0; t + 2 < tris.size(); t += 3) {
    for (int e = 0; e < 3; ++e) {
      const int64_t a = tris[t + e], b = tris[t + (e + 1) % 3], c = tris[t + (e + 2) % 3];
      adj.nbr[size_t(fill[size_t(a)]++)] = b;
      adj.nbr[size_t(fill[size_t(a)]++)] = c;
    }
  }
  // Unique neighbours, compacted in place.
  int64_t out = 0;
  for (size_t i = 0; i < numPoints; ++i) {
    auto b = adj.nbr.begin() + adj.start[i], e = adj.nbr.begin() + adj.start[i + 1];
    std::sort(b, e);
    const auto u = std::unique(b, e);
    const int64_t n = int64_t(u - b);
    adj.start[i] = out;
    std::copy(b, u, adj.nbr.begin() + out);
    out += n;
  }
  adj.start[numPoints] = out;
  adj.nbr.resize(size_t(out));
  return adj;
}

namespace {
int64_t findRoot(std::vector<int64_t>& parent, int64_t x)
{
  while (parent[size_t(x)] != x) {
    parent[size_t(x)] = parent[size_t(parent[size_t(x)])];
    x = parent[size_t(x)];
  }
  return x;
}
} // namespace

int triangleComponents(size_t numPoints, const std::vector<int64_t>& tris, std::vector<int32_t>& comp)
{
  std::vector<int64_t> parent(numPoints);
  std::iota(parent.begin(), parent.end(), int64_t(0));
  for (size_t t = 0; t + 2 < tris.size(); t += 3) {
    const int64_t r0 = findRoot(parent, tris[t]);
    for (int k = 1; k < 3; ++k) {
      const int64_t r = findRoot(parent, tris[t + k]);
      if (r != r0) {
        parent[size_t(r)] = r0;
      }
    }
  }
  std::vector<int32_t> label(numPoints, -1);
  int n = 0;
  comp.resize(tris.size() / 3);
  for (size_t t = 0; t < comp.size(); ++t) {
    const int64_t r = findRoot(parent, tris[3 * t]);
    if (label[size_t(r)] < 0) {
      label[size_t(r)] = n++;
    }
    comp[t] = label[size_t(r)];
  }
  return n;
}

double signedVolume(const float* p, const int64_t* tris, size_t nt)
{
  double v = 0;
  for (size_t t = 0; t < nt; ++t) {
    const float* a = p + 3 * tris[3 * t];
    const float* b = p + 3 * tris[3 * t + 1];
    const float* c = p + 3 * tris[3 * t + 2];
    // Tetrahedra against the origin, in double: fine for meshes far from it at these sizes.
    v += double(a[0]) * (double(b[1]) * c[2] - double(b[2]) * c[1]) -
      double(a[1]) * (double(b[0]) * c[2] - double(b[2]) * c[0]) +
      double(a[2]) * (double(b[0]) * c[1] - double(b[1]) * c[0]);
  }
  return v / 6.0;
}

void computePointNormals(TriangleMesh& m)
{
  const size_t np = m.numPoints();
  std::vector<double> n(3 * np, 0.0);
  const float* p = m.points.data();
  for (size_t t = 0; t < m.numTriangles(); ++t) {
    const int64_t i0 = m.triangles[3 * t], i1 = m.triangles[3 * t + 1], i2 = m.triangles[3 * t + 2];
    double e1[3], e2[3];
    for (int k = 0; k < 3; ++k) {
      e1[k] = double(p[3 * i1 + k]) - p[3 * i0 + k];
      e2[k] = double(p[3 * i2 + k]) - p[3 * i0 + k];
    }
    const double c[3] = { e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
      e1[0] * e2[1] - e1[1] * e2[0] }; // |c| = 2 * area: area weighting
    for (int64_t i : { i0, i1, i2 }) {
      for (int k = 0; k < 3; ++k) {
        n[3 * size_t(i) + k] += c[k];
      }
    }
  }
  m.normals.resize(3 * np);
  for (size_t i = 0; i < np; ++i) {
    const double l = std::sqrt(n[3 * i] * n[3 * i] + n[3 * i + 1] * n[3 * i + 1] + n[3 * i + 2] * n[3 * i + 2]);
    for (int k = 0; k < 3; ++k) {
      m.normals[3 * i + k] = l > 0 ? float(n[3 * i + k] / l) : (k == 2 ? 1.f : 0.f);
    }
  }
}

TriangleMesh subMesh(const TriangleMesh& m, const std::vector<char>& keep)
{
  TriangleMesh out;
  std::vector<int64_t> map(m.numPoints(), -1);
  for (size_t t = 0; t < m.numTriangles(); ++t) {
    if (!keep[t]) {
      continue;
    }
    for (int k = 0; k < 3; ++k) {
      const int64_t v = m.triangles[3 * t + k];
      if (map[size_t(v)] < 0) {
        map[size_t(v)] = int64_t(out.points.size() / 3);
        out.points.insert(out.points.end(), m.points.begin() + 3 * v, m.points.begin() + 3 * v + 3);
        if (!m.normals.empty()) {
          out.normals.insert(out.normals.end(), m.normals.begin() + 3 * v, m.normals.begin() + 3 * v + 3);
        }
      }
      out.triangles.push_back(map[size_t(v)]);
    }
  }
  return out;
}

namespace {
struct PointKey {
  uint32_t b[3];
  bool operator==(const PointKey& o) const { return b[0] == o.b[0] && b[1] == o.b[1] && b[2] == o.b[2]; }
};
struct PointKeyHash {
  size_t operator()(const PointKey& k) const {
    uint64_t h = 1469598103934665603ull;
    for (uint32_t x : k.b) {
      h = (h ^ x) * 1099511628211ull;
    }
    return size_t(h ^ (h >> 29));
  }
};
} // namespace

TriangleMesh mergeCoincidentPoints(const MeshView& in, std::vector<int64_t>* pointMap)
{
  TriangleMesh out;
  std::unordered_map<PointKey, int64_t, PointKeyHash> index;
  index.reserve(in.numPoints);
  std::vector<int64_t> map(in.numPoints);
  for (size_t i = 0; i < in.numPoints; ++i) {
    PointKey k;
    for (int c = 0; c < 3; ++c) {
      const float f = in.points[3 * i + c] + 0.0f; // -0 and +0 are the same point
      std::memcpy(&k.b[c], &f, 4);
    }
    auto it = index.emplace(k, int64_t(out.points.size() / 3));
    if (it.second) {
      out.points.insert(out.points.end(), in.points + 3 * i, in.points + 3 * i + 3);
    }
    map[i] = it.first->second;
  }
  out.triangles.reserve(3 * in.numTriangles);
  for (size_t t = 0; t < in.numTriangles; ++t) {
    const int64_t a = map[size_t(in.triangles[3 * t])], b = map[size_t(in.triangles[3 * t + 1])],
                  c = map[size_t(in.triangles[3 * t + 2])];
    if (a == b || b == c || a == c) {
      continue;
    }
    out.triangles.insert(out.triangles.end(), { a, b, c });
  }
  if (pointMap) {
    *pointMap = std::move(map);
  }
  return out;
}

namespace {
struct HalfEdge {
  int64_t lo, hi;
  int64_t tri;
  bool forward; // lo -> hi in the triangle's order
  bool operator<(const HalfEdge& o) const { return lo != o.lo ? lo < o.lo : (hi != o.hi ? hi < o.hi : tri < o.tri); }
};
std::vector<HalfEdge> halfEdges(const std::vector<int64_t>& tris)
{
  std::vector<HalfEdge> h;
  h.reserve(tris.size());
  for (size_t t = 0; t + 2 < tris.size(); t += 3) {
    for (int e = 0; e < 3; ++e) {
      const int64_t a = tris[t + e], b = tris[t + (e + 1) % 3];
      h.push_back({ std::min(a, b), std::max(a, b), int64_t(t / 3), a < b });
    }
  }
  std::sort(h.begin(), h.end());
  return h;
}
} // namespace

EdgeTopology edgeTopology(const std::vector<int64_t>& tris)
{
  EdgeTopology topo;
  const std::vector<HalfEdge> h = halfEdges(tris);
  for (size_t i = 0; i < h.size();) {
    size_t j = i + 1;
    while (j < h.size() && h[j].lo == h[i].lo && h[j].hi == h[i].hi) {
      ++j;
    }
    ++topo.edges;
    const size_t n = j - i;
    if (n == 1) {
      ++topo.boundaryEdges;
    } else if (n > 2) {
      ++topo.nonManifoldEdges;
    } else if (h[i].forward == h[i + 1].forward) {
      ++topo.misorientedEdges;
    }
    i = j;
  }
  return topo;
}

bool orientConsistently(TriangleMesh& m)
{
  const size_t nt = m.numTriangles();
  const std::vector<HalfEdge> h = halfEdges(m.triangles);
  // Triangle adjacency over manifold edges.
  std::vector<std::array<int64_t, 3>> nb(nt, { -1, -1, -1 });
  std::vector<int> fill(nt, 0);
  bool ok = true;
  for (size_t i = 0; i < h.size();) {
    size_t j = i + 1;
    while (j < h.size() && h[j].lo == h[i].lo && h[j].hi == h[i].hi) {
      ++j;
    }
    if (j - i == 2) {
      const int64_t a = h[i].tri, b = h[i + 1].tri;
      if (fill[size_t(a)] < 3 && fill[size_t(b)] < 3) {
        nb[size_t(a)][size_t(fill[size_t(a)]++)] = b;
        nb[size_t(b)][size_t(fill[size_t(b)]++)] = a;
      }
    } else if (j - i > 2) {
      ok = false;
    }
    i = j;
  }
  auto sharesForward = [&](int64_t a, int64_t b) {
    // true when a and b traverse their shared edge in the same direction
    const int64_t* ta = &m.triangles[3 * size_t(a)];
    const int64_t* tb = &m.triangles[3 * size_t(b)];
    for (int e = 0; e < 3; ++e) {
      for (int f = 0; f < 3; ++f) {
        if (ta[e] == tb[f] && ta[(e + 1) % 3] == tb[(f + 1) % 3]) {
          return true;
        }
      }
    }
    return false;
  };
  std::vector<int32_t> comp(nt, -1);
  std::vector<int64_t> stack;
  int nc = 0;
  for (size_t seed = 0; seed < nt; ++seed) {
    if (comp[seed] >= 0) {
      continue;
    }
    comp[seed] = nc;
    stack.assign(1, int64_t(seed));
    while (!stack.empty()) {
      const int64_t t = stack.back();
      stack.pop_back();
      for (int64_t n : nb[size_t(t)]) {
        if (n < 0) {
          continue;
        }
        if (comp[size_t(n)] < 0) {
          comp[size_t(n)] = nc;
          if (sharesForward(t, n)) {
            std::swap(m.triangles[3 * size_t(n) + 1], m.triangles[3 * size_t(n) + 2]);
          }
          stack.push_back(n);
        } else if (sharesForward(t, n)) {
          ok = false; // non-orientable
        }
      }
    }
    ++nc;
  }
  // Outward: positive enclosed volume per component.
  std::vector<double> vol(size_t(nc), 0.0);
  for (size_t t = 0; t < nt; ++t) {
    vol[size_t(comp[t])] += signedVolume(m.points.data(), &m.triangles[3 * t], 1);
  }
  for (size_t t = 0; t < nt; ++t) {
    if (vol[size_t(comp[t])] < 0) {
      std::swap(m.triangles[3 * t + 1], m.triangles[3 * t + 2]);
    }
  }
  return ok;
}

} // namespace detail
} // namespace be

namespace be {
namespace detail {

bool manifoldVertices(size_t np, const std::vector<int64_t>& tris)
{
  // For each point, its opposite edges (next -> prev) must chain into one cycle.
  std::vector<int64_t> start(np + 1, 0);
  for (int64_t v : tris) {
    ++start[size_t(v) + 1];
  }
  for (size_t i = 0; i < np; ++i) {
    start[i + 1] += start[i];
  }
  std::vector<std::pair<int64_t, int64_t>> ring(tris.size());
  std::vector<int64_t> fill(start.begin(), start.end() - 1);
  for (size_t t = 0; t + 2 < tris.size(); t += 3) {
    for (int k = 0; k < 3; ++k) {
      ring[size_t(fill[size_t(tris[t + k])]++)] = { tris[t + (k + 1) % 3], tris[t + (k + 2) % 3] };
    }
  }
  for (size_t v = 0; v < np; ++v) {
    const int64_t b = start[v], e = start[v + 1];
    if (b == e) {
      continue;
    }
    std::sort(ring.begin() + b, ring.begin() + e);
    int64_t cur = ring[size_t(b)].first, steps = 0;
    const int64_t first = cur;
    do {
      auto it = std::lower_bound(ring.begin() + b, ring.begin() + e, std::make_pair(cur, std::numeric_limits<int64_t>::min()));
      if (it == ring.begin() + e || it->first != cur) {
        return false;
      }
      cur = it->second;
      ++steps;
    } while (cur != first && steps <= e - b);
    if (cur != first || steps != e - b) {
      return false;
    }
  }
  return true;
}

namespace {

using D3 = std::array<double, 3>;
inline D3 sub3(const D3& a, const D3& b) { return { a[0] - b[0], a[1] - b[1], a[2] - b[2] }; }
inline D3 cross3(const D3& a, const D3& b)
{
  return { a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0] };
}
inline double dot3(const D3& a, const D3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

bool separated(const D3 (&a)[3], const D3 (&b)[3])
{
  double scale = 0;
  for (int i = 0; i < 3; ++i) {
    scale = std::max({ scale, std::sqrt(dot3(sub3(a[i], a[(i + 1) % 3]), sub3(a[i], a[(i + 1) % 3]))),
      std::sqrt(dot3(sub3(b[i], b[(i + 1) % 3]), sub3(b[i], b[(i + 1) % 3]))) });
  }
  const double tol = 1e-7 * std::max(1.0, scale);
  const D3 ea[3] = { sub3(a[1], a[0]), sub3(a[2], a[1]), sub3(a[0], a[2]) };
  const D3 eb[3] = { sub3(b[1], b[0]), sub3(b[2], b[1]), sub3(b[0], b[2]) };
  const D3 na = cross3(ea[0], ea[1]), nb = cross3(eb[0], eb[1]);
  D3 axes[17];
  int n = 0;
  axes[n++] = na;
  axes[n++] = nb;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      axes[n++] = cross3(ea[i], eb[j]);
    }
    axes[n++] = cross3(na, ea[i]);
    axes[n++] = cross3(nb, eb[i]);
  }
  for (int k = 0; k < n; ++k) {
    const double l = std::sqrt(dot3(axes[k], axes[k]));
    if (!(l > 1e-12 * scale * scale)) {
      continue;
    }
    double amin = 1e300, amax = -1e300, bmin = 1e300, bmax = -1e300;
    for (int i = 0; i < 3; ++i) {
      const double x = dot3(axes[k], a[i]) / l, y = dot3(axes[k], b[i]) / l;
      amin = std::min(amin, x);
      amax = std::max(amax, x);
      bmin = std::min(bmin, y);
      bmax = std::max(bmax, y);
    }
    if (amax < bmin + tol || bmax < amin + tol) {
      return true;
    }
  }
  return false;
}

} // namespace

size_t countSelfIntersections(const TriangleMesh& m, size_t stopAfter, std::vector<std::pair<int64_t, int64_t>>* pairs)
{
  const size_t nt = m.numTriangles();
  if (nt < 2) {
    return 0;
  }
  double mean = 0;
  D3 lo{ 1e300, 1e300, 1e300 };
  auto P = [&](int64_t i) { return D3{ m.points[3 * size_t(i)], m.points[3 * size_t(i) + 1], m.points[3 * size_t(i) + 2] }; };
  for (size_t t = 0; t < nt; ++t) {
    for (int k = 0; k < 3; ++k) {
      const D3 a = P(m.triangles[3 * t + k]), b = P(m.triangles[3 * t + (k + 1) % 3]);
      mean += std::sqrt(dot3(sub3(a, b), sub3(a, b)));
      for (int c = 0; c < 3; ++c) {
        lo[size_t(c)] = std::min(lo[size_t(c)], a[size_t(c)]);
      }
    }
  }
  const double cell = std::max(1e-9, 2.0 * mean / (3.0 * nt));
  // (cell key, triangle) pairs sorted by key: every cell's triangles side by side.
  std::vector<std::pair<uint64_t, uint32_t>> entries;
  entries.reserve(nt * 2);
  auto key = [](int64_t i, int64_t j, int64_t k) {
    return (uint64_t(i & 0x1fffff) << 42) | (uint64_t(j & 0x1fffff) << 21) | uint64_t(k & 0x1fffff);
  };
  for (size_t t = 0; t < nt; ++t) {
    int64_t c0[3], c1[3];
    for (int c = 0; c < 3; ++c) {
      double mn = 1e300, mx = -1e300;
      for (int k = 0; k < 3; ++k) {
        const double x = m.points[3 * size_t(m.triangles[3 * t + k]) + c];
        mn = std::min(mn, x);
        mx = std::max(mx, x);
      }
      c0[c] = int64_t(std::floor((mn - lo[size_t(c)]) / cell));
      c1[c] = int64_t(std::floor((mx - lo[size_t(c)]) / cell));
    }
    for (int64_t i = c0[0]; i <= c1[0]; ++i)
      for (int64_t j = c0[1]; j <= c1[1]; ++j)
        for (int64_t k = c0[2]; k <= c1[2]; ++k)
          entries.push_back({ key(i, j, k), uint32_t(t) });
  }
  tbb::parallel_sort(entries.begin(), entries.end());
  // The cells are tested in parallel chunks, each stopping at stopAfter of its own; the chunks'
  // pairs, joined in order and cut at stopAfter, are what one serial pass would find.
  std::vector<size_t> cellStart;
  for (size_t b = 0; b < entries.size(); ++b) {
    if (b == 0 || entries[b].first != entries[b - 1].first) {
      cellStart.push_back(b);
    }
  }
  cellStart.push_back(entries.size());
  const size_t ncell = cellStart.size() - 1;
  const size_t grain = 4096;
  const size_t nchunk = (ncell + grain - 1) / grain;
  std::vector<std::vector<std::pair<int64_t, int64_t>>> chunkPairs(nchunk);
  std::vector<size_t> chunkFound(nchunk, 0);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, nchunk, 1), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t ch = r.begin(); ch < r.end(); ++ch) {
      size_t found = 0;
      for (size_t cell = ch * grain; cell < std::min(ncell, (ch + 1) * grain) && found < stopAfter; ++cell) {
        const size_t b = cellStart[cell], e = cellStart[cell + 1];
        for (size_t x = b; x < e && found < stopAfter; ++x) {
          const int64_t* ta = &m.triangles[3 * size_t(entries[x].second)];
          const D3 A[3] = { P(ta[0]), P(ta[1]), P(ta[2]) };
          D3 alo, ahi;
          for (int c = 0; c < 3; ++c) {
            alo[size_t(c)] = std::min({ A[0][size_t(c)], A[1][size_t(c)], A[2][size_t(c)] });
            ahi[size_t(c)] = std::max({ A[0][size_t(c)], A[1][size_t(c)], A[2][size_t(c)] });
          }
          for (size_t y = x + 1; y < e; ++y) {
            const int64_t* tb = &m.triangles[3 * size_t(entries[y].second)];
            bool share = false;
            for (int i = 0; i < 3 && !share; ++i) {
              share = ta[i] == tb[0] || ta[i] == tb[1] || ta[i] == tb[2];
            }
            if (share) {
              continue;
            }
            const D3 B[3] = { P(tb[0]), P(tb[1]), P(tb[2]) };
            // Bounding boxes apart (most pairs in a cell): the triangles are apart, so the axis
            // tests (complete for triangles with area) would find a separating axis too; they
            // are skipped. (A zero-area triangle, which those tests cannot separate from
            // anything, now counts as apart from triangles whose boxes its box misses.)
            bool apart = false;
            for (int c = 0; c < 3 && !apart; ++c) {
              apart = std::max({ B[0][size_t(c)], B[1][size_t(c)], B[2][size_t(c)] }) < alo[size_t(c)] ||
                std::min({ B[0][size_t(c)], B[1][size_t(c)], B[2][size_t(c)] }) > ahi[size_t(c)];
            }
            if (apart) {
              continue;
            }
            if (!separated(A, B)) {
              if (pairs) {
                chunkPairs[ch].push_back({ int64_t(entries[x].second), int64_t(entries[y].second) });
              }
              if (++found >= stopAfter) {
                break;
              }
            }
          }
        }
      }
      chunkFound[ch] = found;
    }
  });
  size_t found = 0;
  for (size_t ch = 0; ch < nchunk && found < stopAfter; ++ch) {
    const size_t take = std::min(chunkFound[ch], stopAfter - found);
    if (pairs) {
      pairs->insert(pairs->end(), chunkPairs[ch].begin(), chunkPairs[ch].begin() + std::ptrdiff_t(take));
    }
    found += take;
  }
  return found;
}

} // namespace detail
} // namespace be
