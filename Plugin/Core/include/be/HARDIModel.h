// HARDI model: constant-solid-angle Q-ball ODF (Aganj et al. 2010) or constrained spherical
// deconvolution FOD (Tournier et al. 2007) in real symmetric spherical harmonics, GFA, peaks
// and an isotropic / single / multiple fibre classification (ISMI).
//
// Per voxel (fitVoxel):
//   0. Masked (valid = false, every output 0, status says why): a NaN/Inf among the volumes
//      used (b0s and the fitted shell), a negative value (unless maskNegativeSignal is false:
//      then clipped like DIPY), or a mean b0 <= 0.
//   1. Signal clipped below at minSignal, normalised by the mean of the b0 volumes:
//      E_i = S_i / mean(S_b0)  (DIPY normalize_data; E and ln(-ln E) in float32 as there).
//   2. CSA: E clipped to [csaClipMin, csaClipMax] = [0.001, 0.999], y_i = ln(-ln E_i), over the
//      volumes of one shell. Coefficients of the ODF
//        c_00 = 1 / (2 sqrt(pi))                     (the ODF integrates to 1),
//        c_lm = P_l(0) (-l (l+1)) / (8 pi) * a_lm,   l >= 2,
//      with a = (B^T B + lambda L^2)^-1 B^T y, L = diag(-l(l+1)) (Laplace-Beltrami
//      regularisation, Descoteaux et al. 2007), B the SH basis at the shell's directions.
//      This is DIPY 1.6 CsaOdfModel(gtab, sh_order, smooth=lambda) term for term; with csa =
//      false it is DIPY QballModel (c_lm = P_l(0) a_lm, a fitted to E, no [0.001, 0.999] clip).
//      Coefficients are in the MRtrix3 basis (be::SHBasis::MRtrix) in the frame of the given
//      directions (world); the ODF is the same function DIPY's descoteaux07 coefficients give.
//      Everything below works from the coefficients rounded to float (VoxelResult::sh), so
//      fromSH(sh) reproduces fitVoxel bit for bit.
//   2'. CSD (csd = true; Tournier et al. 2007, as MRtrix3 dwi2fod csd): E normalised as in 1
//      (clipped at minSignal, no CSA clip). With the single-fibre response r_l (csdResponse,
//      be/SingleFiberResponse.h) the forward model is s_lm = k_l f_lm, k_l = sqrt(4 pi/(2l+1)) r_l
//      (Funk-Hecke), M = B diag(k). Initial FOD: the unconstrained order-4 deconvolution
//      (normal equations of M's order-4 columns). Then, with H the constraint directions
//      (csdConstraintDirections, default 300, hemisphereDirections) where the FOD is below
//      tau * (mean FOD amplitude, c_00 / sqrt(4 pi)) (tau = csdTau, default 0 as MRtrix):
//        (M^T M + mu I + lambda^2 B_H^T B_H) f = M^T E,  lambda = csdLambda * 50 r_0 / |dirs|,
//      mu = csdNormLambda * 2e-4 (M^T M)_00 (MRtrix's neg_lambda / norm_lambda scaling),
//      repeated until the set H no longer changes (at most csdMaxIterations). If the initial
//      FOD is nowhere below the threshold the unconstrained full-order solution is tried first
//      (as DIPY). The coefficients are the FOD (MRtrix basis, world frame); steps 4-5 find its
//      peaks the same way. The anisotropy (VoxelResult::gfa) is then the GFA of the CSA ODF of
//      the same signal (step 2 with csa, order min(shOrder, 6), lambda), not of the FOD: the
//      deconvolved FOD of an isotropic voxel is mostly amplified noise with a GFA of 0.7-0.85
//      at SNR 30, while the CSA GFA separates isotropic from fibre voxels as for the CSA model
//      (so fromSH on CSD coefficients gives the FOD's own GFA, unlike fitVoxel).
//   3. GFA = sqrt(1 - c_00^2 / sum c_lm^2) = std / rms of the ODF over the sphere (DIPY
//      CsaOdfFit.gfa).
//   4. Peaks: the ODF sampled (float) on the sphere mesh's vertices (default: icosphere level 4,
//      1281 vertices 4.3 degrees apart); local maxima = vertices greater than at least one
//      neighbour and >= all (DIPY local_maxima); each is refined on the continuous SH function
//      (Newton iterations in the tangent plane, in double; unless refinePeaks is false, then the
//      vertex itself); kept when (value - m) >= relativePeakThreshold * (largest - m), m =
//      max(0, min over the vertices), then in decreasing order unless within
//      minSeparationAngle of a kept peak (axes: |cos| is compared), at most maxPeaks (DIPY
//      peak_directions). Directions are unit axes with z > 0 (or z == 0 and y > 0, ...), in the
//      frame of the gradient directions; values are the ODF there. An ODF whose range over the
//      vertices is below 1e-6 of its magnitude (an isotropic voxel without noise) has no peaks.
//   4'. Overlap correction (CSD with a gradient table and peakOverlapFit): where two or three
//      peaks are kept, the FOD is fitted as a sum of that many single-fibre kernels, weighted
//      least squares over the coefficients started from the maxima (be/PeakFit.h), and the
//      fitted directions replace the maxima (values: the FOD there, sorted again), unless the fit
//      is refused (a weight below 0.1 of the largest, directions closer than
//      minSeparationAngle, one moved by more than 10 degrees). The kernel is this model's own
//      FOD of the noise-free response signal (the same deconvolution), its zonal part averaged
//      over 15 axes; band weights |k_l / k_0| (see setUpPeakFit). One-peak voxels are untouched.
//   5. ISMI, defined below: 0 isotropic, 1 single, 2 multiple fibre population.
//
// ISMI definition. With ratio r = (v2 - m) / (v1 - m) of the second to the first kept peak
// (0 with fewer than 2 peaks; v, m as in step 4):
//   class 0 (isotropic) when GFA <  ismiGFAThreshold (or there is no peak),
//   class 2 (multiple)  when GFA >= ismiGFAThreshold and r >= ismiMultipleRatio,
//   class 1 (single)    otherwise.
//   ISMIIndex = GFA / ismiGFAThreshold in [0, 1) for class 0, 1 + r in [1, 2] otherwise, so
//   class = ISMIIndex < 1 ? 0 : ISMIIndex >= 1 + ismiMultipleRatio ? 2 : 1.
//   Per model: the GFA threshold applies to the CSA GFA for both CSA and CSD (see 2'), so the
//   same value (0.35 at b = 3000) holds; the ratio r is of FOD peaks for CSD, whose second
//   lobes are sharper and whose spurious lobes smaller than the ODF's, so 0.6 holds as well
//   (ISMI accuracy on the 45-degree phantom at SNR 60: see Testing/Python/test_hardi_model.py).
//
// Thread safety: the model is immutable after construction; fitVoxel and fromSH are const and
// may run concurrently, each thread with its own Workspace. They do not allocate or throw for any
// voxel data (bad voxels come back with valid = false); only a Workspace made for another model
// object (copies included) is refused (std::invalid_argument). Results are deterministic: the
// same on every run and thread count.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "be/PeakFit.h"
#include "be/SphereMesh.h"

