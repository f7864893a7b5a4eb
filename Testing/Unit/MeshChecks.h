// Independent mesh checks for the geometry tests: written from textbook definitions, sharing no
// code with beGeometry (edge counting, Moller's triangle-triangle test, ray-parity inside test,
// brute-force point-triangle distance by projection).
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <unordered_map>
#include <utility>
#include <vector>

namespace meshcheck {

using V3 = std::array<double, 3>;
inline V3 sub(const V3& a, const V3& b) { return { a[0] - b[0], a[1] - b[1], a[2] - b[2] }; }
inline V3 add(const V3& a, const V3& b) { return { a[0] + b[0], a[1] + b[1], a[2] + b[2] }; }
inline V3 mul(const V3& a, double s) { return { a[0] * s, a[1] * s, a[2] * s }; }
inline double dot(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline V3 cross(const V3& a, const V3& b)
{
  return { a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0] };
}
inline double norm(const V3& a) { return std::sqrt(dot(a, a)); }

struct Mesh {
  std::vector<V3> p;
  std::vector<std::array<int64_t, 3>> t;
};

template <typename P, typename T>
Mesh toMesh(const P& points, const T& tris)
{
  Mesh m;
  for (size_t i = 0; i + 2 < points.size(); i += 3) {
    m.p.push_back({ double(points[i]), double(points[i + 1]), double(points[i + 2]) });
  }
  for (size_t i = 0; i + 2 < tris.size(); i += 3) {
    m.t.push_back({ int64_t(tris[i]), int64_t(tris[i + 1]), int64_t(tris[i + 2]) });
  }
  return m;
}

struct EdgeReport {
  size_t edges = 0, notTwo = 0, sameDirection = 0;
};
/// Every undirected edge must be used by exactly two triangles, once in each direction.
inline EdgeReport edges(const Mesh& m)
{
  std::map<std::pair<int64_t, int64_t>, std::pair<int, int>> use; // (lo,hi) -> (lo->hi, hi->lo)
  for (const auto& t : m.t) {
    for (int e = 0; e < 3; ++e) {
      const int64_t a = t[e], b = t[(e + 1) % 3];
      auto& u = use[{ std::min(a, b), std::max(a, b) }];
      (a < b ? u.first : u.second)++;
    }
  }
  EdgeReport r;
  r.edges = use.size();
  for (const auto& kv : use) {
    const int n = kv.second.first + kv.second.second;
    if (n != 2) {
      ++r.notTwo;
    } else if (kv.second.first != 1) {
      ++r.sameDirection;
    }
  }
  return r;
}

inline double signedVolume(const Mesh& m)
{
  double v = 0;
  for (const auto& t : m.t) {
    v += dot(m.p[t[0]], cross(m.p[t[1]], m.p[t[2]]));
  }
  return v / 6;
}

/// Non-manifold vertices: the triangles around a vertex must form one fan (one cycle).
inline size_t nonManifoldVertices(const Mesh& m)
{
  std::vector<std::vector<std::pair<int64_t, int64_t>>> ring(m.p.size());
  for (const auto& t : m.t) {
    for (int e = 0; e < 3; ++e) {
      ring[t[e]].push_back({ t[(e + 1) % 3], t[(e + 2) % 3] });
    }
  }
  size_t bad = 0;
  for (const auto& r : ring) {
    if (r.empty()) {
      continue;
    }
    std::unordered_map<int64_t, int64_t> next;
    for (const auto& e : r) {
      next[e.first] = e.second;
    }
    int64_t start = r[0].first, cur = start;
    size_t steps = 0;
    do {
      auto it = next.find(cur);
      if (it == next.end()) {
        break;
      }
      cur = it->second;
      ++steps;
    } while (cur != start && steps <= r.size());
    bad += (cur == start && steps == r.size()) ? 0 : 1;
  }
  return bad;
}

// --- triangle-triangle intersection by separating axes, for triangles sharing no vertex ------
/// Two triangles are disjoint iff some axis separates their projections. For triangles the
/// candidates are both normals, the nine edge-edge cross products and, for (near-)coplanar
/// pairs, the in-plane edge normals. Overlaps below a relative tolerance count as touching
/// (rounding), not as intersections: this is what makes nearly coplanar neighbours safe.
inline bool trianglesIntersect(const V3 (&a)[3], const V3 (&b)[3])
{
  double scale = 0;
  for (int i = 0; i < 3; ++i) {
    scale = std::max({ scale, norm(sub(a[i], a[(i + 1) % 3])), norm(sub(b[i], b[(i + 1) % 3])) });
  }
  const double tol = 1e-7 * std::max(1.0, scale);
  const V3 ea[3] = { sub(a[1], a[0]), sub(a[2], a[1]), sub(a[0], a[2]) };
  const V3 eb[3] = { sub(b[1], b[0]), sub(b[2], b[1]), sub(b[0], b[2]) };
  const V3 na = cross(ea[0], ea[1]), nb = cross(eb[0], eb[1]);
  std::vector<V3> axes{ na, nb };
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      axes.push_back(cross(ea[i], eb[j]));
    }
    axes.push_back(cross(na, ea[i]));
    axes.push_back(cross(nb, eb[i]));
  }
  for (const V3& ax : axes) {
    const double l = norm(ax);
    if (!(l > 1e-12 * scale * scale)) {
      continue;
    }
    const V3 u = mul(ax, 1 / l);
    double amin = 1e300, amax = -1e300, bmin = 1e300, bmax = -1e300;
    for (int i = 0; i < 3; ++i) {
      amin = std::min(amin, dot(u, a[i]));
      amax = std::max(amax, dot(u, a[i]));
      bmin = std::min(bmin, dot(u, b[i]));
      bmax = std::max(bmax, dot(u, b[i]));
    }
    if (amax < bmin + tol || bmax < amin + tol) {
      return false;
    }
  }
  return true;
}

