// Single-fibre response estimation; definitions in be/SingleFiberResponse.h.
#include "be/SingleFiberResponse.h"
#include "be/HARDIModel.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace be {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// Legendre polynomials P_0..P_lmax at x.
void legendre(int lmax, double x, double* p) {
  p[0] = 1.0;
  if (lmax >= 1)
    p[1] = x;
  for (int l = 2; l <= lmax; ++l)
    p[l] = ((2.0 * l - 1.0) * x * p[l - 1] - (l - 1.0) * p[l - 2]) / double(l);
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", v);
  return buf;
}

/// Gauss-Legendre nodes and weights on [-1, 1] (Newton on P_n from Chebyshev guesses).
void gaussLegendre(int n, std::vector<double>& x, std::vector<double>& w) {
  x.resize(size_t(n));
  w.resize(size_t(n));
  for (int i = 0; i < n; ++i) {
    double t = std::cos(kPi * (i + 0.75) / (n + 0.5));
    double dp = 1.0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = t;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2.0 * k - 1.0) * t * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (t * p1 - p0) / (t * t - 1.0);
      const double dt = p1 / dp;
      t -= dt;
      if (std::abs(dt) < 1e-15)
        break;
    }
    x[size_t(i)] = t;
    w[size_t(i)] = 2.0 / ((1.0 - t * t) * dp * dp);
  }
}

} // namespace

double SingleFiberResponse::value(double theta) const {
  const int lmax = 2 * (int(coefficients.size()) - 1);
  if (lmax < 0)
    return 0.0;
  double p[9];
  legendre(lmax, std::cos(theta), p);
  double s = 0.0;
  for (int l = 0; l <= lmax; l += 2)
    s += coefficients[size_t(l / 2)] * std::sqrt((2.0 * l + 1.0) / (4.0 * kPi)) * p[l];
  return s;
}

std::vector<double> tensorResponse(double b, double axial, double radial, int lmax) {
  if (lmax < 0 || lmax > 8 || lmax % 2)
    throw std::invalid_argument("tensorResponse: lmax must be even and in [0, 8], got " + std::to_string(lmax));
  if (!(std::isfinite(b) && b > 0 && std::isfinite(axial) && std::isfinite(radial)))
    throw std::invalid_argument("tensorResponse: b and the diffusivities must be finite, b > 0");
  std::vector<double> x, w;
  gaussLegendre(64, x, w);
  std::vector<double> r(size_t(lmax / 2 + 1), 0.0);
  double p[9];
  for (size_t i = 0; i < x.size(); ++i) {
    const double t = x[i];
    const double e = std::exp(-b * (axial * t * t + radial * (1.0 - t * t)));
    legendre(lmax, t, p);
    for (int l = 0; l <= lmax; l += 2)
      r[size_t(l / 2)] += 2.0 * kPi * w[i] * e * std::sqrt((2.0 * l + 1.0) / (4.0 * kPi)) * p[l];
  }
  return r;
}

