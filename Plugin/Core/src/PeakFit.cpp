// Overlap-corrected FOD peaks (be/PeakFit.h): Levenberg-Marquardt fit of a sum of zonal
// single-fibre kernels to a voxel's SH coefficients.
#include "be/PeakFit.h"

#include "Vec3.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace be {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kSqrt2 = 1.41421356237309504880;
constexpr int kMaxC = 45;   // order 8
constexpr int kMaxP = 3 * KernelPeakFit::kMaxFibres;

/// Cholesky solve of the n x n SPD system a x = b (a row-major, overwritten; b -> x).
bool smallSolve(double* a, int n, double* b) {
  for (int j = 0; j < n; ++j) {
    double d = a[j * n + j];
    for (int k = 0; k < j; ++k)
      d -= a[j * n + k] * a[j * n + k];
    if (!(d > 0))
      return false;
    const double l = std::sqrt(d);
    a[j * n + j] = l;
    for (int i = j + 1; i < n; ++i) {
      double s = a[i * n + j];
      for (int k = 0; k < j; ++k)
        s -= a[i * n + k] * a[j * n + k];
      a[i * n + j] = s / l;
    }
  }
  for (int i = 0; i < n; ++i) {
    double s = b[i];
    for (int k = 0; k < i; ++k)
      s -= a[i * n + k] * b[k];
    b[i] = s / a[i * n + i];
  }
  for (int i = n - 1; i >= 0; --i) {
    double s = b[i];
    for (int k = i + 1; k < n; ++k)
      s -= a[k * n + i] * b[k];
    b[i] = s / a[i * n + i];
  }
  return true;
}

} // namespace

namespace {
/// Recurrence coefficients of the orthonormal associated Legendre functions up to order 8
/// (the same recurrences as SphericalHarmonics.cpp), tabulated once so that the per-voxel
/// evaluation takes no square roots.
struct LegendreTable {
  double mm[9], m1[9], a[9][9], b[9][9];
  LegendreTable() {
    for (int m = 0; m <= 8; ++m) {
      mm[m] = m > 0 ? -std::sqrt((2.0 * m + 1.0) / (2.0 * m)) : 1.0;
      m1[m] = std::sqrt(2.0 * m + 3.0);
      for (int l = 0; l <= 8; ++l) {
        a[l][m] = b[l][m] = 0;
        if (l >= m + 2) {
          const double l2 = double(l) * l, m2 = double(m) * m, lm1 = double(l - 1) * (l - 1);
          a[l][m] = std::sqrt((4.0 * l2 - 1.0) / (l2 - m2));
          b[l][m] = std::sqrt((lm1 - m2) / (4.0 * lm1 - 1.0));
        }
      }
    }
  }
};
const LegendreTable& legendreTable() {
  static const LegendreTable t;
  return t;
}
} // namespace

void shEvaluateMRtrix(int lmax, const double* u, double* out) {
  // Orthonormal associated Legendre functions with the Condon-Shortley phase, cos/sin(m phi)
  // by angle addition from x, y.
  const LegendreTable& t = legendreTable();
  const double x = u[2];
  const double rho = std::sqrt(u[0] * u[0] + u[1] * u[1]);
  const double cp = rho > 0 ? u[0] / rho : 1.0, sp = rho > 0 ? u[1] / rho : 0.0;
  double pmm = 0.5 / std::sqrt(kPi);
  double cm = 1.0, sm = 0.0;
  auto put = [&](int l, int m, double p) {
    const int j0 = l * (l + 1) / 2;
    if (m == 0) {
      out[j0] = p;
    } else {
      out[j0 + m] = kSqrt2 * p * cm;
      out[j0 - m] = kSqrt2 * p * sm;
    }
  };
  for (int m = 0; m <= lmax; ++m) {
    if (m > 0) {
      pmm *= t.mm[m] * rho;
      const double cn = cm * cp - sm * sp;
      sm = sm * cp + cm * sp;
      cm = cn;
    }
    if (m % 2 == 0)
      put(m, m, pmm);
    if (m + 1 > lmax)
      break;
    double pPrev = pmm;
    double pCur = t.m1[m] * x * pmm;
    if ((m + 1) % 2 == 0)
      put(m + 1, m, pCur);
    for (int l = m + 2; l <= lmax; ++l) {
      const double pNext = t.a[l][m] * (x * pCur - t.b[l][m] * pPrev);
      if (l % 2 == 0)
        put(l, m, pNext);
      pPrev = pCur;
      pCur = pNext;
    }
  }
}

