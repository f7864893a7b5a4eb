// Q-ball / CSA HARDI model: fit, GFA, peaks, ISMI. Definitions in be/HARDIModel.h; the CSA
// formulas follow DIPY 1.6 (dipy/reconst/shm.py CsaOdfModel, QballBaseModel, normalize_data,
// _gfa_sh) and the peak search DIPY's peak_directions / local_maxima / remove_similar_vertices.
#include "be/HARDIModel.h"
#include "be/SphericalHarmonics.h"

#include "Vec3.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

namespace be {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kSqrt2 = 1.41421356237309504880;

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", v);
  return buf;
}

void require(bool ok, const std::string& what) {
  if (!ok)
    throw std::invalid_argument("HARDIModel: " + what);
}

void validate(const HARDIModelParams& p) {
  require(p.shOrder >= 2 && p.shOrder <= 8 && p.shOrder % 2 == 0,
    "shOrder must be even and in [2, 8], got " + std::to_string(p.shOrder));
  require(std::isfinite(p.lambda) && p.lambda >= 0, "lambda must be finite and >= 0, got " + num(p.lambda));
  require(std::isfinite(p.b0Threshold) && p.b0Threshold >= 0,
    "b0Threshold must be finite and >= 0, got " + num(p.b0Threshold));
  require(std::isfinite(p.shellBValue) && p.shellBValue >= 0,
    "shellBValue must be finite and >= 0, got " + num(p.shellBValue));
  require(std::isfinite(p.shellTolerance) && p.shellTolerance >= 0,
    "shellTolerance must be finite and >= 0, got " + num(p.shellTolerance));
  require(std::isfinite(p.minSignal) && p.minSignal > 0, "minSignal must be finite and > 0, got " + num(p.minSignal));
  require(p.csaClipMin > 0 && p.csaClipMin < p.csaClipMax && p.csaClipMax < 1,
    "need 0 < csaClipMin < csaClipMax < 1, got " + num(p.csaClipMin) + ", " + num(p.csaClipMax));
  require(p.sphereSubdivisions >= 0 && p.sphereSubdivisions <= 7,
    "sphereSubdivisions must be in [0, 7], got " + std::to_string(p.sphereSubdivisions));
  require(p.minSeparationAngle >= 0 && p.minSeparationAngle <= 90,
    "minSeparationAngle must be in [0, 90] degrees, got " + num(p.minSeparationAngle));
  require(p.relativePeakThreshold >= 0 && p.relativePeakThreshold <= 1,
    "relativePeakThreshold must be in [0, 1], got " + num(p.relativePeakThreshold));
  require(p.maxPeaks >= 1 && p.maxPeaks <= VoxelResult::kMaxPeaks,
    "maxPeaks must be in [1, 3], got " + std::to_string(p.maxPeaks));
  require(p.ismiGFAThreshold > 0 && p.ismiGFAThreshold <= 1,
    "ismiGFAThreshold must be in (0, 1], got " + num(p.ismiGFAThreshold));
  require(p.ismiMultipleRatio > 0 && p.ismiMultipleRatio <= 1,
    "ismiMultipleRatio must be in (0, 1], got " + num(p.ismiMultipleRatio));
  if (p.csd) {
    require(std::isfinite(p.csdLambda) && p.csdLambda > 0, "csdLambda must be finite and > 0, got " + num(p.csdLambda));
    require(p.csdTau >= 0 && p.csdTau < 1, "csdTau must be in [0, 1), got " + num(p.csdTau));
    require(p.csdMaxIterations >= 1, "csdMaxIterations must be >= 1, got " + std::to_string(p.csdMaxIterations));
    require(p.csdConstraintDirections >= 50 && p.csdConstraintDirections <= 2000,
      "csdConstraintDirections must be in [50, 2000], got " + std::to_string(p.csdConstraintDirections));
    require(std::isfinite(p.csdNormLambda) && p.csdNormLambda >= 0,
      "csdNormLambda must be finite and >= 0, got " + num(p.csdNormLambda));
  }
}

/// P_l(0) for even l: (-1)^(l/2) (l-1)!! / l!!.
double legendreAtZero(int l) {
  double v = 1.0;
  for (int k = 2; k <= l; k += 2)
    v *= -double(k - 1) / double(k);
  return v;
}

/// Axes are reported in one hemisphere: z > 0, or z == 0 and y > 0, or z == y == 0 and x > 0.
inline void canonicalAxis(double* u) {
  const bool flip = u[2] < 0 || (u[2] == 0 && (u[1] < 0 || (u[1] == 0 && u[0] < 0)));
  if (flip) {
    u[0] = -u[0];
    u[1] = -u[1];
    u[2] = -u[2];
  }
}

} // namespace

