// Single-fibre response for constrained spherical deconvolution (be::HARDIModel with csd):
// estimated from the most anisotropic voxels of a DWI volume, as MRtrix3 `dwi2response fa`
// (tensor FA, the top voxels, amp2response) and DIPY `auto_response_ssst` /
// `response_from_mask_ssst` (FA above 0.7) do.
//
// The response is an axially symmetric function of the angle theta between the gradient and
// the fibre, the b0-normalised signal E(theta) = S / S0 on the fitted shell. It is stored as its
// zonal spherical-harmonic coefficients r_l (m = 0, l = 0, 2, ..., lmax):
//   E(theta) = sum_l r_l Y_l0(theta),  Y_l0 = sqrt((2l+1)/(4 pi)) P_l(cos theta),
// which is one row of an MRtrix response file divided by S0 (the l = 0 value of its b = 0 row
// times Y_00 = 1/sqrt(4 pi)).
//
// Estimation (estimateResponse):
//   1. Per voxel (inside the optional mask, all used values finite and >= 0, mean b0 > 0): a
//      diffusion tensor fitted to ln S over the b0 volumes and the model's shell by weighted
//      least squares (weights S^2 of an ordinary least-squares fit first, as DIPY's WLS and
//      MRtrix dwi2tensor's first iteration); FA and the principal eigenvector e1.
//   2. Candidates: voxels with FA >= faThreshold (DIPY's fa_thr 0.7) whose eigenvalues are all
//      positive; of those the maxVoxels with the largest FA (MRtrix's -number 300; 0 = all).
//   3. r = argmin sum over candidates and shell directions of (E_i - sum_l r_l Y_l0(g_i . e1))^2
//      (amp2response without its monotonicity constraint), E = S / mean(b0 of that voxel).
// Fewer than minVoxels candidates throws std::runtime_error whose message gives the count,
// the threshold, and suggests lowering it or giving the response by hand.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace be {

class HARDIModel;

struct ResponseParams {
  double faThreshold = 0.7;   ///< in (0, 1)
  size_t maxVoxels = 300;     ///< the most anisotropic voxels used; 0 = every candidate
  size_t minVoxels = 20;      ///< fewer candidates: error (>= 1)
  int lmax = 8;               ///< even, 0..8: the response's order (the FOD's at most)
};

struct SingleFiberResponse {
  double bValue = 0;                    ///< of the shell (the model's)
  std::vector<double> coefficients;     ///< r_l, l = 0, 2, ..., lmax (see above)
  size_t voxels = 0;                    ///< voxels used
  size_t candidates = 0;                ///< voxels at or above the FA threshold
  double meanFA = 0;                    ///< of the voxels used
  double minFA = 0;                     ///< of the voxels used
  std::array<double, 3> eigenvalues{};  ///< mean tensor eigenvalues of the voxels used, mm^2/s
  double meanS0 = 0;                    ///< mean b0 of the voxels used
  /// E at angle theta (radians) to the fibre.
  double value(double theta) const;
};

/// Zonal coefficients (l = 0, 2, ..., lmax) of exp(-b (l1 cos^2 + l2 sin^2)), the normalised
/// signal of a cylindrically symmetric tensor with axial/radial diffusivities l1/l2 (mm^2/s)
/// at b (s/mm^2): a response given as DIPY's (evals, S0) pair. Gauss-Legendre quadrature,
/// exact to rounding for these smooth functions.
std::vector<double> tensorResponse(double b, double axial, double radial, int lmax);

/// Estimates the response from a DWI volume: signal is numVoxels x model.numVolumes(),
/// voxel-major, in the model's gradient table order; mask (optional, numVoxels) selects voxels
/// (nonzero). Uses the model's b0 volumes and shell. Throws std::invalid_argument on bad
/// parameters or a model without a gradient table, std::runtime_error with a message on too
/// few anisotropic voxels. Deterministic.
SingleFiberResponse estimateResponse(const HARDIModel& model, const float* signal, size_t numVoxels,
  const uint8_t* mask, const ResponseParams& params);

} // namespace be