/// Pairs of triangles sharing no vertex that intersect (a uniform grid over the boxes).
inline size_t selfIntersections(const Mesh& m, size_t stopAfter = 10, std::vector<std::pair<int64_t, int64_t>>* pairs = nullptr)
{
  if (m.t.empty()) {
    return 0;
  }
  V3 lo = m.p[m.t[0][0]], hi = lo;
  double meanEdge = 0;
  for (const auto& t : m.t) {
    for (int k = 0; k < 3; ++k) {
      for (int a = 0; a < 3; ++a) {
        lo[a] = std::min(lo[a], m.p[t[k]][a]);
        hi[a] = std::max(hi[a], m.p[t[k]][a]);
      }
      meanEdge += norm(sub(m.p[t[k]], m.p[t[(k + 1) % 3]]));
    }
  }
  meanEdge /= 3.0 * m.t.size();
  const double cell = std::max(1e-9, 2 * meanEdge);
  std::unordered_map<int64_t, std::vector<int64_t>> grid;
  auto cellOf = [&](double x, int a) { return int64_t(std::floor((x - lo[a]) / cell)); };
  auto key = [](int64_t i, int64_t j, int64_t k) { return (i * 1000003 + j) * 1000033 + k; };
  std::vector<std::array<int64_t, 6>> range(m.t.size());
  for (size_t ti = 0; ti < m.t.size(); ++ti) {
    const auto& t = m.t[ti];
    for (int a = 0; a < 3; ++a) {
      const double mn = std::min({ m.p[t[0]][a], m.p[t[1]][a], m.p[t[2]][a] });
      const double mx = std::max({ m.p[t[0]][a], m.p[t[1]][a], m.p[t[2]][a] });
      range[ti][2 * a] = cellOf(mn, a);
      range[ti][2 * a + 1] = cellOf(mx, a);
    }
    for (int64_t i = range[ti][0]; i <= range[ti][1]; ++i)
      for (int64_t j = range[ti][2]; j <= range[ti][3]; ++j)
        for (int64_t k = range[ti][4]; k <= range[ti][5]; ++k)
          grid[key(i, j, k)].push_back(int64_t(ti));
  }
  size_t found = 0;
  for (const auto& kv : grid) {
    const auto& list = kv.second;
    for (size_t x = 0; x < list.size(); ++x) {
      for (size_t y = x + 1; y < list.size(); ++y) {
        const auto& ta = m.t[list[x]];
        const auto& tb = m.t[list[y]];
        bool share = false;
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j)
            share = share || ta[i] == tb[j];
        if (share) {
          continue;
        }
        const V3 a[3] = { m.p[ta[0]], m.p[ta[1]], m.p[ta[2]] };
        const V3 b[3] = { m.p[tb[0]], m.p[tb[1]], m.p[tb[2]] };
        if (trianglesIntersect(a, b)) {
          if (pairs) {
            pairs->push_back({ list[x], list[y] });
          }
          if (++found >= stopAfter) {
            return found;
          }
        }
      }
    }
  }
  return found;
}

