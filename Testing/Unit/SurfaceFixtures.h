// Closed triangle meshes with known geometry for the distance and intersection tests.
#pragma once
#include <cmath>
#include <cstdint>
#include <vector>

namespace fixtures {

struct Surface {
  std::vector<float> points;
  std::vector<int64_t> tris;
  size_t numPoints() const { return points.size() / 3; }
  size_t numTriangles() const { return tris.size() / 3; }
  int64_t add(double x, double y, double z)
  {
    points.push_back(float(x));
    points.push_back(float(y));
    points.push_back(float(z));
    return int64_t(numPoints() - 1);
  }
  void tri(int64_t a, int64_t b, int64_t c)
  {
    tris.push_back(a);
    tris.push_back(b);
    tris.push_back(c);
  }
};

/// Axis-aligned box [-hx,hx]x[-hy,hy]x[-hz,hz], 12 outward triangles; separateFaces gives
/// every face its own four points (like vtkCubeSource), so the mesh is closed only after
/// merging coincident points.
inline Surface box(double hx, double hy, double hz, bool separateFaces = false)
{
  Surface s;
  const double c[8][3] = { { -hx, -hy, -hz }, { hx, -hy, -hz }, { hx, hy, -hz }, { -hx, hy, -hz },
    { -hx, -hy, hz }, { hx, -hy, hz }, { hx, hy, hz }, { -hx, hy, hz } };
  const int f[6][4] = { { 0, 3, 2, 1 }, { 4, 5, 6, 7 }, { 0, 1, 5, 4 }, { 2, 3, 7, 6 }, { 1, 2, 6, 5 }, { 0, 4, 7, 3 } };
  if (!separateFaces) {
    for (const auto& p : c) {
      s.add(p[0], p[1], p[2]);
    }
  }
  for (const auto& q : f) {
    int64_t v[4];
    for (int k = 0; k < 4; ++k) {
      v[k] = separateFaces ? s.add(c[q[k]][0], c[q[k]][1], c[q[k]][2]) : q[k];
    }
    s.tri(v[0], v[1], v[2]);
    s.tri(v[0], v[2], v[3]);
  }
  return s;
}

/// UV sphere of radius r around c: nTheta rings, nPhi segments, poles as single points.
inline Surface sphere(double r, int nTheta, int nPhi, double cx = 0, double cy = 0, double cz = 0)
{
  Surface s;
  const int64_t north = s.add(cx, cy, cz + r);
  for (int i = 1; i < nTheta; ++i) {
    const double th = M_PI * i / nTheta;
    for (int j = 0; j < nPhi; ++j) {
      const double ph = 2 * M_PI * j / nPhi;
      s.add(cx + r * std::sin(th) * std::cos(ph), cy + r * std::sin(th) * std::sin(ph), cz + r * std::cos(th));
    }
  }
  const int64_t south = s.add(cx, cy, cz - r);
  auto ring = [&](int i, int j) { return int64_t(1 + (i - 1) * nPhi + (j % nPhi)); };
  for (int j = 0; j < nPhi; ++j) {
    s.tri(north, ring(1, j), ring(1, j + 1));
    s.tri(south, ring(nTheta - 1, j + 1), ring(nTheta - 1, j));
  }
  for (int i = 1; i + 1 < nTheta; ++i) {
    for (int j = 0; j < nPhi; ++j) {
      s.tri(ring(i, j), ring(i + 1, j), ring(i + 1, j + 1));
      s.tri(ring(i, j), ring(i + 1, j + 1), ring(i, j + 1));
    }
  }
  return s;
}

/// Closed capped cylinder of radius r and the given length along axis (0 x, 1 y, 2 z),
/// centred on the origin; n segments around, m rings along.
inline Surface cylinder(double r, double length, int axis, int n = 128, int m = 64)
{
  Surface s;
  auto put = [&](double along, double u, double v) {
    double p[3];
    p[axis] = along;
    p[(axis + 1) % 3] = u;
    p[(axis + 2) % 3] = v;
    return s.add(p[0], p[1], p[2]);
  };
  for (int i = 0; i <= m; ++i) {
    const double a = -0.5 * length + length * i / m;
    for (int j = 0; j < n; ++j) {
      const double ph = 2 * M_PI * j / n;
      put(a, r * std::cos(ph), r * std::sin(ph));
    }
  }
  const int64_t c0 = put(-0.5 * length, 0, 0), c1 = put(0.5 * length, 0, 0);
  auto at = [&](int i, int j) { return int64_t(i * n + (j % n)); };
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < n; ++j) {
      s.tri(at(i, j), at(i + 1, j + 1), at(i + 1, j));
      s.tri(at(i, j), at(i, j + 1), at(i + 1, j + 1));
    }
  }
  for (int j = 0; j < n; ++j) {
    s.tri(c0, at(0, j + 1), at(0, j));
    s.tri(c1, at(m, j), at(m, j + 1));
  }
  return s;
}

} // namespace fixtures
