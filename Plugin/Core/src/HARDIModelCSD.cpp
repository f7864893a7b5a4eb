// Constrained spherical deconvolution for be::HARDIModel (params.csd): Tournier et al. 2007,
// NeuroImage 35:1459, as DIPY 1.6 csdeconv / MRtrix3 dwi2fod csd compute it. Definitions in
// be/HARDIModel.h.
#include "be/HARDIModel.h"
#include "be/GradientTable.h"
#include "be/SphericalHarmonics.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

namespace be {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// In-place Cholesky (A = L L^T) of the lower triangle of a column-major n x n matrix, then
/// solves A x = b in place. Right-looking, so that the inner loops are independent axpys (a
/// dot-product form is bound by the latency of its serial sums). False when A is not
/// (numerically) positive definite.
// The two kernels take most of the fit's time: built for AVX2/FMA as well, picked at run time.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__)
#define BE_CSD_KERNEL __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define BE_CSD_KERNEL
#endif

BE_CSD_KERNEL bool choleskySolve(double* a, int n, double* b) {
  const size_t N = size_t(n);
  for (int j = 0; j < n; ++j) {
    double* cj = a + size_t(j) * N;
    const double d = cj[j];
    if (!(d > 0))
      return false;
    const double l = std::sqrt(d), inv = 1.0 / l;
    cj[j] = l;
    for (int i = j + 1; i < n; ++i)
      cj[i] *= inv;
    for (int k = j + 1; k < n; ++k) {
      double* ck = a + size_t(k) * N;
      const double f = cj[k];
      for (int i = k; i < n; ++i)
        ck[i] -= f * cj[i];
    }
  }
  for (int j = 0; j < n; ++j) { // L y = b
    const double* cj = a + size_t(j) * N;
    const double y = b[j] / cj[j];
    b[j] = y;
    for (int i = j + 1; i < n; ++i)
      b[i] -= cj[i] * y;
  }
  for (int i = n - 1; i >= 0; --i) { // L^T x = y
    const double* ci = a + size_t(i) * N;
    double s0 = 0, s1 = 0;
    int k = i + 1;
    for (; k + 1 < n; k += 2) {
      s0 += ci[k] * b[k];
      s1 += ci[k + 1] * b[k + 1];
    }
    if (k < n)
      s0 += ci[k] * b[k];
    b[i] = (b[i] - s0 - s1) / ci[i];
  }
  return true;
}

/// A += w h h^T on the lower triangle of a column-major n x n matrix.
BE_CSD_KERNEL void rankOneLower(double* a, int n, const double* h, double w) {
  for (int k = 0; k < n; ++k) {
    const double hk = w * h[k];
    double* col = a + size_t(k) * size_t(n);
    for (int r = k; r < n; ++r)
      col[r] += hk * h[r];
  }
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", v);
  return buf;
}

} // namespace