// ---- construction -------------------------------------------------------------------------

HARDIModel::Workspace::Workspace(const HARDIModel& model)
  : owner_(&model), y_(model.dwi_.size()), coeff_(size_t(model.numCoeff_)), odf_(model.sphere_.vertices.size()),
    candidates_(model.sphere_.vertices.size()) {
  if (model.csdDirs_ > 0) {
    const size_t c = size_t(model.numCoeff_), nd = size_t(model.csdDirs_);
    q_.resize(c);
    chol_.resize(c * c);
    fod_.resize(nd);
    h_.resize(c * c);
    inSet_.resize(nd);
    small_.resize(nd);
    smallPrev_.resize(nd);
  }
}

void HARDIModel::setUpSphere(SphereMesh sphere) {
  if (sphere.vertices.empty())
    sphere = SphereMesh::icosphere(params_.sphereSubdivisions);
  require(sphere.vertices.size() >= 2, "the sphere needs at least 2 vertices");
  require(!sphere.edges.empty(), "the sphere has no edges (needed to find local maxima)");
  for (const auto& e : sphere.edges)
    require(e[0] < sphere.vertices.size() && e[1] < sphere.vertices.size() && e[0] != e[1],
      "the sphere has an edge out of range or joining a vertex to itself");
  for (const auto& v : sphere.vertices) {
    const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    require(std::isfinite(n) && std::abs(n - 1.0) < 1e-6, "sphere vertices must be unit vectors");
  }
  sphere_ = std::move(sphere);
  // Neighbours for the local-maximum test: a table as wide as the largest degree, shorter
  // rows padded with their first neighbour (a vertex without neighbours with itself, which
  // makes it no maximum, as in DIPY).
  {
    const size_t nv = sphere_.vertices.size();
    std::vector<std::vector<uint32_t>> lists(nv);
    for (const auto& e : sphere_.edges) {
      lists[e[0]].push_back(e[1]);
      lists[e[1]].push_back(e[0]);
    }
    nbrWidth_ = 1;
    for (const auto& l : lists)
      nbrWidth_ = std::max(nbrWidth_, l.size());
    nbr_.assign(nv * nbrWidth_, 0);
    for (size_t i = 0; i < nv; ++i)
      for (size_t k = 0; k < nbrWidth_; ++k)
        nbr_[i * nbrWidth_ + k] = lists[i].empty() ? uint32_t(i) : k < lists[i].size() ? lists[i][k] : lists[i][0];
  }

  const size_t nv = sphere_.vertices.size(), c = size_t(numCoeff_);
  const std::vector<double> b = shSamplingMatrix(SHBasis::MRtrix, params_.shOrder, sphere_.vertices);
  sampling_.resize(nv * c);
  for (size_t i = 0; i < nv; ++i)
    for (size_t j = 0; j < c; ++j)
      sampling_[j * nv + i] = float(b[i * c + j]);

  // Recurrence coefficients of the orthonormal associated Legendre functions (the same
  // recurrences as SphericalHarmonics.cpp, tabulated so that evaluate() takes no square roots).
  const int L = params_.shOrder;
  legA_.assign(size_t(L + 1) * size_t(L + 1), 0.0);
  legB_.assign(size_t(L + 1) * size_t(L + 1), 0.0);
  legMM_.assign(size_t(L + 1), 0.0);
  legM1_.assign(size_t(L + 1), 0.0);
  for (int m = 0; m <= L; ++m) {
    legMM_[size_t(m)] = m > 0 ? -std::sqrt((2.0 * m + 1.0) / (2.0 * m)) : 1.0;
    legM1_[size_t(m)] = std::sqrt(2.0 * m + 3.0);
    for (int l = m + 2; l <= L; ++l) {
      const double l2 = double(l) * l, m2 = double(m) * m, lm1 = double(l - 1) * (l - 1);
      legA_[size_t(l * (L + 1) + m)] = std::sqrt((4.0 * l2 - 1.0) / (l2 - m2));
      legB_[size_t(l * (L + 1) + m)] = std::sqrt((lm1 - m2) / (4.0 * lm1 - 1.0));
    }
  }
  cosSeparation_ = std::cos(params_.minSeparationAngle * kPi / 180.0);
  // Newton steps are kept within about one mesh spacing: the seed is a vertex next to the
  // maximum, and a longer step could only reach a different maximum.
  refineStep_ = std::max(1e-3, sphere_.meanEdgeAngle());
}