/// Exact point-triangle distance by projection: inside the triangle the plane distance,
/// otherwise the closest of the three edge segments.
inline double pointSegment(const V3& p, const V3& a, const V3& b)
{
  const V3 d = sub(b, a);
  const double dd = dot(d, d);
  const double t = dd > 0 ? std::max(0.0, std::min(1.0, dot(sub(p, a), d) / dd)) : 0.0;
  return norm(sub(p, add(a, mul(d, t))));
}
inline double pointTriangle(const V3& p, const V3& a, const V3& b, const V3& c)
{
  const V3 n = cross(sub(b, a), sub(c, a));
  const double nn = dot(n, n);
  if (nn > 0) {
    const double s = dot(sub(p, a), n) / nn;
    const V3 q = sub(p, mul(n, s)); // projection onto the plane
    const double w0 = dot(cross(sub(b, q), sub(c, q)), n), w1 = dot(cross(sub(c, q), sub(a, q)), n),
                 w2 = dot(cross(sub(a, q), sub(b, q)), n);
    if (w0 >= 0 && w1 >= 0 && w2 >= 0) {
      return std::abs(s) * std::sqrt(nn);
    }
  }
  return std::min({ pointSegment(p, a, b), pointSegment(p, b, c), pointSegment(p, c, a) });
}
inline double bruteDistance(const Mesh& m, const V3& p)
{
  double best = 1e300;
  for (const auto& t : m.t) {
    best = std::min(best, pointTriangle(p, m.p[t[0]], m.p[t[1]], m.p[t[2]]));
  }
  return best;
}

/// Inside test by ray parity along a slightly tilted direction (closed meshes).
inline bool inside(const Mesh& m, const V3& p)
{
  const V3 dir{ 0.000123457, 0.000765432, 1.0 };
  int hits = 0;
  for (const auto& t : m.t) {
    const V3& a = m.p[t[0]];
    const V3& b = m.p[t[1]];
    const V3& c = m.p[t[2]];
    // Moller-Trumbore
    const V3 e1 = sub(b, a), e2 = sub(c, a);
    const V3 q = cross(dir, e2);
    const double det = dot(e1, q);
    if (std::abs(det) < 1e-300) {
      continue;
    }
    const V3 s = sub(p, a);
    const double u = dot(s, q) / det;
    if (u < 0 || u > 1) {
      continue;
    }
    const V3 r = cross(s, e1);
    const double v = dot(dir, r) / det;
    if (v < 0 || u + v > 1) {
      continue;
    }
    if (dot(e2, r) / det > 0) {
      ++hits;
    }
  }
  return hits % 2 == 1;
}