namespace be {

struct HARDIModelParams {
  int shOrder = 6;                     ///< even, 2..8
  double lambda = 0.006;               ///< Laplace-Beltrami regularisation (DIPY `smooth`), >= 0
  bool csa = true;                     ///< false: plain Q-ball (Descoteaux 2007, DIPY QballModel)
  /// true: constrained spherical deconvolution (csa and lambda are then unused), see above.
  bool csd = false;
  /// CSD: zonal coefficients r_l (l = 0, 2, ..., at least shOrder) of the single-fibre response,
  /// the b0-normalised signal on the fitted shell (be/SingleFiberResponse.h); r_0 > 0. Extra
  /// coefficients beyond shOrder are ignored.
  std::vector<double> csdResponse;
  double csdLambda = 1.0;              ///< weight of the non-negativity rows (MRtrix neg_lambda), > 0
  double csdNormLambda = 1.0;          ///< minimum-norm regularisation (MRtrix norm_lambda), >= 0
  /// FOD amplitudes below tau * mean amplitude are constrained, in [0, 1): 0 as MRtrix
  /// (threshold 0); DIPY uses 0.1.
  double csdTau = 0.0;
  int csdMaxIterations = 50;           ///< >= 1
  int csdConstraintDirections = 300;   ///< constraint directions (hemisphereDirections), 50..2000
  double b0Threshold = 50.0;           ///< volumes with b <= this are b0 (DIPY's default)
  /// b-value of the shell to fit (within shellTolerance); 0: the shell with the most volumes
  /// (ties: the larger b). Volumes that are neither b0 nor in the shell are ignored.
  double shellBValue = 0.0;
  double shellTolerance = 100.0;       ///< s/mm^2; b-values this close are one shell
  double minSignal = 1e-5;             ///< signal clipped below to this before normalisation
  double csaClipMin = 0.001;           ///< E clipped to [csaClipMin, csaClipMax] before ln(-ln E)
  double csaClipMax = 0.999;
  /// Voxels with a negative value are masked (status NegativeSignal); false: clipped to
  /// minSignal like DIPY does.
  bool maskNegativeSignal = true;