HARDIModel::HARDIModel(const HARDIModelParams& params, SphereMesh sphere) : params_(params) {
  validate(params_);
  numCoeff_ = shCoefficientCount(params_.shOrder);
  setUpSphere(std::move(sphere));
}

HARDIModel::HARDIModel(const HARDIModelParams& params, const std::vector<double>& bvalues,
  const std::vector<std::array<double, 3>>& directions, SphereMesh sphere)
  : params_(params) {
  validate(params_);
  numCoeff_ = shCoefficientCount(params_.shOrder);
  require(!bvalues.empty(), "no gradient table (no b-values)");
  require(bvalues.size() == directions.size(), std::to_string(bvalues.size()) + " b-values but " +
    std::to_string(directions.size()) + " gradient directions");
  require(bvalues.size() < size_t(std::numeric_limits<int>::max()), "too many volumes");
  numVolumes_ = int(bvalues.size());
  bvalues_ = bvalues;
  directions_ = directions;

  std::vector<int> weighted;
  for (int i = 0; i < numVolumes_; ++i) {
    const double b = bvalues[size_t(i)];
    require(std::isfinite(b) && b >= 0, "b-value of volume " + std::to_string(i) + " is " + num(b));
    if (b <= params_.b0Threshold) {
      b0_.push_back(i);
      continue;
    }
    const auto& g = directions[size_t(i)];
    const double n = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    require(std::isfinite(n) && std::abs(n - 1.0) <= 1e-2, "gradient direction of volume " + std::to_string(i) +
      " (b = " + num(b) + ") is not a unit vector (length " + num(n) + ")");
    weighted.push_back(i);
  }
  require(!b0_.empty(), "no b0 volume (b <= " + num(params_.b0Threshold) +
    "): the model normalises the signal by the mean b0");
  require(!weighted.empty(), "no diffusion-weighted volume (b > " + num(params_.b0Threshold) + ")");

  // Shells: b-values sorted, a new shell wherever the gap to the shell's first b-value exceeds
  // the tolerance.
  std::vector<int> order = weighted;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return bvalues[size_t(a)] < bvalues[size_t(b)]; });
  struct Shell {
    double first = 0, sum = 0;
    std::vector<int> volumes;
  };
  std::vector<Shell> shells;
  for (int i : order) {
    const double b = bvalues[size_t(i)];
    if (shells.empty() || b - shells.back().first > params_.shellTolerance)
      shells.push_back(Shell{ b, 0.0, {} });
    shells.back().sum += b;
    shells.back().volumes.push_back(i);
  }
  const Shell* chosen = nullptr;
  if (params_.shellBValue > 0) {
    double best = std::numeric_limits<double>::infinity();
    for (const Shell& s : shells) {
      const double d = std::abs(s.sum / double(s.volumes.size()) - params_.shellBValue);
      if (d <= params_.shellTolerance && d < best) {
        best = d;
        chosen = &s;
      }
    }
    require(chosen != nullptr, "no shell at b = " + num(params_.shellBValue) + " (tolerance " +
      num(params_.shellTolerance) + ")");
  } else {
    for (const Shell& s : shells)
      if (!chosen || s.volumes.size() >= chosen->volumes.size())
        chosen = &s; // ascending b, so ties go to the larger b
  }
  dwi_ = chosen->volumes;
  std::sort(dwi_.begin(), dwi_.end());
  shellB_ = chosen->sum / double(chosen->volumes.size());

  const size_t n = dwi_.size(), c = size_t(numCoeff_);
  require(n >= c, "the shell at b = " + num(shellB_) + " has " + std::to_string(n) +
    " directions, fewer than the " + std::to_string(c) + " coefficients of order " +
    std::to_string(params_.shOrder) + (params_.shOrder > 2 ? " (use a lower order)" : ""));
  std::vector<std::array<double, 3>> dirs(n);
  for (size_t k = 0; k < n; ++k) {
    const auto& g = directions[size_t(dwi_[k])];
    const double len = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    dirs[k] = { g[0] / len, g[1] / len, g[2] / len };
  }
  {
    // The unregularised design must have full rank: repeated (or antipodal) directions count once.
    const std::vector<double> b = shSamplingMatrix(SHBasis::MRtrix, params_.shOrder, dirs);
    const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> bm(
      b.data(), Eigen::Index(n), Eigen::Index(c));
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(bm);
    const auto& s = svd.singularValues();
    require(s(s.size() - 1) > 1e-6 * s(0), "the " + std::to_string(n) +
      " directions of the shell at b = " + num(shellB_) + " do not determine the " + std::to_string(c) +
      " coefficients of order " + std::to_string(params_.shOrder) + " (repeated or antipodal directions?)");
  }
  // a = (B^T B + lambda L^2)^-1 B^T y, then the Funk-Radon (and for CSA Laplace-Beltrami)
  // eigenvalues per band.
  // Stored transposed (one row of C per measurement) for the per-voxel product.
  const std::vector<double> f = shFitMatrix(SHBasis::MRtrix, params_.shOrder, dirs, params_.lambda);
  fit_.resize(c * n);
  for (int l = 0; l <= params_.shOrder; l += 2) {
    const double p0 = legendreAtZero(l);
    const double k = params_.csa ? p0 * (-double(l) * (l + 1)) / (8.0 * kPi) : p0;
    for (int m = -l; m <= l; ++m) {
      const size_t j = size_t(l * (l + 1) / 2 + m);
      for (size_t i = 0; i < n; ++i)
        fit_[i * c + j] = f[j * n + i] * k;
    }
  }
  for (auto& g : directions_) {
    const double len = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    if (len > 0 && std::isfinite(len))
      g = { g[0] / len, g[1] / len, g[2] / len };
  }
  if (params_.csd) {
    // The CSA ODF whose GFA is the CSD model's anisotropy, at order min(shOrder, 6), where
    // the ISMI threshold was set (higher orders add noise to the GFA).
    const int og = std::min(params_.shOrder, 6);
    csdGfaCoeff_ = shCoefficientCount(og);
    const size_t cg = size_t(csdGfaCoeff_);
    const std::vector<double> fg = shFitMatrix(SHBasis::MRtrix, og, dirs, params_.lambda);
    csdGfaFit_.resize(n * cg);
    for (int l = 0; l <= og; l += 2) {
      const double k = legendreAtZero(l) * (-double(l) * (l + 1)) / (8.0 * kPi);
      for (int m = -l; m <= l; ++m) {
        const size_t j = size_t(l * (l + 1) / 2 + m);
        for (size_t i = 0; i < n; ++i)
          csdGfaFit_[i * cg + j] = fg[j * n + i] * k;
      }
    }
    setUpCSD(dirs);
  }
  setUpSphere(std::move(sphere));
  if (params_.csd && params_.peakOverlapFit)
    setUpPeakFit(dirs);
}

