// Shared pieces of the HARDI-model tests (TestHARDIModel, TestCSD, TestPeakFit): 3-vectors,
// axial angles, a voxel's peaks, and the phantom-like acquisition (b0s plus n directions at b).
#pragma once
#include "be/HARDIModel.h"
#include "be/GradientTable.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace dfix {

using V3 = std::array<double, 3>;
constexpr double kPi = 3.14159265358979323846;
/// Prolate tensor of the multi-tensor test voxels (mm^2/s).
const std::array<double, 3> kEvals{ 1.7e-3, 0.3e-3, 0.3e-3 };

inline double dot(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline V3 unit(const V3& a) {
  const double n = std::sqrt(dot(a, a));
  return { a[0] / n, a[1] / n, a[2] / n };
}
/// Angle between two axes (sign ignored), degrees.
inline double axialAngleDeg(const V3& a, const V3& b) {
  return std::acos(std::min(1.0, std::abs(dot(unit(a), unit(b))))) * 180 / kPi;
}
inline V3 peak(const be::VoxelResult& r, int k) {
  return { r.peaks[size_t(3 * k)], r.peaks[size_t(3 * k + 1)], r.peaks[size_t(3 * k + 2)] };
}
/// a turned by deg towards b, in their common plane.
inline V3 rotateTowards(const V3& a, const V3& b, double deg) {
  const V3 ua = unit(a);
  const double d = dot(ua, b);
  const V3 perp = unit({ b[0] - d * ua[0], b[1] - d * ua[1], b[2] - d * ua[2] });
  const double t = deg * kPi / 180;
  return { std::cos(t) * ua[0] + std::sin(t) * perp[0], std::cos(t) * ua[1] + std::sin(t) * perp[1],
    std::cos(t) * ua[2] + std::sin(t) * perp[2] };
}

/// numB0 b0 volumes plus n directions at b, as the phantom's gradient table.
struct Acquisition {
  std::vector<double> bvalues;
  std::vector<V3> directions;
};
inline Acquisition acquisition(int n = 60, double b = 3000, int numB0 = 1) {
  Acquisition a;
  for (int i = 0; i < numB0; ++i) {
    a.bvalues.push_back(0);
    a.directions.push_back({ 0, 0, 0 });
  }
  for (const V3& g : be::hemisphereDirections(n)) {
    a.bvalues.push_back(b);
    a.directions.push_back(g);
  }
  return a;
}

} // namespace dfix
