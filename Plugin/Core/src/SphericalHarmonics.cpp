// Real symmetric spherical harmonics (MRtrix3 / DIPY descoteaux07). Conventions and the evidence
// for them are in be/SphericalHarmonics.h and Testing/Python/make_sh_reference.py.
#include "be/SphericalHarmonics.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace be {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kSqrt2 = 1.41421356237309504880;

void requireValidLmax(int lmax) {
  if (shCoefficientCount(lmax) < 0)
    throw std::invalid_argument("spherical harmonics: lmax must be even and >= 0, got " +
                                std::to_string(lmax));
}

/// Orthonormalised associated Legendre functions with the Condon-Shortley phase,
/// Pbar_l^m(x) = sqrt((2l+1)/(4 pi) (l-m)!/(l+m)!) P_l^m(x), for 0 <= m <= l <= lmax, stored in
/// p[l(l+1)/2 + m]. s = sqrt(1-x^2) is passed separately: it is computed without cancellation
/// by the callers, and a negative s (theta outside [0, pi]) then gives the value of the point the
/// angles actually denote, since sin(-t)^m = (-1)^m sin(t)^m is the e^{i m pi} of the azimuth flip.
/// The recurrences only ever multiply by ratios of order one, so nothing overflows the way
/// factorial-based formulas do (21! already exceeds 2^64), and they are stable in both l and m.
void normalisedLegendre(int lmax, double x, double s, std::vector<double>& p) {
  p.assign(size_t(lmax + 1) * (lmax + 2) / 2, 0.0);
  auto at = [](int l, int m) { return size_t(l) * (l + 1) / 2 + m; };
  double pmm = 1.0 / std::sqrt(4.0 * kPi);
  for (int m = 0; m <= lmax; ++m) {
    if (m > 0)
      pmm *= -std::sqrt((2.0 * m + 1.0) / (2.0 * m)) * s; // sectoral step; the minus is (-1)^m
    p[at(m, m)] = pmm;
    if (m + 1 > lmax)
      break;
    double pPrev = pmm;
    double pCur = std::sqrt(2.0 * m + 3.0) * x * pmm;
    p[at(m + 1, m)] = pCur;
    for (int l = m + 2; l <= lmax; ++l) {
      const double l2 = double(l) * l, m2 = double(m) * m, lm1 = double(l - 1) * (l - 1);
      const double a = std::sqrt((4.0 * l2 - 1.0) / (l2 - m2));
      const double b = std::sqrt((lm1 - m2) / (4.0 * lm1 - 1.0));
      const double pNext = a * (x * pCur - b * pPrev);
      p[at(l, m)] = pNext;
      pPrev = pCur;
      pCur = pNext;
    }
  }
}

/// The shared core: cosTheta/sinTheta and cosPhi/sinPhi of the direction.
void evaluate(SHBasis basis, int lmax, double cosTheta, double sinTheta, double cosPhi,
  double sinPhi, std::vector<double>& out) {
  requireValidLmax(lmax);
  // Scratch reused across calls: evaluation runs per direction per voxel when sampling ODFs.
  thread_local std::vector<double> p, cosM, sinM;
  normalisedLegendre(lmax, cosTheta, sinTheta, p);
  out.resize(size_t(shCoefficientCount(lmax)));

  // cos(m phi), sin(m phi) by angle addition: one sincos per direction instead of 2*lmax.
  cosM.resize(size_t(lmax) + 1);
  sinM.resize(size_t(lmax) + 1);
  cosM[0] = 1.0;
  sinM[0] = 0.0;
  for (int m = 1; m <= lmax; ++m) {
    cosM[m] = cosM[m - 1] * cosPhi - sinM[m - 1] * sinPhi;
    sinM[m] = sinM[m - 1] * cosPhi + cosM[m - 1] * sinPhi;
  }

  const bool mrtrix = basis == SHBasis::MRtrix;
  for (int l = 0; l <= lmax; l += 2) {
    // (l, 0) sits at l(l+1)/2 both in the all-l Legendre triangle (m >= 0) and in the even-l
    // output (which has (l-1)l/2 entries below band l, then l entries with m < 0).
    const size_t j0 = size_t(l) * (l + 1) / 2;
    out[j0] = p[j0];
    for (int m = 1; m <= l; ++m) {
      const double pm = kSqrt2 * p[j0 + m];
      const double re = pm * cosM[m], im = pm * sinM[m];
      // MRtrix: m>0 Re, m<0 Im; descoteaux07 (legacy): m>0 Im, m<0 Re.
      out[j0 + m] = mrtrix ? re : im;
      out[j0 - m] = mrtrix ? im : re;
    }
  }
}

} // namespace

int shCoefficientCount(int lmax) {
  if (lmax < 0 || lmax % 2 != 0)
    return -1;
  const long long n = (static_cast<long long>(lmax) + 1) * (lmax + 2) / 2;
  // A count that does not fit the return type is reported as invalid rather than wrapped.
  return n > std::numeric_limits<int>::max() ? -1 : static_cast<int>(n);
}

int shLmaxFromCount(int count) {
  if (count <= 0)
    return -1;
  // (l+1)(l+2)/2 = n  =>  l = (sqrt(8n+1) - 3)/2; the rounded guess is then checked exactly.
  const int guess = int(std::lround((std::sqrt(8.0 * count + 1.0) - 3.0) / 2.0));
  for (int l = guess - 1; l <= guess + 1; ++l)
    if (l >= 0 && l % 2 == 0 && shCoefficientCount(l) == count)
      return l;
  return -1;
}