// ---- per voxel ----------------------------------------------------------------------------

void HARDIModel::checkWorkspace(const Workspace& ws) const {
  if (ws.owner_ != this)
    throw std::invalid_argument("HARDIModel: the Workspace was made for another model");
}

void HARDIModel::fitVoxel(const float* signal, Workspace& ws, VoxelResult& out) const {
  fitImpl(signal, ws, out);
}

void HARDIModel::fitVoxel(const double* signal, Workspace& ws, VoxelResult& out) const {
  fitImpl(signal, ws, out);
}

template <typename T>
void HARDIModel::fitImpl(const T* signal, Workspace& ws, VoxelResult& out) const {
  checkWorkspace(ws);
  if (numVolumes_ == 0)
    throw std::logic_error("HARDIModel::fitVoxel: this model was made for SH input only");
  out = VoxelResult{};
  auto masked = [&](VoxelStatus s) {
    out.status = s;
    out.valid = false;
  };
  // Only the volumes the model uses are checked: a NaN in an ignored shell does not matter.
  double b0Raw = 0.0, b0Clipped = 0.0;
  for (int i : b0_) {
    const double v = double(signal[i]);
    if (!std::isfinite(v))
      return masked(VoxelStatus::NonFinite);
    if (v < 0 && params_.maskNegativeSignal)
      return masked(VoxelStatus::NegativeSignal);
    b0Raw += v;
    b0Clipped += std::max(v, params_.minSignal);
  }
  for (int i : dwi_) {
    const double v = double(signal[i]);
    if (!std::isfinite(v))
      return masked(VoxelStatus::NonFinite);
    if (v < 0 && params_.maskNegativeSignal)
      return masked(VoxelStatus::NegativeSignal);
  }
  if (!(b0Raw > 0))
    return masked(VoxelStatus::NoB0Signal);
  const double b0 = b0Clipped / double(b0_.size());

  const size_t n = dwi_.size(), c = size_t(numCoeff_);
  if (params_.csd) {
    double* e = ws.y_.data();
    for (size_t k = 0; k < n; ++k)
      e[k] = std::max(double(signal[dwi_[k]]), params_.minSignal) / b0;
    // The anisotropy is the GFA of the CSA ODF of the same signal: the FOD's own GFA mostly
    // measures deconvolved noise in isotropic voxels (see the header).
    double sumsq = 0.25 / kPi;
    {
      const size_t cg = size_t(csdGfaCoeff_);
      const float b0f = float(b0), minSignal = float(params_.minSignal);
      const float clipMin = float(params_.csaClipMin), clipMax = float(params_.csaClipMax);
      double* a = ws.q_.data();
      std::fill(a, a + cg, 0.0);
      for (size_t k = 0; k < n; ++k) {
        const float ek = std::max(float(signal[dwi_[k]]), minSignal) / b0f;
        const double yk = double(std::log(-std::log(std::min(std::max(ek, clipMin), clipMax))));
        const double* row = csdGfaFit_.data() + k * cg;
        for (size_t j = 0; j < cg; ++j)
          a[j] += row[j] * yk;
      }
      for (size_t j = 1; j < cg; ++j)
        sumsq += a[j] * a[j];
    }
    const double gfa = std::sqrt(std::max(0.0, 1.0 - 0.25 / kPi / sumsq));
    if (!deconvolve(ws))
      return masked(VoxelStatus::NonFinite);
    double* coeff = ws.coeff_.data();
    for (size_t j = 0; j < c; ++j) {
      out.sh[j] = float(coeff[j]);
      coeff[j] = double(out.sh[j]);
    }
    analyse(ws, out, std::isfinite(gfa) ? gfa : 0.0);
    return;
  }
  // E and ln(-ln E) in single precision, as DIPY computes them (normalize_data returns float32);
  // the fit itself in double.
  double* y = ws.y_.data();
  const float b0f = float(b0), minSignal = float(params_.minSignal);
  const float clipMin = float(params_.csaClipMin), clipMax = float(params_.csaClipMax);
  for (size_t k = 0; k < n; ++k) {
    const float e = std::max(float(signal[dwi_[k]]), minSignal) / b0f;
    if (params_.csa) {
      const float ec = std::min(std::max(e, clipMin), clipMax);
      y[k] = double(std::log(-std::log(ec)));
    } else {
      y[k] = double(e);
    }
  }
  // coeff = F y as a sum of scaled rows: vectorises over the coefficients (a dot product per
  // coefficient would be a serial chain of additions) and sums in the same order.
  double* coeff = ws.coeff_.data();
  std::fill(coeff, coeff + c, 0.0);
  for (size_t k = 0; k < n; ++k) {
    const double yk = y[k];
    const double* row = fit_.data() + k * c;
    for (size_t j = 0; j < c; ++j)
      coeff[j] += row[j] * yk;
  }
  if (params_.csa)
    coeff[0] = 0.5 / std::sqrt(kPi);
  // The stored (float) coefficients are what the rest works from, so that fromSH(out.sh) gives
  // exactly this voxel's results.
  for (size_t j = 0; j < c; ++j) {
    out.sh[j] = float(coeff[j]);
    coeff[j] = double(out.sh[j]);
  }
  analyse(ws, out);
}