  int sphereSubdivisions = 4;          ///< icosphere level used when no SphereMesh is given
  double minSeparationAngle = 25.0;    ///< degrees, in [0, 90]
  double relativePeakThreshold = 0.5;  ///< in [0, 1]
  int maxPeaks = 3;                    ///< 1..3
  bool refinePeaks = true;             ///< false: peaks are sphere vertices, as DIPY (up to float rounding)
  /// CSD with a gradient table: with two or more peaks, correct their directions for the
  /// overlap of the lobes (step 4'; be/PeakFit.h). Ignored by CSA/Q-ball and SH-only models.
  bool peakOverlapFit = true;

  /// GFA below this: isotropic (class 0); in (0, 1]. Depends on b-value and SNR (noise alone
  /// gives a CSA GFA of ~0.2 at b = 3000, SNR 30, ~0.37 at SNR 10): 0.35 lies between the
  /// isotropic background (99th percentile 0.29) and the crossings (1st percentile 0.40) of the
  /// default phantom (b = 3000, 60 directions) at SNR 30.
  double ismiGFAThreshold = 0.35;
  /// Second/first peak ratio from which a voxel is multiple; in (0, 1]. Above
  /// relativePeakThreshold it keeps noise-level second peaks of single fibres out (SNR 10).
  double ismiMultipleRatio = 0.6;
};

enum class VoxelStatus : uint8_t {
  Ok = 0,
  NonFinite = 1,       ///< NaN or Inf in the signal, or coefficients NaN, Inf or of norm > 1e30
  NoB0Signal = 2,      ///< mean b0 <= 0 (all-zero voxel, background)
  NegativeSignal = 3,  ///< a negative value and maskNegativeSignal
  ZeroODF = 4,         ///< fromSH: all coefficients zero
};

struct VoxelResult {
  static constexpr int kMaxCoefficients = 45; ///< order 8
  static constexpr int kMaxPeaks = 3;
  std::array<float, kMaxCoefficients> sh{};  ///< ODF coefficients, MRtrix basis; numCoefficients() used
  float gfa = 0;
  std::array<float, 3 * kMaxPeaks> peaks{};  ///< unit axes, zero beyond peakCount
  std::array<float, kMaxPeaks> peakValues{}; ///< ODF value at each peak, decreasing
  uint8_t peakCount = 0;
  uint8_t ismi = 0;                          ///< 0 isotropic, 1 single, 2 multiple
  float ismiIndex = 0;                       ///< in [0, 2], see the header comment
  bool valid = false;                        ///< false: masked, every output zero
  VoxelStatus status = VoxelStatus::Ok;
};

class HARDIModel {
public:
  /// Per-thread scratch memory: create one per thread (allocates), then reuse for every voxel.
  class Workspace {
  public:
    explicit Workspace(const HARDIModel& model);

  private:
    friend class HARDIModel;
    const HARDIModel* owner_;
    std::vector<double> y_, coeff_;
    std::vector<float> odf_;
    std::vector<uint32_t> candidates_;
    std::vector<double> q_, chol_, fod_, h_; ///< CSD
    std::vector<uint8_t> small_, smallPrev_, inSet_;  ///< CSD
  };

  /// Model for DWI data: bvalues/directions per volume (world unit vectors; b0 rows may be
  /// zero). The sphere defaults to SphereMesh::icosphere(params.sphereSubdivisions). Throws
  /// std::invalid_argument with a message for: bad parameters, no gradient table, bvalues and
  /// directions of different length, non-finite or negative b-values, non-unit (|1-|g|| > 1e-2)
  /// or non-finite directions of diffusion-weighted volumes, no b0 volume, no shell (or none at
  /// shellBValue), fewer shell directions than SH coefficients or directions that do not
  /// determine them (e.g. repeated), a sphere with fewer than 2 vertices or no edges.
  HARDIModel(const HARDIModelParams& params, const std::vector<double>& bvalues,
    const std::vector<std::array<double, 3>>& directions, SphereMesh sphere = {});
  /// Model for SH input only (fromSH); fitVoxel then throws std::logic_error.
  explicit HARDIModel(const HARDIModelParams& params, SphereMesh sphere = {});

