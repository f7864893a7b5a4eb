// Real, symmetric (even-order) spherical harmonic bases used by MRtrix3 and DIPY.
#pragma once
#include <vector>

namespace be {

enum class SHBasis {
  MRtrix = 0,        ///< MRtrix3 (dwi2fod output) == DIPY "tournier07" (non-legacy)
  Descoteaux07 = 1,  ///< DIPY "descoteaux07" (legacy=True, DIPY 1.6's default)
};

/// Number of coefficients for even lmax: (lmax+1)(lmax+2)/2. Returns -1 for odd/negative lmax.
int shCoefficientCount(int lmax);
/// lmax from a coefficient count; -1 when the count is not (l+1)(l+2)/2 for even l.
int shLmaxFromCount(int count);

/// Evaluates all basis functions of `basis` up to lmax at direction (theta polar from +z, phi
/// azimuth from +x): out.size() == shCoefficientCount(lmax), index j = l(l+1)/2 + m.
void shEvaluate(SHBasis basis, int lmax, double theta, double phi, std::vector<double>& out);
/// Same, from a unit vector.
void shEvaluateDirection(SHBasis basis, int lmax, double x, double y, double z, std::vector<double>& out);

/// Converts a coefficient vector from one basis to another (same function on the sphere).
void shConvert(SHBasis from, SHBasis to, int lmax, const float* in, float* out);

} // namespace be