void shEvaluate(SHBasis basis, int lmax, double theta, double phi, std::vector<double>& out) {
  evaluate(basis, lmax, std::cos(theta), std::sin(theta), std::cos(phi), std::sin(phi), out);
}

void shEvaluateDirection(SHBasis basis, int lmax, double x, double y, double z, std::vector<double>& out) {
  const double r = std::sqrt(x * x + y * y + z * z);
  if (!(r > 0.0)) {
    evaluate(basis, lmax, 1.0, 0.0, 1.0, 0.0, out);
    return;
  }
  // sin(theta) from the xy radius rather than sqrt(1 - cos^2): no cancellation near the poles.
  const double rho = std::hypot(x, y);
  if (rho > 0.0)
    evaluate(basis, lmax, z / r, rho / r, x / rho, y / rho, out);
  else
    evaluate(basis, lmax, z / r, 0.0, 1.0, 0.0, out); // on the axis phi is arbitrary: all m>0 vanish
}

void shConvert(SHBasis from, SHBasis to, int lmax, const float* in, float* out) {
  requireValidLmax(lmax);
  const int n = shCoefficientCount(lmax);
  // A copy keeps in == out legal.
  std::vector<float> src(in, in + n);
  if (from == to) {
    std::copy(src.begin(), src.end(), out);
    return;
  }
  // The two bases hold the same functions, with (l, m) and (l, -m) swapped (see the header), so
  // the conversion is a mirror of each band about its m = 0 entry, and is its own inverse.
  for (int l = 0; l <= lmax; l += 2) {
    const int j0 = l * (l + 1) / 2;
    for (int m = -l; m <= l; ++m)
      out[j0 + m] = src[size_t(j0 - m)];
  }
}

std::vector<double> shSamplingMatrix(SHBasis basis, int lmax,
  const std::vector<std::array<double, 3>>& dirs) {
  requireValidLmax(lmax);
  const size_t c = size_t(shCoefficientCount(lmax));
  std::vector<double> b(dirs.size() * c);
  std::vector<double> row;
  for (size_t i = 0; i < dirs.size(); ++i) {
    shEvaluateDirection(basis, lmax, dirs[i][0], dirs[i][1], dirs[i][2], row);
    std::copy(row.begin(), row.end(), b.begin() + std::ptrdiff_t(i * c));
  }
  return b;
}

std::vector<double> shToSphere(SHBasis basis, int lmax, const float* coeffs,
  const std::vector<std::array<double, 3>>& dirs) {
  requireValidLmax(lmax);
  const size_t c = size_t(shCoefficientCount(lmax));
  std::vector<double> values(dirs.size());
  std::vector<double> row;
  for (size_t i = 0; i < dirs.size(); ++i) {
    shEvaluateDirection(basis, lmax, dirs[i][0], dirs[i][1], dirs[i][2], row);
    double v = 0.0;
    for (size_t j = 0; j < c; ++j)
      v += double(coeffs[j]) * row[j];
    values[i] = v;
  }
  return values;
}

std::vector<double> shFitMatrix(SHBasis basis, int lmax,
  const std::vector<std::array<double, 3>>& dirs, double smooth) {
  requireValidLmax(lmax);
  if (!(smooth >= 0.0) || !std::isfinite(smooth))
    throw std::invalid_argument("shFitMatrix: smooth must be finite and >= 0");
  const Eigen::Index c = shCoefficientCount(lmax);
  const Eigen::Index n = Eigen::Index(dirs.size());
  if (n == 0)
    return {};
  const std::vector<double> b = shSamplingMatrix(basis, lmax, dirs);
  // DIPY's formulation: the regulariser as extra rows with zero data, solved by a pseudo-inverse
  // rather than by normal equations, which would square the condition number.
  const Eigen::Index rows = smooth > 0.0 ? n + c : n;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(rows, c);
  a.topRows(n) = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic,
    Eigen::RowMajor>>(b.data(), n, c);
  if (smooth > 0.0) {
    const double root = std::sqrt(smooth);
    for (int l = 0; l <= lmax; l += 2)
      for (int m = -l; m <= l; ++m) {
        const Eigen::Index j = l * (l + 1) / 2 + m;
        a(n + j, j) = -root * l * (l + 1);
      }
  }
  Eigen::BDCSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd& sigma = svd.singularValues();
  // Minimum-norm solution when the directions cannot determine every coefficient: singular
  // values at rounding level are dropped (the numpy matrix_rank tolerance), not inverted.
  const double tol = sigma.size() > 0
    ? sigma(0) * double(std::max(rows, c)) * std::numeric_limits<double>::epsilon() : 0.0;
  Eigen::VectorXd inv = Eigen::VectorXd::Zero(sigma.size());
  for (Eigen::Index k = 0; k < sigma.size(); ++k)
    if (sigma(k) > tol)
      inv(k) = 1.0 / sigma(k);
  // pinv(A) = V S^-1 U^T; only the columns that multiply the measured amplitudes are needed.
  const Eigen::MatrixXd f =
    svd.matrixV() * inv.asDiagonal() * svd.matrixU().topRows(n).transpose();
  std::vector<double> out(size_t(c) * size_t(n));
  Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
    out.data(), c, n) = f;
  return out;
}

} // namespace be