  /// signal: numVolumes() values of one voxel, in the order of the gradient table.
  void fitVoxel(const float* signal, Workspace& ws, VoxelResult& out) const;
  void fitVoxel(const double* signal, Workspace& ws, VoxelResult& out) const;
  /// coeffs: numCoefficients() ODF coefficients (MRtrix basis, order params().shOrder).
  /// Everything but the fit, as fitVoxel does it: fitVoxel(s) == fromSH(fitVoxel(s).sh).
  void fromSH(const float* coeffs, Workspace& ws, VoxelResult& out) const;

  /// ODF value at a direction (need not be unit) for coefficients as fromSH takes them.
  double odfValue(const float* coeffs, const std::array<double, 3>& direction) const;

  int numCoefficients() const { return numCoeff_; }
  int numVolumes() const { return numVolumes_; }                 ///< 0 for an SH-only model
  const HARDIModelParams& params() const { return params_; }
  const SphereMesh& sphere() const { return sphere_; }
  double shellBValue() const { return shellB_; }                 ///< b of the fitted shell
  const std::vector<int>& shellVolumes() const { return dwi_; }  ///< volumes fitted
  const std::vector<int>& b0Volumes() const { return b0_; }
  const std::vector<double>& bValues() const { return bvalues_; }                    ///< per volume
  const std::vector<std::array<double, 3>>& directions() const { return directions_; } ///< per volume, unit (b0: as given)
  /// The single-fibre FOD kernel of step 4' (empty unless CSD with peakOverlapFit).
  const KernelPeakFit& peakFit() const { return peakFit_; }

private:
  template <typename T> void fitImpl(const T* signal, Workspace& ws, VoxelResult& out) const;
  void analyse(Workspace& ws, VoxelResult& out, double gfaOverride = -1.0) const;
  double evaluate(const double* c, const double* u) const;
  void refine(const double* c, double* u, double& value) const;
  void checkWorkspace(const Workspace& ws) const;
  void setUpSphere(SphereMesh sphere);
  void setUpCSD(const std::vector<std::array<double, 3>>& shellDirs);
  bool deconvolve(Workspace& ws) const;
  void setUpPeakFit(const std::vector<std::array<double, 3>>& shellDirs);

  HARDIModelParams params_;
  int numCoeff_ = 0;
  int numVolumes_ = 0;
  double shellB_ = 0;
  std::vector<int> b0_, dwi_;
  std::vector<double> bvalues_;
  std::vector<std::array<double, 3>> directions_;
  // CSD (Tournier 2007): M = B diag(k), k_l = sqrt(4 pi / (2l+1)) r_l.
  std::vector<double> csdM_;      ///< dwi_.size() x numCoeff_, row-major
  std::vector<double> csdP_;      ///< M^T M, numCoeff_ x numCoeff_
  std::vector<double> csdInit_;   ///< inverse of the order-4 block of P (initial estimate)
  std::vector<double> csdB_;      ///< constraint directions x numCoeff_, row-major
  std::vector<double> csdGfaFit_; ///< CSA fit of order min(shOrder, 6) for the CSD anisotropy
  int csdInitCoeff_ = 0, csdDirs_ = 0, csdGfaCoeff_ = 0;
  double csdLambda2_ = 0, csdMeanY_ = 0;
  std::vector<double> fit_;      ///< dwi_.size() x numCoeff_, row-major, CSA/Q-ball factors folded in
  SphereMesh sphere_;
  std::vector<float> sampling_;  ///< sphere vertices x numCoeff_, column-major (one column per coefficient)
  std::vector<uint32_t> nbr_;    ///< vertex neighbours, nbrWidth_ per vertex (padded)
  size_t nbrWidth_ = 0;
  std::vector<double> legA_, legB_, legMM_, legM1_; ///< Legendre recurrence coefficients
  double cosSeparation_ = 0;
  double refineStep_ = 0;        ///< largest Newton step, radians
  KernelPeakFit peakFit_;        ///< step 4' (CSD with peakOverlapFit)
};

} // namespace be