/// Ray-parity inside test along +z, triangles binned by their xy boxes (fast for many points).
class InsideTester {
public:
  explicit InsideTester(const Mesh& m) : m_(m)
  {
    lo_ = { 1e300, 1e300 };
    double hx = -1e300, hy = -1e300, area = 0;
    for (const auto& t : m.t) {
      for (int k = 0; k < 3; ++k) {
        lo_[0] = std::min(lo_[0], m.p[t[k]][0]);
        lo_[1] = std::min(lo_[1], m.p[t[k]][1]);
        hx = std::max(hx, m.p[t[k]][0]);
        hy = std::max(hy, m.p[t[k]][1]);
      }
    }
    area = std::max(1e-12, (hx - lo_[0]) * (hy - lo_[1]));
    cell_ = std::max(1e-9, std::sqrt(area / std::max<size_t>(1, m.t.size() / 4)));
    nx_ = int64_t((hx - lo_[0]) / cell_) + 1;
    ny_ = int64_t((hy - lo_[1]) / cell_) + 1;
    bins_.resize(size_t(nx_ * ny_));
    for (size_t ti = 0; ti < m.t.size(); ++ti) {
      const auto& t = m.t[ti];
      const double x0 = std::min({ m.p[t[0]][0], m.p[t[1]][0], m.p[t[2]][0] });
      const double x1 = std::max({ m.p[t[0]][0], m.p[t[1]][0], m.p[t[2]][0] });
      const double y0 = std::min({ m.p[t[0]][1], m.p[t[1]][1], m.p[t[2]][1] });
      const double y1 = std::max({ m.p[t[0]][1], m.p[t[1]][1], m.p[t[2]][1] });
      for (int64_t i = cx(x0); i <= cx(x1); ++i)
        for (int64_t j = cy(y0); j <= cy(y1); ++j)
          bins_[size_t(i * ny_ + j)].push_back(int64_t(ti));
    }
  }
  bool inside(const V3& q) const
  {
    // Nudged off the grid lines: a ray through a mesh edge would count it twice or not at
    // all, and fiber points and hull vertices often share round coordinates.
    const V3 p{ q[0] + 1.2345678e-6 * (1 + std::abs(q[0])), q[1] + 2.3456789e-6 * (1 + std::abs(q[1])), q[2] };
    if (p[0] < lo_[0] || p[1] < lo_[1]) {
      return false;
    }
    const int64_t i = cx(p[0]), j = cy(p[1]);
    if (i >= nx_ || j >= ny_) {
      return false;
    }
    int hits = 0;
    for (int64_t ti : bins_[size_t(i * ny_ + j)]) {
      const auto& t = m_.t[size_t(ti)];
      const V3& a = m_.p[t[0]];
      const V3& b = m_.p[t[1]];
      const V3& c = m_.p[t[2]];
      // 2D point-in-triangle in xy, then the z of the plane above/below p.
      const double d = (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]);
      if (d == 0) {
        continue;
      }
      const double u = ((b[0] - p[0]) * (c[1] - p[1]) - (c[0] - p[0]) * (b[1] - p[1])) / d;
      const double v = ((c[0] - p[0]) * (a[1] - p[1]) - (a[0] - p[0]) * (c[1] - p[1])) / d;
      const double w = 1 - u - v;
      if (u < 0 || v < 0 || w < 0) {
        continue;
      }
      const double z = u * a[2] + v * b[2] + w * c[2];
      hits += z > p[2] ? 1 : 0;
    }
    return hits % 2 == 1;
  }

private:
  int64_t cx(double x) const { return std::min(nx_ - 1, std::max<int64_t>(0, int64_t((x - lo_[0]) / cell_))); }
  int64_t cy(double y) const { return std::min(ny_ - 1, std::max<int64_t>(0, int64_t((y - lo_[1]) / cell_))); }
  const Mesh& m_;
  std::array<double, 2> lo_;
  double cell_ = 1;
  int64_t nx_ = 1, ny_ = 1;
  std::vector<std::vector<int64_t>> bins_;
};

} // namespace meshcheck