void HARDIModel::fromSH(const float* coeffs, Workspace& ws, VoxelResult& out) const {
  checkWorkspace(ws);
  out = VoxelResult{};
  const size_t c = size_t(numCoeff_);
  for (size_t j = 0; j < c; ++j) {
    out.sh[j] = coeffs[j];
    ws.coeff_[j] = double(coeffs[j]);
  }
  analyse(ws, out);
}

double HARDIModel::odfValue(const float* coeffs, const std::array<double, 3>& direction) const {
  double c[VoxelResult::kMaxCoefficients];
  for (int j = 0; j < numCoeff_; ++j)
    c[j] = double(coeffs[j]);
  double u[3] = { direction[0], direction[1], direction[2] };
  const double n = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
  if (n > 0 && std::isfinite(n)) {
    u[0] /= n;
    u[1] /= n;
    u[2] /= n;
  } else {
    u[0] = 0;
    u[1] = 0;
    u[2] = 1;
  }
  return evaluate(c, u);
}

double HARDIModel::evaluate(const double* c, const double* u) const {
  // sum_lm c_lm Y_lm(u) in the MRtrix basis, with Y from the orthonormal Legendre recurrences
  // (see SphericalHarmonics.cpp) and cos/sin(m phi) by angle addition from x, y.
  const int L = params_.shOrder;
  const double x = u[2];
  const double rho = std::sqrt(u[0] * u[0] + u[1] * u[1]);
  const double cp = rho > 0 ? u[0] / rho : 1.0, sp = rho > 0 ? u[1] / rho : 0.0;
  double pmm = 0.5 / std::sqrt(kPi);
  double cm = 1.0, sm = 0.0;
  double sum = 0.0;
  for (int m = 0; m <= L; ++m) {
    if (m > 0) {
      pmm *= legMM_[size_t(m)] * rho;
      const double cn = cm * cp - sm * sp;
      sm = sm * cp + cm * sp;
      cm = cn;
    }
    auto add = [&](int l, double p) {
      const int j0 = l * (l + 1) / 2;
      if (m == 0)
        sum += c[j0] * p;
      else
        sum += kSqrt2 * p * (c[j0 + m] * cm + c[j0 - m] * sm);
    };
    if (m % 2 == 0)
      add(m, pmm);
    if (m + 1 > L)
      break;
    double pPrev = pmm;
    double pCur = legM1_[size_t(m)] * x * pmm;
    if ((m + 1) % 2 == 0)
      add(m + 1, pCur);
    for (int l = m + 2; l <= L; ++l) {
      const size_t k = size_t(l * (L + 1) + m);
      const double pNext = legA_[k] * (x * pCur - legB_[k] * pPrev);
      if (l % 2 == 0)
        add(l, pNext);
      pPrev = pCur;
      pCur = pNext;
    }
  }
  return sum;
}

