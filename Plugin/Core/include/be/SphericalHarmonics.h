// Real, symmetric (even-order) spherical harmonic bases used by MRtrix3 and DIPY.
//
// Both bases are built from the orthonormal complex Y_l^m = N_l^m P_l^m(cos theta) e^{i m phi}
// with the Condon-Shortley phase (-1)^m inside P_l^m (as scipy.special.sph_harm). Coefficient
// index j = l(l+1)/2 + m, l = 0, 2, 4, ..., m = -l..l.
//
//   MRtrix (== MRtrix3 dwi2fod/sh2amp == DIPY "tournier07", legacy=False):
//     m < 0: sqrt2 Im Y_l^|m| = sqrt2 N P_l^|m| sin(|m| phi),  m = 0: Y_l^0,
//     m > 0: sqrt2 Re Y_l^m   = sqrt2 N P_l^m   cos(m phi)
//   Descoteaux07 (== DIPY "descoteaux07" with legacy=True, the DIPY 1.6 default of sh_to_sf,
//   sf_to_sh and real_sh_descoteaux):
//     m < 0: sqrt2 Re Y_l^|m| = sqrt2 N P_l^|m| cos(|m| phi),  m = 0: Y_l^0,
//     m > 0: sqrt2 Im Y_l^m   = sqrt2 N P_l^m   sin(m phi)
//   so Descoteaux07 (l, m) == MRtrix (l, -m), without any sign change.
//   DIPY's non-legacy descoteaux07 (l, m<0) differs from the legacy one by (-1)^m; it is not
//   offered here.
// Both are orthonormal on the unit sphere. Directions must be in the frame of the coefficients:
// MRtrix images refer to scanner (world) axes whatever the image affine (sh2amp output does not
// change when the NIfTI affine is rotated or x-flipped); DIPY coefficients refer to the frame of
// the gradient directions they were fitted with (usually the bvecs' voxel frame).
// Verified against DIPY 1.6.0 and MRtrix3 3.0.3 by Testing/Python/make_sh_reference.py.
#pragma once
#include <array>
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
/// Throws std::invalid_argument for odd or negative lmax.
void shEvaluate(SHBasis basis, int lmax, double theta, double phi, std::vector<double>& out);
/// Same, from a direction vector (need not be unit length; the zero vector is taken as +z).
void shEvaluateDirection(SHBasis basis, int lmax, double x, double y, double z, std::vector<double>& out);

/// Converts a coefficient vector from one basis to another (same function on the sphere).
/// in and out may be the same array.
void shConvert(SHBasis from, SHBasis to, int lmax, const float* in, float* out);

/// Sampling matrix B (dirs.size() x shCoefficientCount(lmax), row-major): B[i*C + j] = Y_j(dirs[i]).
std::vector<double> shSamplingMatrix(SHBasis basis, int lmax,
  const std::vector<std::array<double, 3>>& dirs);

/// Function values sum_j coeffs[j] Y_j(dirs[i]) (an ODF or signal sampled on a sphere).
/// coeffs holds shCoefficientCount(lmax) values.
std::vector<double> shToSphere(SHBasis basis, int lmax, const float* coeffs,
  const std::vector<std::array<double, 3>>& dirs);

/// Least-squares fit matrix F (C x N row-major, N = dirs.size()) with coeffs = F * amplitudes:
/// F = pinv([B; sqrt(smooth) L])[:, :N], L = diag(-l(l+1)), i.e. (B^T B + smooth L^2)^-1 B^T.
/// Same definition as DIPY sf_to_sh(..., smooth=smooth); smooth = 0 is the plain least squares
/// of MRtrix amp2sh. Throws std::invalid_argument for bad lmax or negative smooth.
std::vector<double> shFitMatrix(SHBasis basis, int lmax,
  const std::vector<std::array<double, 3>>& dirs, double smooth = 0.0);

} // namespace be
