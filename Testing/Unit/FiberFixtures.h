// Fiber sets for the geometry tests: the phantom's ground-truth streamlines and seeded
// synthetic bundles (straight tubes, arcs), as flat buffers with a be::FiberView onto them.
#pragma once
#include "be/GeometryTypes.h"
#include "be/Phantom.h"

#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace fixtures {

struct Fibers {
  std::vector<float> points;
  std::vector<int64_t> offsets{ 0 };
  std::vector<int32_t> labels;

  be::FiberView view() const
  {
    be::FiberView v;
    v.points = points.data();
    v.numPoints = points.size() / 3;
    v.offsets = offsets.data();
    v.numFibers = offsets.size() - 1;
    return v;
  }
  void add(const std::vector<float>& fiber, int32_t label = 0)
  {
    points.insert(points.end(), fiber.begin(), fiber.end());
    offsets.push_back(int64_t(points.size() / 3));
    labels.push_back(label);
  }
  size_t numPoints() const { return points.size() / 3; }
};

inline Fibers fromTractogram(const be::Tractogram& t, const std::string& labelArray = "Bundle")
{
  Fibers f;
  f.points = t.points;
  f.offsets = t.offsets;
  f.labels.assign(t.numStreamlines(), 0);
  for (const auto& a : t.cellData) {
    if (a.name == labelArray) {
      for (size_t i = 0; i < t.numStreamlines(); ++i) {
        f.labels[i] = int32_t(std::lround(a.values[i]));
      }
    }
  }
  return f;
}

/// The phantom's ground-truth fibers (crossing at 90 degrees by default), labelled by bundle.
inline Fibers phantom(be::PhantomConfiguration c = be::PhantomConfiguration::Crossing, int perBundle = 100)
{
  be::PhantomParams p;
  p.configuration = c;
  return fromTractogram(be::makePhantomStreamlines(p, perBundle));
}

/// n straight fibers parallel to unit axis dir through a disc of the given radius around
/// centre, from -length/2 to +length/2, points step apart; wobble adds a seeded sideways
/// sinusoid so that fibers are not perfectly straight.
inline Fibers tube(const std::array<double, 3>& centre, const std::array<double, 3>& dir, double radius, int n,
  double length, double step, unsigned seed = 1, double wobble = 0.0, int32_t label = 0)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(0, 1);
  // an orthonormal frame around dir
  std::array<double, 3> a = std::abs(dir[0]) < 0.9 ? std::array<double, 3>{ 1, 0, 0 } : std::array<double, 3>{ 0, 1, 0 };
  std::array<double, 3> u{ dir[1] * a[2] - dir[2] * a[1], dir[2] * a[0] - dir[0] * a[2], dir[0] * a[1] - dir[1] * a[0] };
  const double un = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
  for (double& x : u) {
    x /= un;
  }
  const std::array<double, 3> v{ dir[1] * u[2] - dir[2] * u[1], dir[2] * u[0] - dir[0] * u[2], dir[0] * u[1] - dir[1] * u[0] };
  Fibers f;
  const int m = int(std::floor(length / step)) + 1;
  for (int i = 0; i < n; ++i) {
    const double r = radius * std::sqrt(U(rng)), th = 2 * M_PI * U(rng), ph = 2 * M_PI * U(rng);
    std::vector<float> fiber;
    for (int k = 0; k < m; ++k) {
      const double s = -0.5 * length + k * step;
      const double w = wobble * std::sin(s / 7.0 + ph);
      const double x = r * std::cos(th) + w, y = r * std::sin(th);
      for (int c = 0; c < 3; ++c) {
        fiber.push_back(float(centre[c] + s * dir[c] + x * u[c] + y * v[c]));
      }
    }
    f.add(fiber, label);
  }
  return f;
}

/// n fibers following a curve c(s) (s in [0, length], points step apart) through a disc of
/// the given radius in the curve's normal plane (a parallel-transported frame), so the bundle
/// bends and twists with the curve; wobble as in tube().
template <typename Curve>
Fibers curved(Curve c, double radius, int n, double length, double step, unsigned seed = 1, double wobble = 0.0,
  int32_t label = 0)
{
  using A = std::array<double, 3>;
  auto sub = [](const A& a, const A& b) { return A{ a[0] - b[0], a[1] - b[1], a[2] - b[2] }; };
  auto unit = [](A a) {
    const double l = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    return A{ a[0] / l, a[1] / l, a[2] / l };
  };
  auto cross = [](const A& a, const A& b) {
    return A{ a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0] };
  };
  const int m = int(std::floor(length / step)) + 1;
  std::vector<A> pos(m), u(m), v(m);
  for (int k = 0; k < m; ++k) {
    pos[k] = c(k * step);
  }
  A t = unit(sub(c(1e-3), c(0)));
  A a = std::abs(t[0]) < 0.9 ? A{ 1, 0, 0 } : A{ 0, 1, 0 };
  u[0] = unit(cross(t, a));
  for (int k = 0; k < m; ++k) {
    const A tk = unit(sub(c(k * step + 1e-3), c(k * step - 1e-3)));
    if (k > 0) { // parallel transport: remove the tangent component of the previous u
      const double d = u[k - 1][0] * tk[0] + u[k - 1][1] * tk[1] + u[k - 1][2] * tk[2];
      u[k] = unit(A{ u[k - 1][0] - d * tk[0], u[k - 1][1] - d * tk[1], u[k - 1][2] - d * tk[2] });
    }
    v[k] = cross(tk, u[k]);
  }
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(0, 1);
  Fibers f;
  for (int i = 0; i < n; ++i) {
    const double r = radius * std::sqrt(U(rng)), th = 2 * M_PI * U(rng), ph = 2 * M_PI * U(rng);
    std::vector<float> fiber;
    for (int k = 0; k < m; ++k) {
      const double w = wobble * std::sin(k * step / 7.0 + ph);
      const double x = r * std::cos(th) + w, y = r * std::sin(th);
      for (int q = 0; q < 3; ++q) {
        fiber.push_back(float(pos[k][q] + x * u[k][q] + y * v[k][q]));
      }
    }
    f.add(fiber, label);
  }
  return f;
}

inline void append(Fibers& to, const Fibers& from)
{
  for (size_t i = 0; i + 1 < from.offsets.size(); ++i) {
    to.add(std::vector<float>(from.points.begin() + 3 * from.offsets[i], from.points.begin() + 3 * from.offsets[i + 1]),
      from.labels[i]);
  }
}

} // namespace fixtures