SingleFiberResponse estimateResponse(const HARDIModel& model, const float* signal, size_t numVoxels,
  const uint8_t* mask, const ResponseParams& params) {
  if (model.numVolumes() == 0)
    throw std::invalid_argument("estimateResponse: the model has no gradient table");
  if (!(params.faThreshold > 0 && params.faThreshold < 1))
    throw std::invalid_argument("estimateResponse: faThreshold must be in (0, 1), got " + num(params.faThreshold));
  if (params.minVoxels < 1)
    throw std::invalid_argument("estimateResponse: minVoxels must be >= 1");
  if (params.lmax < 0 || params.lmax > 8 || params.lmax % 2)
    throw std::invalid_argument("estimateResponse: lmax must be even and in [0, 8], got " + std::to_string(params.lmax));
  if (!signal && numVoxels > 0)
    throw std::invalid_argument("estimateResponse: no signal");

  const std::vector<int>& b0 = model.b0Volumes();
  const std::vector<int>& shell = model.shellVolumes();
  const std::vector<double>& bvals = model.bValues();
  const std::vector<std::array<double, 3>>& dirs = model.directions();
  const size_t nt = size_t(model.numVolumes());
  std::vector<int> used = b0;
  used.insert(used.end(), shell.begin(), shell.end());
  const size_t nu = used.size();

  // Tensor design: ln S = ln S0 - b g^T D g; unknowns ln S0, Dxx, Dyy, Dzz, Dxy, Dxz, Dyz.
  Eigen::MatrixXd A(Eigen::Index(nu), 7);
  for (size_t i = 0; i < nu; ++i) {
    const double b = bvals[size_t(used[i])];
    const auto& g = dirs[size_t(used[i])];
    A.row(Eigen::Index(i)) << 1.0, -b * g[0] * g[0], -b * g[1] * g[1], -b * g[2] * g[2], -2 * b * g[0] * g[1],
      -2 * b * g[0] * g[2], -2 * b * g[1] * g[2];
  }
  // The design must determine the tensor (b0 and >= 6 non-collinear directions).
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A);
  if (svd.singularValues()(6) < 1e-9 * svd.singularValues()(0))
    throw std::invalid_argument("estimateResponse: the gradient directions of the shell do not determine a tensor");
  const Eigen::MatrixXd olsSolve = (A.transpose() * A).ldlt().solve(A.transpose());

  struct Candidate {
    double fa;
    size_t voxel;
    Eigen::Vector3d e1;
    double s0;
    Eigen::Vector3d evals;
  };
  std::vector<Candidate> cand;
  size_t candidates = 0;
  Eigen::VectorXd y(static_cast<Eigen::Index>(nu)), wgt(static_cast<Eigen::Index>(nu));
  const double minSignal = model.params().minSignal;
  for (size_t v = 0; v < numVoxels; ++v) {
    if (mask && !mask[v])
      continue;
    const float* s = signal + v * nt;
    bool ok = true;
    double s0 = 0.0;
    for (size_t i = 0; i < nu && ok; ++i) {
      const double x = double(s[used[i]]);
      ok = std::isfinite(x) && x >= 0;
      y(Eigen::Index(i)) = std::log(std::max(x, minSignal));
      if (i < b0.size())
        s0 += x;
    }
    if (!ok || !(s0 > 0))
      continue;
    s0 /= double(b0.size());
    Eigen::Matrix<double, 7, 1> x = olsSolve * y;
    // Weighted least squares with the predicted S^2 as weights.
    wgt = (2.0 * (A * x).array()).exp().matrix();
    const Eigen::Matrix<double, 7, 7> AtWA = A.transpose() * wgt.asDiagonal() * A;
    const Eigen::Matrix<double, 7, 1> AtWy = A.transpose() * (wgt.array() * y.array()).matrix();
    const Eigen::Matrix<double, 7, 1> xw = AtWA.ldlt().solve(AtWy);
    if (xw.allFinite())
      x = xw;
    if (!x.allFinite())
      continue;
    Eigen::Matrix3d D;
    D << x(1), x(4), x(5), x(4), x(2), x(6), x(5), x(6), x(3);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(D);
    Eigen::Vector3d ev = es.eigenvalues(); // ascending
    if (!(ev(0) > 0))
      continue; // not a physical tensor (noise, partial volume with nothing)
    const double md = ev.mean();
    const double den = ev.squaredNorm();
    const double fa = std::sqrt(1.5 * (ev.array() - md).square().sum() / den);
    if (!(fa >= params.faThreshold))
      continue;
    ++candidates;
    cand.push_back({ fa, v, es.eigenvectors().col(2), s0, Eigen::Vector3d(ev(2), ev(1), ev(0)) });
  }
  if (cand.size() < params.minVoxels) {
    throw std::runtime_error("single-fibre response: only " + std::to_string(cand.size()) +
      " voxel(s) with tensor FA >= " + num(params.faThreshold) + " (at least " + std::to_string(params.minVoxels) +
      " needed) at b = " + num(model.shellBValue()) +
      "; lower the FA threshold, widen the mask, or give the response by hand (its zonal SH coefficients, "
      "e.g. an MRtrix response file row divided by S0)");
  }
  std::stable_sort(cand.begin(), cand.end(), [](const Candidate& a, const Candidate& b) {
    return a.fa > b.fa || (a.fa == b.fa && a.voxel < b.voxel);
  });
  if (params.maxVoxels > 0 && cand.size() > params.maxVoxels)
    cand.resize(params.maxVoxels);

  // Zonal least squares over all chosen voxels and shell directions.
  const int L = params.lmax, nl = L / 2 + 1;
  Eigen::MatrixXd N = Eigen::MatrixXd::Zero(nl, nl);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(nl);
  std::vector<double> ylNorm(static_cast<size_t>(nl));
  for (int l = 0; l <= L; l += 2)
    ylNorm[size_t(l / 2)] = std::sqrt((2.0 * l + 1.0) / (4.0 * kPi));
  SingleFiberResponse out;
  out.bValue = model.shellBValue();
  out.candidates = candidates;
  out.voxels = cand.size();
  out.minFA = cand.back().fa;
  Eigen::VectorXd row(nl);
  double p[9];
  Eigen::Vector3d evSum = Eigen::Vector3d::Zero();
  for (const Candidate& c : cand) {
    const float* s = signal + c.voxel * nt;
    out.meanFA += c.fa;
    out.meanS0 += c.s0;
    evSum += c.evals;
    for (int i : shell) {
      const auto& g = dirs[size_t(i)];
      const double ct = std::abs(g[0] * c.e1(0) + g[1] * c.e1(1) + g[2] * c.e1(2));
      legendre(L, std::min(1.0, ct), p);
      for (int l = 0; l <= L; l += 2)
        row(l / 2) = ylNorm[size_t(l / 2)] * p[l];
      const double e = std::max(double(s[i]), minSignal) / c.s0;
      N.noalias() += row * row.transpose();
      rhs.noalias() += row * e;
    }
  }
  const Eigen::VectorXd r = N.ldlt().solve(rhs);
  out.coefficients.assign(r.data(), r.data() + r.size());
  const double n = double(cand.size());
  out.meanFA /= n;
  out.meanS0 /= n;
  out.eigenvalues = { evSum(0) / n, evSum(1) / n, evSum(2) / n };
  return out;
}

} // namespace be