KernelPeakFit::KernelPeakFit(int lmax, const std::vector<double>& kernel, const std::vector<double>& bandWeights,
  const PeakFitParams& params)
  : params_(params) {
  auto require = [](bool ok, const std::string& what) {
    if (!ok)
      throw std::invalid_argument("KernelPeakFit: " + what);
  };
  require(lmax >= 2 && lmax <= 8 && lmax % 2 == 0, "lmax must be even and in [2, 8], got " + std::to_string(lmax));
  const size_t bands = size_t(lmax / 2 + 1);
  require(kernel.size() >= bands, "the kernel needs " + std::to_string(bands) + " zonal coefficients");
  require(bandWeights.empty() || bandWeights.size() >= bands,
    "the band weights need " + std::to_string(bands) + " values");
  require(params.minSeparationAngle > 0 && params.minSeparationAngle < 90, "minSeparationAngle must be in (0, 90)");
  require(params.maxMoveAngle > 0 && params.maxMoveAngle <= 90, "maxMoveAngle must be in (0, 90]");
  require(params.minWeightRatio >= 0 && params.minWeightRatio < 1, "minWeightRatio must be in [0, 1)");
  require(params.maxIterations >= 1, "maxIterations must be >= 1");
  bool nonzero = false;
  for (size_t b = 0; b < bands; ++b) {
    require(std::isfinite(kernel[b]), "non-finite kernel coefficient");
    nonzero = nonzero || (b > 0 && kernel[b] != 0);
    if (!bandWeights.empty())
      require(std::isfinite(bandWeights[b]) && bandWeights[b] >= 0, "band weights must be finite and >= 0");
  }
  require(nonzero, "the kernel has no anisotropic (l > 0) part");
  lmax_ = lmax;
  numCoeff_ = (lmax + 1) * (lmax + 2) / 2;
  kernel_.assign(kernel.begin(), kernel.begin() + long(bands));
  sqrtOmega_.resize(bands);
  for (size_t b = 0; b < bands; ++b)
    sqrtOmega_[b] = std::sqrt(bandWeights.empty() ? 1.0 : bandWeights[b]);
  bandScale_.resize(size_t(numCoeff_));
  sqrtOmegaCoeff_.resize(size_t(numCoeff_));
  for (int l = 0; l <= lmax; l += 2)
    for (int m = -l; m <= l; ++m) {
      const size_t j = size_t(l * (l + 1) / 2 + m);
      sqrtOmegaCoeff_[j] = sqrtOmega_[size_t(l / 2)];
      bandScale_[j] = sqrtOmega_[size_t(l / 2)] * kernel_[size_t(l / 2)];
    }
  cosSeparation_ = std::cos(params.minSeparationAngle * kPi / 180.0);
  cosMaxMove_ = std::cos(params.maxMoveAngle * kPi / 180.0);
}

double KernelPeakFit::kernelValue(double t) const {
  // sum_l a_l (2l+1)/(4 pi) P_l(t), P_l by the three-term recurrence.
  double p0 = 1.0, p1 = t, sum = kernel_.empty() ? 0.0 : kernel_[0] / (4 * kPi);
  for (int l = 2; l <= lmax_; ++l) {
    const double p2 = ((2.0 * l - 1.0) * t * p1 - (l - 1.0) * p0) / double(l);
    p0 = p1;
    p1 = p2;
    if (l % 2 == 0)
      sum += kernel_[size_t(l / 2)] * (2.0 * l + 1.0) / (4 * kPi) * p1;
  }
  return sum;
}