void HARDIModel::setUpCSD(const std::vector<std::array<double, 3>>& shellDirs) {
  const int L = params_.shOrder;
  const size_t n = shellDirs.size(), c = size_t(numCoeff_);
  const std::vector<double>& r = params_.csdResponse;
  const size_t need = size_t(L / 2 + 1);
  if (r.size() < need)
    throw std::invalid_argument("HARDIModel: CSD needs the single-fibre response up to order " + std::to_string(L) +
      " (" + std::to_string(need) + " zonal coefficients), got " + std::to_string(r.size()) +
      (r.empty() ? " (estimate one with be::estimateResponse or give it)" : ""));
  for (size_t l = 0; l < need; ++l)
    if (!std::isfinite(r[l]))
      throw std::invalid_argument("HARDIModel: the CSD response has a non-finite coefficient");
  if (!(r[0] > 0))
    throw std::invalid_argument("HARDIModel: the CSD response's l = 0 coefficient must be > 0, got " + num(r[0]));
  // A fibre response decays away from its axis: the signal is largest across the fibre.
  // E(0) >= E(90 degrees) means it is not a single-fibre response (e.g. an isotropic one).
  {
    double along = 0, across = 0, p0 = 1; // P_l(1) = 1; p0 = P_l(0) = (-1)^(l/2) (l-1)!! / l!!
    for (int l = 0; l <= L; l += 2) {
      if (l > 0)
        p0 *= -double(l - 1) / double(l);
      const double y = std::sqrt((2.0 * l + 1) / (4 * kPi));
      along += r[size_t(l / 2)] * y;
      across += r[size_t(l / 2)] * y * p0;
    }
    if (!(along < across))
      throw std::invalid_argument("HARDIModel: the CSD response is not a single-fibre response (signal along the fibre " +
        num(along) + " not below the signal across it " + num(across) + ")");
  }

  // Forward model: signal SH = k_l * FOD SH (Funk-Hecke), k_l = sqrt(4 pi / (2l+1)) r_l.
  std::vector<double> k(c);
  for (int l = 0; l <= L; l += 2)
    for (int m = -l; m <= l; ++m)
      k[size_t(l * (l + 1) / 2 + m)] = std::sqrt(4.0 * kPi / (2.0 * l + 1.0)) * r[size_t(l / 2)];
  const std::vector<double> b = shSamplingMatrix(SHBasis::MRtrix, L, shellDirs);
  csdM_.resize(n * c);
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < c; ++j)
      csdM_[i * c + j] = b[i * c + j] * k[j];
  using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const Eigen::Map<const RowMat> M(csdM_.data(), Eigen::Index(n), Eigen::Index(c));
  const Eigen::MatrixXd P = M.transpose() * M;
  csdP_.assign(P.data(), P.data() + c * c);
  // Initial estimate: the order-4 (or lower) unconstrained deconvolution (Tournier 2007).
  csdInitCoeff_ = std::min(numCoeff_, shCoefficientCount(4));
  const Eigen::MatrixXd P4 = P.topLeftCorner(csdInitCoeff_, csdInitCoeff_);
  Eigen::LDLT<Eigen::MatrixXd> ldlt(P4);
  const Eigen::MatrixXd P4inv = ldlt.solve(Eigen::MatrixXd::Identity(csdInitCoeff_, csdInitCoeff_));
  if (!P4inv.allFinite() || ldlt.info() != Eigen::Success)
    throw std::invalid_argument("HARDIModel: the CSD response and directions do not determine the initial estimate");
  csdInit_.assign(P4inv.data(), P4inv.data() + P4inv.size()); // symmetric: either storage order

  const std::vector<std::array<double, 3>> hr = hemisphereDirections(params_.csdConstraintDirections);
  csdDirs_ = int(hr.size());
  csdB_ = shSamplingMatrix(SHBasis::MRtrix, L, hr);
  // Weight of the constraint rows relative to the data rows, as MRtrix scales neg_lambda
  // (lambda * 50 r_0 / directions; DIPY's lambda * C k_0 / 362 is about 3 times larger at
  // order 8).
  const double lambda = params_.csdLambda * 50.0 * r[0] / double(csdDirs_);
  csdLambda2_ = lambda * lambda;
  // A small minimum-norm term (MRtrix norm_lambda: 2e-4 P_00) keeps Q well conditioned.
  for (size_t j = 0; j < c; ++j)
    csdP_[j * c + j] += params_.csdNormLambda * 2e-4 * P(0, 0);
  csdMeanY_ = 0.5 / std::sqrt(kPi);
}

bool HARDIModel::deconvolve(Workspace& ws) const {
  using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const int C = numCoeff_, C4 = csdInitCoeff_, nd = csdDirs_;
  const size_t n = dwi_.size(), c = size_t(C);
  const double* e = ws.y_.data();
  double* q = ws.q_.data();
  double* coeff = ws.coeff_.data();
  // q = M^T e, accumulated row by row (vectorises over the coefficients).
  std::fill(q, q + c, 0.0);
  for (size_t i = 0; i < n; ++i) {
    const double ei = e[i];
    const double* row = csdM_.data() + i * c;
    for (size_t j = 0; j < c; ++j)
      q[j] += row[j] * ei;
  }
  for (int j = 0; j < C; ++j)
    coeff[j] = 0.0;
  for (int j = 0; j < C4; ++j) {
    double s = 0.0;
    for (int k = 0; k < C4; ++k)
      s += csdInit_[size_t(j * C4 + k)] * q[k];
    coeff[j] = s;
  }
  const Eigen::Map<const RowMat> B(csdB_.data(), nd, C);
  Eigen::Map<Eigen::VectorXd> f(ws.fod_.data(), nd);
  Eigen::Map<Eigen::VectorXd> x(coeff, C);
  f.noalias() = B * x;
  const double threshold = params_.csdTau * coeff[0] * csdMeanY_;
  uint8_t* small = ws.small_.data();
  uint8_t* prev = ws.smallPrev_.data();
  int nk = 0;
  for (int i = 0; i < nd; ++i) {
    small[i] = f[i] < threshold;
    nk += small[i];
  }
  // Q = P + lambda^2 H^T H over the constrained directions H, kept across iterations and
  // updated by the directions that enter or leave the set (the set changes little between
  // iterations); Q coeff = q solved by Cholesky on a copy.
  double* Qacc = ws.h_.data();
  uint8_t* inSet = ws.inSet_.data();
  std::memcpy(Qacc, csdP_.data(), c * c * sizeof(double));
  std::fill(inSet, inSet + nd, uint8_t(0));
  auto solve = [&]() {
    for (int i = 0; i < nd; ++i) {
      if (small[i] == inSet[i])
        continue;
      const double w = small[i] ? csdLambda2_ : -csdLambda2_;
      inSet[i] = small[i];
      rankOneLower(Qacc, C, csdB_.data() + size_t(i) * c, w);
    }
    double* Q = ws.chol_.data();
    std::memcpy(Q, Qacc, c * c * sizeof(double));
    std::memcpy(coeff, q, c * sizeof(double));
    return choleskySolve(Q, C, coeff);
  };
  if (nk == 0) {
    // The smooth estimate is positive everywhere: try the unconstrained full-order one.
    if (!solve())
      return false;
    f.noalias() = B * x;
    for (int i = 0; i < nd; ++i) {
      small[i] = f[i] < threshold;
      nk += small[i];
    }
    if (nk == 0)
      return x.allFinite();
  }
  for (int it = 0; it < params_.csdMaxIterations; ++it) {
    if (!solve())
      return false;
    f.noalias() = B * x;
    std::swap(small, prev);
    nk = 0;
    bool same = true;
    for (int i = 0; i < nd; ++i) {
      small[i] = f[i] < threshold;
      nk += small[i];
      same = same && small[i] == prev[i];
    }
    if (same)
      break;
  }
  return x.allFinite();
}

