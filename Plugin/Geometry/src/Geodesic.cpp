#include "MeshOps.h"

#include <cmath>
#include <functional>
#include <limits>
#include <queue>

namespace be {
namespace detail {

namespace {

struct P3 {
  double x, y, z;
};
inline P3 at(const TriangleMesh& m, int64_t i)
{
  return { m.points[3 * size_t(i)], m.points[3 * size_t(i) + 1], m.points[3 * size_t(i) + 2] };
}
inline P3 operator-(const P3& a, const P3& b) { return { a.x - b.x, a.y - b.y, a.z - b.z }; }
inline P3 operator+(const P3& a, const P3& b) { return { a.x + b.x, a.y + b.y, a.z + b.z }; }
inline P3 operator*(const P3& a, double s) { return { a.x * s, a.y * s, a.z * s }; }
inline double dot(const P3& a, const P3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline double len(const P3& a) { return std::sqrt(dot(a, a)); }

double pointSegment(const P3& p, const P3& a, const P3& b)
{
  const P3 d = b - a;
  const double dd = dot(d, d);
  double t = dd > 0 ? dot(p - a, d) / dd : 0;
  t = std::max(0.0, std::min(1.0, t));
  return len(p - (a + d * t));
}

/// Arrival time at x from a planar front that reached y at ty and z at tz, unfolded into the
/// triangle's plane; NaN when the front's source does not see x through the edge yz.
double triangleUpdate(const P3& x, const P3& y, const P3& z, double ty, double tz)
{
  const P3 e = z - y;
  const double c = len(e);
  if (!(c > 0) || std::abs(ty - tz) > c) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  const P3 u = e * (1.0 / c);
  const P3 xy = x - y;
  const double xa = dot(xy, u);
  const double xb2 = dot(xy, xy) - xa * xa;
  if (!(xb2 > 0)) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  const double xb = std::sqrt(xb2);
  // virtual source on the other side of yz
  const double sa = (ty * ty - tz * tz + c * c) / (2 * c);
  const double sb2 = ty * ty - sa * sa;
  if (sb2 < 0) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  const double sb = -std::sqrt(sb2);
  // where the ray s->x crosses the line b = 0
  const double t = -sb / (xb - sb);
  const double a = sa + t * (xa - sa);
  if (a < 0 || a > c) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return std::sqrt((xa - sa) * (xa - sa) + (xb - sb) * (xb - sb));
}

} // namespace

std::vector<double> geodesicToZeroSet(const TriangleMesh& m, const std::vector<float>& phi)
{
  const size_t np = m.numPoints(), nt = m.numTriangles();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> D(np, inf);
  // vertex -> triangles
  std::vector<int64_t> start(np + 1, 0), tri(3 * nt);
  for (int64_t v : m.triangles) {
    ++start[size_t(v) + 1];
  }
  for (size_t i = 0; i < np; ++i) {
    start[i + 1] += start[i];
  }
  {
    std::vector<int64_t> fill(start.begin(), start.end() - 1);
    for (size_t t = 0; t < nt; ++t) {
      for (int k = 0; k < 3; ++k) {
        tri[size_t(fill[size_t(m.triangles[3 * t + k])]++)] = int64_t(t);
      }
    }
  }
  auto neg = [&](int64_t v) { return phi[size_t(v)] < 0; };
  // Exact start: distance to the zero segment inside each crossed triangle.
  for (size_t t = 0; t < nt; ++t) {
    const int64_t* v = &m.triangles[3 * t];
    const int nneg = int(neg(v[0])) + int(neg(v[1])) + int(neg(v[2]));
    if (nneg == 0 || nneg == 3) {
      continue;
    }
    P3 cross[2];
    int nc = 0;
    for (int e = 0; e < 3 && nc < 2; ++e) {
      const int64_t a = v[e], b = v[(e + 1) % 3];
      if (neg(a) != neg(b)) {
        const double fa = phi[size_t(a)], fb = phi[size_t(b)];
        const double s = fa / (fa - fb);
        cross[nc++] = at(m, a) + (at(m, b) - at(m, a)) * s;
      }
    }
    for (int k = 0; k < 3; ++k) {
      D[size_t(v[k])] = std::min(D[size_t(v[k])], pointSegment(at(m, v[k]), cross[0], cross[1]));
    }
  }
  using Item = std::pair<double, int64_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
  for (size_t i = 0; i < np; ++i) {
    if (D[i] < inf) {
      heap.push({ D[i], int64_t(i) });
    }
  }
  std::vector<char> done(np, 0);
  while (!heap.empty()) {
    const Item it = heap.top();
    heap.pop();
    const int64_t v = it.second;
    if (done[size_t(v)] || it.first > D[size_t(v)]) {
      continue;
    }
    done[size_t(v)] = 1;
    const P3 pv = at(m, v);
    for (int64_t k = start[size_t(v)]; k < start[size_t(v) + 1]; ++k) {
      const int64_t* tv = &m.triangles[3 * size_t(tri[size_t(k)])];
      for (int c = 0; c < 3; ++c) {
        const int64_t x = tv[c];
        if (x == v || done[size_t(x)]) {
          continue;
        }
        const int64_t y = tv[0] != v && tv[0] != x ? tv[0] : (tv[1] != v && tv[1] != x ? tv[1] : tv[2]);
        const P3 px = at(m, x);
        double cand = D[size_t(v)] + len(px - pv);
        if (done[size_t(y)]) {
          const double tu = triangleUpdate(px, pv, at(m, y), D[size_t(v)], D[size_t(y)]);
          if (tu == tu) {
            cand = std::min(cand, tu);
          }
        }
        if (cand < D[size_t(x)]) {
          D[size_t(x)] = cand;
          heap.push({ cand, x });
        }
      }
    }
  }
  return D;
}

} // namespace detail
} // namespace be
