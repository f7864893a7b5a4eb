// Small 3-vector helpers on plain double[3] arrays, shared by the Core sources (private header).
#pragma once

#include <cmath>

namespace be {
namespace vec3 {

inline void normalise(double* p) {
  const double n = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
  p[0] /= n;
  p[1] /= n;
  p[2] /= n;
}

inline double dot(const double* a, const double* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/// Two unit vectors completing u (unit) to an orthonormal frame: u crossed with the coordinate
/// axis it is least aligned with, then u crossed with that.
inline void tangentBasis(const double* u, double* e1, double* e2) {
  const double ax = std::abs(u[0]), ay = std::abs(u[1]), az = std::abs(u[2]);
  double a[3] = { 0, 0, 0 };
  if (ax <= ay && ax <= az)
    a[0] = 1;
  else if (ay <= az)
    a[1] = 1;
  else
    a[2] = 1;
  e1[0] = u[1] * a[2] - u[2] * a[1];
  e1[1] = u[2] * a[0] - u[0] * a[2];
  e1[2] = u[0] * a[1] - u[1] * a[0];
  normalise(e1);
  e2[0] = u[1] * e1[2] - u[2] * e1[1];
  e2[1] = u[2] * e1[0] - u[0] * e1[2];
  e2[2] = u[0] * e1[1] - u[1] * e1[0];
}

} // namespace vec3
} // namespace be