bool KernelPeakFit::fit(const double* coeffs, int k, double (*dirs)[3], double* weights, double* relResidual) const {
  if (empty() || k < 1 || k > kMaxFibres)
    return false;
  const int C = numCoeff_, np = 3 * k;
  const double* s = bandScale_.data();
  double target[kMaxC];
  double fnorm2 = 0;
  for (int j = 0; j < C; ++j) {
    target[j] = sqrtOmegaCoeff_[size_t(j)] * coeffs[j];
    fnorm2 += target[j] * target[j];
  }
  if (!(fnorm2 > 0) || !std::isfinite(fnorm2))
    return false;

  double d[kMaxFibres][3], w[kMaxFibres];
  double y[kMaxFibres][kMaxC]; // Y(d_i)
  for (int i = 0; i < k; ++i) {
    for (int c = 0; c < 3; ++c)
      d[i][c] = dirs[i][c];
    vec3::normalise(d[i]);
    if (!std::isfinite(d[i][0] + d[i][1] + d[i][2]))
      return false;
    shEvaluateMRtrix(lmax_, d[i], y[i]);
  }
  // Initial weights: linear least squares at the start directions.
  {
    double g[kMaxFibres * kMaxFibres], b[kMaxFibres];
    for (int i = 0; i < k; ++i) {
      b[i] = 0;
      for (int j = 0; j < C; ++j)
        b[i] += s[j] * y[i][j] * target[j];
      for (int q = 0; q < k; ++q) {
        double v = 0;
        for (int j = 0; j < C; ++j)
          v += s[j] * s[j] * y[i][j] * y[q][j];
        g[i * k + q] = v;
      }
    }
    if (!smallSolve(g, k, b))
      return false;
    for (int i = 0; i < k; ++i)
      w[i] = b[i];
  }
  auto residual = [&](const double (*yy)[kMaxC], const double* ww, double* r) {
    double rss = 0;
    for (int j = 0; j < C; ++j) {
      double m = 0;
      for (int i = 0; i < k; ++i)
        m += ww[i] * yy[i][j];
      r[j] = target[j] - s[j] * m;
      rss += r[j] * r[j];
    }
    return rss;
  };
  double r[kMaxC];
  double rss = residual(y, w, r);
  double mu = 1e-3;
  const double h = 1e-4;
  for (int it = 0; it < params_.maxIterations; ++it) {
    // Jacobian of r (C x np, column-major), parameters (w_i, a_i, b_i) per fibre.
    double jac[kMaxP][kMaxC];
    double e1[kMaxFibres][3], e2[kMaxFibres][3];
    for (int i = 0; i < k; ++i) {
      vec3::tangentBasis(d[i], e1[i], e2[i]);
      double yp[kMaxC], ym[kMaxC];
      for (int axis = 0; axis < 2; ++axis) {
        const double* e = axis == 0 ? e1[i] : e2[i];
        double p[3] = { d[i][0] + h * e[0], d[i][1] + h * e[1], d[i][2] + h * e[2] };
        double q[3] = { d[i][0] - h * e[0], d[i][1] - h * e[1], d[i][2] - h * e[2] };
        vec3::normalise(p);
        vec3::normalise(q);
        shEvaluateMRtrix(lmax_, p, yp);
        shEvaluateMRtrix(lmax_, q, ym);
        for (int j = 0; j < C; ++j)
          jac[3 * i + 1 + axis][j] = -w[i] * s[j] * (yp[j] - ym[j]) / (2 * h);
      }
      for (int j = 0; j < C; ++j)
        jac[3 * i][j] = -s[j] * y[i][j];
    }
    double a[kMaxP * kMaxP], g[kMaxP];
    for (int p = 0; p < np; ++p) {
      double v = 0;
      for (int j = 0; j < C; ++j)
        v += jac[p][j] * r[j];
      g[p] = v;
      for (int q = 0; q <= p; ++q) {
        double u = 0;
        for (int j = 0; j < C; ++j)
          u += jac[p][j] * jac[q][j];
        a[p * np + q] = u;
        a[q * np + p] = u;
      }
    }
    bool accepted = false;
    double stepAngle = 0;
    for (int tries = 0; tries < 10 && !accepted; ++tries) {
      double m[kMaxP * kMaxP], delta[kMaxP];
      for (int p = 0; p < np; ++p) {
        for (int q = 0; q < np; ++q)
          m[p * np + q] = a[p * np + q];
        m[p * np + p] += mu * std::max(a[p * np + p], 1e-12 * fnorm2);
        delta[p] = -g[p];
      }
      if (!smallSolve(m, np, delta)) {
        mu *= 4;
        continue;
      }
      double dn[kMaxFibres][3], wn[kMaxFibres], yn[kMaxFibres][kMaxC];
      stepAngle = 0;
      for (int i = 0; i < k; ++i) {
        wn[i] = w[i] + delta[3 * i];
        const double da = delta[3 * i + 1], db = delta[3 * i + 2];
        for (int c = 0; c < 3; ++c)
          dn[i][c] = d[i][c] + da * e1[i][c] + db * e2[i][c];
        vec3::normalise(dn[i]);
        stepAngle = std::max(stepAngle, std::atan(std::sqrt(da * da + db * db)));
        shEvaluateMRtrix(lmax_, dn[i], yn[i]);
      }
      double rn[kMaxC];
      const double rssNew = residual(yn, wn, rn);
      if (std::isfinite(rssNew) && rssNew <= rss) {
        accepted = true;
        rss = rssNew;
        for (int i = 0; i < k; ++i) {
          w[i] = wn[i];
          for (int c = 0; c < 3; ++c)
            d[i][c] = dn[i][c];
          for (int j = 0; j < C; ++j)
            y[i][j] = yn[i][j];
        }
        for (int j = 0; j < C; ++j)
          r[j] = rn[j];
        mu = std::max(mu / 3, 1e-9);
      } else {
        mu *= 4;
      }
    }
    // Converged once no direction moves by more than 1e-4 rad (0.006 degrees).
    if (!accepted || stepAngle < 1e-4)
      break;
    // A direction beyond maxMoveAngle from its start: the fit is refused (below), stop now.
    bool far = false;
    for (int i = 0; i < k && !far; ++i) {
      double start[3] = { dirs[i][0], dirs[i][1], dirs[i][2] };
      vec3::normalise(start);
      far = std::abs(vec3::dot(start, d[i])) < cosMaxMove_;
    }
    if (far)
      return false;
  }
  // Accept only a fit that describes k separate populations near the start.
  double wmax = 0;
  for (int i = 0; i < k; ++i) {
    if (!std::isfinite(w[i]) || !(w[i] > 0))
      return false;
    wmax = std::max(wmax, w[i]);
  }
  for (int i = 0; i < k; ++i) {
    if (w[i] < params_.minWeightRatio * wmax)
      return false;
    double start[3] = { dirs[i][0], dirs[i][1], dirs[i][2] };
    vec3::normalise(start);
    if (std::abs(vec3::dot(start, d[i])) < cosMaxMove_)
      return false;
    for (int q = 0; q < i; ++q)
      if (std::abs(vec3::dot(d[q], d[i])) > cosSeparation_)
        return false;
  }
  for (int i = 0; i < k; ++i) {
    for (int c = 0; c < 3; ++c)
      dirs[i][c] = d[i][c];
    if (weights)
      weights[i] = w[i];
  }
  if (relResidual)
    *relResidual = std::sqrt(rss / fnorm2);
  return true;
}

} // namespace be
