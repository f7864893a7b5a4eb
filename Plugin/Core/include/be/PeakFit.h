// Overlap-corrected FOD peaks: the directions of k fibre populations fitted to a voxel's FOD
// as a sum of k single-fibre kernels.
//
// The maxima of a FOD with overlapping lobes are biased: at a 45-degree crossing each lobe's
// flank adds to the other's, so both maxima lie between the true directions (for the order-8
// CSD FOD of two equal fibres at 45 degrees, noise-free: about 2 degrees each). If a single
// population's FOD is the zonal kernel K(u . d) = sum_l a_l (2l+1)/(4 pi) P_l(u . d), whose
// coefficients at axis d are a_l Y_lm(d) (addition theorem; a_l = 1 is the order-lmax truncated
// delta), a voxel with k populations has approximately
//   f_lm = sum_i w_i a_l Y_lm(d_i),
// and fitting d_i, w_i to f by least squares accounts for the overlap. fit() minimises
//   sum_lm omega_l (f_lm - sum_i w_i a_l Y_lm(d_i))^2
// (omega_l: per-band weights, all 1 = the L2 distance of the two functions on the sphere) by
// Levenberg-Marquardt on the sphere: each d_i moves in the tangent plane at its current value
// (gnomonic chart), Jacobian of the directions by central differences, the weights linear.
// It starts from the given directions (the refined maxima) and weights from the linear least
// squares at those directions.
//
// The fit is refused (false, directions unchanged) when it does not describe two (or three)
// separate populations: a weight <= minWeightRatio times the largest, two directions closer
// than minSeparationAngle, a direction that moved more than maxMoveAngle from its start, or
// anything non-finite. Then the maxima are kept.
//
// No allocation in fit(); the object is immutable after construction and may be shared by
// threads.
#pragma once
#include <vector>

namespace be {

struct PeakFitParams {
  double minSeparationAngle = 25.0; ///< degrees, (0, 90): fitted axes closer than this: refused
  double maxMoveAngle = 10.0;       ///< degrees, (0, 90]: a direction moving farther: refused
  double minWeightRatio = 0.1;      ///< [0, 1): a fitted weight below this share of the largest: refused
  int maxIterations = 20;           ///< >= 1
};

class KernelPeakFit {
public:
  static constexpr int kMaxFibres = 3;
  KernelPeakFit() = default;
  /// lmax even in [2, 8]; kernel a_l and bandWeights omega_l for l = 0, 2, ..., lmax (at
  /// least lmax/2 + 1 values; omega empty: all 1). Throws std::invalid_argument on bad input
  /// (a non-finite or zero kernel, negative weights).
  KernelPeakFit(int lmax, const std::vector<double>& kernel, const std::vector<double>& bandWeights = {},
    const PeakFitParams& params = {});

  bool empty() const { return lmax_ == 0; }
  int lmax() const { return lmax_; }
  const std::vector<double>& kernel() const { return kernel_; }

  /// coeffs: the FOD's (lmax+1)(lmax+2)/2 coefficients (MRtrix basis). dirs: k in [1, 3] unit
  /// axes, the start, replaced by the fitted ones (unit; sign as the start's) on success.
  /// weights (k, may be null): the fitted w_i. relResidual (may be null): the weighted residual
  /// norm over the weighted norm of f after the fit. Returns false (dirs untouched) when the
  /// fit is refused, see above.
  bool fit(const double* coeffs, int k, double (*dirs)[3], double* weights = nullptr,
    double* relResidual = nullptr) const;

  /// The kernel's value K(t) at t = cos(angle to its axis), for tests and diagnostics.
  double kernelValue(double t) const;

private:
  int lmax_ = 0;
  int numCoeff_ = 0;
  std::vector<double> kernel_, sqrtOmega_;
  std::vector<double> bandScale_; ///< per coefficient: sqrt(omega_l) a_l
  std::vector<double> sqrtOmegaCoeff_; ///< per coefficient: sqrt(omega_l)
  PeakFitParams params_;
  double cosSeparation_ = 0, cosMaxMove_ = 0;
};

/// All MRtrix-basis functions up to even lmax (<= 8) at unit direction u into out
/// ((lmax+1)(lmax+2)/2 values); no allocation. The same values as shEvaluateDirection.
void shEvaluateMRtrix(int lmax, const double* u, double* out);

} // namespace be