void HARDIModel::refine(const double* c, double* u, double& value) const {
  // Newton's method on f(a, b) = ODF(normalise(u + a e1 + b e2)) (a gnomonic chart around the
  // current point), derivatives by finite differences, with a backtracking line search so that
  // the value never decreases; a gradient step where the Hessian is not negative definite.
  double f0 = evaluate(c, u);
  const double h = 1e-3;
  for (int it = 0; it < 10; ++it) {
    double e1[3], e2[3];
    vec3::tangentBasis(u, e1, e2);
    auto at = [&](double a, double b) {
      double p[3] = { u[0] + a * e1[0] + b * e2[0], u[1] + a * e1[1] + b * e2[1], u[2] + a * e1[2] + b * e2[2] };
      vec3::normalise(p);
      return evaluate(c, p);
    };
    const double fap = at(h, 0), fam = at(-h, 0), fbp = at(0, h), fbm = at(0, -h), fab = at(h, h);
    const double ga = (fap - fam) / (2 * h), gb = (fbp - fbm) / (2 * h);
    const double haa = (fap - 2 * f0 + fam) / (h * h), hbb = (fbp - 2 * f0 + fbm) / (h * h);
    const double hab = (fab - fap - fbp + f0) / (h * h);
    const double det = haa * hbb - hab * hab;
    double sa, sb;
    if (haa < 0 && det > 0) {
      sa = -(hbb * ga - hab * gb) / det;
      sb = -(haa * gb - hab * ga) / det;
    } else {
      const double g = std::sqrt(ga * ga + gb * gb);
      if (!(g > 0))
        break;
      sa = ga / g * refineStep_;
      sb = gb / g * refineStep_;
    }
    double len = std::sqrt(sa * sa + sb * sb);
    if (!std::isfinite(len))
      break;
    if (len > refineStep_) {
      sa *= refineStep_ / len;
      sb *= refineStep_ / len;
      len = refineStep_;
    }
    bool moved = false;
    double t = 1.0;
    for (int k = 0; k < 6; ++k, t *= 0.5) {
      double p[3] = { u[0] + t * (sa * e1[0] + sb * e2[0]), u[1] + t * (sa * e1[1] + sb * e2[1]),
        u[2] + t * (sa * e1[2] + sb * e2[2]) };
      vec3::normalise(p);
      const double f = evaluate(c, p);
      if (f >= f0) {
        u[0] = p[0];
        u[1] = p[1];
        u[2] = p[2];
        f0 = f;
        moved = true;
        break;
      }
    }
    // Newton converges quadratically: after a step below 2e-4 rad the remaining error is of
    // order 1e-7 rad (2e-5 degrees), so stop.
    if (!moved || t * len < 2e-4)
      break;
  }
  value = f0;
}

