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

inline void append(Fibers& to, const Fibers& from)
{
  for (size_t i = 0; i + 1 < from.offsets.size(); ++i) {
    to.add(std::vector<float>(from.points.begin() + 3 * from.offsets[i], from.points.begin() + 3 * from.offsets[i + 1]),
      from.labels[i]);
  }
}

} // namespace fixtures