void HARDIModel::setUpPeakFit(const std::vector<std::array<double, 3>>& shellDirs) {
  // The kernel of step 4': this model's FOD of a single fibre, i.e. the deconvolution (with the
  // constraint and regularisation of every voxel) of the noise-free response signal
  // E(g) = sum_l r_l Y_l0(g . d), projected on the zonal functions around d,
  //   a_l = 4 pi / (2l+1) sum_m f_lm Y_lm(d)   (f_lm = a_l Y_lm(d) for a zonal kernel),
  // averaged over axes d spread over the hemisphere (the shell's sampling makes the FOD of one
  // axis slightly non-zonal).
  const int L = params_.shOrder;
  const size_t c = size_t(numCoeff_), bands = size_t(L / 2 + 1);
  const std::vector<double>& r = params_.csdResponse;
  Workspace ws(*this);
  std::vector<double> kernel(bands, 0.0), y(c);
  const std::vector<std::array<double, 3>> axes = hemisphereDirections(15);
  int used = 0;
  for (const auto& d : axes) {
    for (size_t k = 0; k < shellDirs.size(); ++k) {
      const double t = shellDirs[k][0] * d[0] + shellDirs[k][1] * d[1] + shellDirs[k][2] * d[2];
      double p0 = 1.0, p1 = t, e = r[0] / std::sqrt(4 * kPi);
      for (int l = 2; l <= L; ++l) {
        const double p2 = ((2.0 * l - 1.0) * t * p1 - (l - 1.0) * p0) / double(l);
        p0 = p1;
        p1 = p2;
        if (l % 2 == 0)
          e += r[size_t(l / 2)] * std::sqrt((2.0 * l + 1.0) / (4 * kPi)) * p1;
      }
      ws.y_[k] = e;
    }
    if (!deconvolve(ws))
      continue;
    const double u[3] = { d[0], d[1], d[2] };
    shEvaluateMRtrix(L, u, y.data());
    for (int l = 0; l <= L; l += 2) {
      double sum = 0;
      for (int m = -l; m <= l; ++m) {
        const size_t j = size_t(l * (l + 1) / 2 + m);
        sum += ws.coeff_[j] * y[j];
      }
      kernel[size_t(l / 2)] += 4 * kPi / (2.0 * l + 1.0) * sum;
    }
    ++used;
  }
  if (used == 0)
    throw std::invalid_argument("HARDIModel: the CSD of the response itself failed (peakOverlapFit)");
  for (double& a : kernel)
    a /= double(used);
  // Band weights omega_l = |k_l / k_0| (k_l = sqrt(4 pi/(2l+1)) r_l, the response's
  // Funk-Hecke eigenvalues): deconvolution amplifies the noise of band l by 1/k_l, so the
  // high bands of a FOD are its noisiest; the signal-space least squares (omega = k^2) would
  // trust them least, the FOD's L2 distance (omega = 1) as much as the low ones. Between the
  // two: on noisy two-tensor crossings (Testing/Unit/TestPeakFit.cpp, SNR 20-30, 45-90
  // degrees) omega = k lowered the mean peak error in every case, omega = 1 did not at 90
  // degrees and omega = k^2 did not at 45 degrees, SNR 20.
  std::vector<double> omega(bands);
  for (int l = 0; l <= L; l += 2)
    omega[size_t(l / 2)] = std::abs(std::sqrt(4.0 * kPi / (2.0 * l + 1.0)) * r[size_t(l / 2)] / r[0]);
  PeakFitParams fp;
  fp.minSeparationAngle = std::max(1.0, std::min(89.0, params_.minSeparationAngle));
  peakFit_ = KernelPeakFit(L, kernel, omega, fp);
}

} // namespace be