void HARDIModel::analyse(Workspace& ws, VoxelResult& out, double gfaOverride) const {
  const size_t c = size_t(numCoeff_);
  const double* coeff = ws.coeff_.data();
  double sumsq = 0.0;
  for (size_t j = 0; j < c; ++j)
    sumsq += coeff[j] * coeff[j];
  auto masked = [&](VoxelStatus s) {
    const VoxelResult blank{};
    out = blank;
    out.status = s;
  };
  // |ODF| <= sqrt(C sum c^2) max|Y| < 8 |c|: beyond |c| = 1e30 values could overflow a float.
  if (!std::isfinite(sumsq) || sumsq > 1e60)
    return masked(VoxelStatus::NonFinite);
  if (sumsq == 0)
    return masked(VoxelStatus::ZeroODF);
  out.valid = true;
  out.status = VoxelStatus::Ok;
  const double gfa = gfaOverride >= 0 ? gfaOverride : std::sqrt(std::max(0.0, 1.0 - coeff[0] * coeff[0] / sumsq));
  out.gfa = float(gfa);

  // ODF on the sphere, in single precision (the coefficients are floats already): this finds
  // the candidate vertices; peak values are then evaluated in double. One axpy per coefficient
  // over a contiguous column.
  const size_t nv = sphere_.vertices.size();
  float* odf = ws.odf_.data();
  {
    const float c0 = out.sh[0];
    const float* col = sampling_.data();
    for (size_t i = 0; i < nv; ++i)
      odf[i] = c0 * col[i];
    for (size_t j = 1; j < c; ++j) {
      const float cj = out.sh[j];
      col = sampling_.data() + j * nv;
      for (size_t i = 0; i < nv; ++i)
        odf[i] += cj * col[i];
    }
  }
  // Local maxima as DIPY's local_maxima: greater than at least one neighbour and not less than
  // any. Only vertices that could pass the relative threshold are tested: with the global
  // maximum M (a local maximum unless it ties with all its neighbours), peaks need
  // value - m >= rel (top - m) with top >= M (refinement only raises values), and the loop
  // below cuts refined candidates at 0.8 rel (top - m).
  double odfMin = odf[0], odfMax = odf[0];
  {
    // Four independent chains: a single min/max chain is latency bound.
    float lo[4] = { odf[0], odf[0], odf[0], odf[0] };
    float hi[4] = { odf[0], odf[0], odf[0], odf[0] };
    size_t i = 0;
    for (; i + 4 <= nv; i += 4)
      for (size_t k = 0; k < 4; ++k) {
        lo[k] = odf[i + k] < lo[k] ? odf[i + k] : lo[k];
        hi[k] = odf[i + k] > hi[k] ? odf[i + k] : hi[k];
      }
    for (; i < nv; ++i) {
      lo[0] = std::min(lo[0], odf[i]);
      hi[0] = std::max(hi[0], odf[i]);
    }
    odfMin = std::min(std::min(lo[0], lo[1]), std::min(lo[2], lo[3]));
    odfMax = std::max(std::max(hi[0], hi[1]), std::max(hi[2], hi[3]));
  }
  const double isoIndex = std::min(float(gfa / params_.ismiGFAThreshold), std::nextafter(1.0f, 0.0f));
  // A flat ODF (an isotropic voxel without noise) has only rounding-level "maxima": no peaks.
  if (!(odfMax - odfMin > 1e-6 * std::max(std::abs(odfMax), std::abs(odfMin)))) {
    out.ismi = 0;
    out.ismiIndex = float(isoIndex);
    return;
  }
  const double m = std::max(0.0, odfMin);
  const double rel = params_.relativePeakThreshold;
  const double margin = params_.refinePeaks ? 0.8 : 1.0;
  uint32_t* cand = ws.candidates_.data();
  size_t nc = 0;
  // Neighbours in a fixed-width table (short rows padded with repeats, which change neither
  // the largest nor the smallest neighbour), tested without branches.
  const size_t width = nbrWidth_;
  auto isMaximum = [&](size_t i) {
    const float v = odf[i];
    const uint32_t* nb = nbr_.data() + i * width;
    float hi = odf[nb[0]], lo = hi;
    for (size_t k = 1; k < width; ++k) {
      const float w = odf[nb[k]];
      hi = w > hi ? w : hi;
      lo = w < lo ? w : lo;
    }
    return v >= hi && lo < v;
  };
  const float cut = float(m + margin * rel * (odfMax - m));
  {
    // Vertices at or above the cut, compacted without branches, then tested.
    size_t na = 0;
    for (size_t i = 0; i < nv; ++i) {
      cand[na] = uint32_t(i);
      na += odf[i] >= cut ? 1 : 0;
    }
    for (size_t k = 0; k < na; ++k) {
      const uint32_t i = cand[k];
      cand[nc] = i;
      nc += isMaximum(i) ? 1 : 0;
    }
  }
  bool haveMax = false;
  for (size_t k = 0; k < nc && !haveMax; ++k)
    haveMax = odf[cand[k]] == odfMax;
  if (!haveMax) {
    // The global maximum ties with all its neighbours: the largest local maximum is smaller
    // than M and the cut above may have been too high. Test every vertex (rare).
    nc = 0;
    for (size_t i = 0; i < nv; ++i)
      if (isMaximum(i))
        cand[nc++] = uint32_t(i);
  }
  std::sort(cand, cand + nc, [&](uint32_t a, uint32_t b) { return odf[a] > odf[b] || (odf[a] == odf[b] && a < b); });

  int count = 0;
  double dirs[VoxelResult::kMaxPeaks][3];
  double vals[VoxelResult::kMaxPeaks];
  if (nc > 0 && odf[cand[0]] >= 0) {
    double top = 0.0; // largest (refined) value minus m
    for (size_t k = 0; k < nc && count < params_.maxPeaks; ++k) {
      const auto& v = sphere_.vertices[cand[k]];
      double u[3] = { v[0], v[1], v[2] };
      double value = odf[cand[k]];
      if (k > 0) {
        // Sorted: once a vertex is below the threshold so are all after it. Refinement raises a
        // value only by the curvature over less than a mesh spacing, so with refinement the cut
        // is made with a 20% margin and the refined value decides.
        const double cut = params_.refinePeaks ? 0.8 * rel * top : rel * top;
        if (value - m < cut)
          break;
      }
      if (params_.refinePeaks) {
        refine(coeff, u, value);
        canonicalAxis(u);
      } else {
        value = evaluate(coeff, u);
      }
      if (k == 0)
        top = value - m;
      else if (value - m < rel * top)
        continue;
      bool similar = false;
      for (int q = 0; q < count && !similar; ++q)
        similar = std::abs(u[0] * dirs[q][0] + u[1] * dirs[q][1] + u[2] * dirs[q][2]) > cosSeparation_;
      if (similar)
        continue;
      dirs[count][0] = u[0];
      dirs[count][1] = u[1];
      dirs[count][2] = u[2];
      vals[count] = value;
      ++count;
    }
    // Refined values can reorder peaks that were close on the mesh, and raise the largest
    // value above the first candidate's: sort, and apply the threshold to the largest again.
    for (int a = 1; a < count; ++a)
      for (int b = a; b > 0 && vals[b] > vals[b - 1]; --b) {
        std::swap(vals[b], vals[b - 1]);
        for (int d = 0; d < 3; ++d)
          std::swap(dirs[b][d], dirs[b - 1][d]);
      }
    while (count > 1 && vals[count - 1] - m < rel * (vals[0] - m))
      --count;
    // Step 4': with two or more lobes, directions of a sum of single-fibre kernels fitted to
    // the FOD (be/PeakFit.h), which removes the pull of overlapping lobes on the maxima; the
    // maxima are kept where the fit is refused. Values: the FOD at the fitted directions.
    if (count >= 2 && !peakFit_.empty()) {
      double fitted[VoxelResult::kMaxPeaks][3];
      for (int q = 0; q < count; ++q)
        for (int d = 0; d < 3; ++d)
          fitted[q][d] = dirs[q][d];
      if (peakFit_.fit(coeff, count, fitted)) {
        for (int q = 0; q < count; ++q) {
          canonicalAxis(fitted[q]);
          for (int d = 0; d < 3; ++d)
            dirs[q][d] = fitted[q][d];
          vals[q] = evaluate(coeff, dirs[q]);
        }
        for (int a = 1; a < count; ++a)
          for (int b = a; b > 0 && vals[b] > vals[b - 1]; --b) {
            std::swap(vals[b], vals[b - 1]);
            for (int d = 0; d < 3; ++d)
              std::swap(dirs[b][d], dirs[b - 1][d]);
          }
      }
    }
    out.peakCount = uint8_t(count);
    for (int q = 0; q < count; ++q) {
      for (int d = 0; d < 3; ++d)
        out.peaks[size_t(3 * q + d)] = float(dirs[q][d]);
      out.peakValues[size_t(q)] = float(vals[q]);
    }
    // ISMI
    const double gfaThr = params_.ismiGFAThreshold;
    double ratio = 0.0;
    if (count >= 2 && vals[0] - m > 0)
      ratio = std::min(1.0, std::max(0.0, (vals[1] - m) / (vals[0] - m)));
    if (gfa < gfaThr || count == 0) {
      out.ismi = 0;
      out.ismiIndex = float(isoIndex);
    } else {
      // Classified from the stored index, so that the documented relation holds exactly.
      out.ismiIndex = float(1.0 + ratio);
      out.ismi = out.ismiIndex >= float(1.0 + params_.ismiMultipleRatio) ? 2 : 1;
    }
  } else {
    out.ismi = 0;
    out.ismiIndex = float(isoIndex);
  }
}

} // namespace be
