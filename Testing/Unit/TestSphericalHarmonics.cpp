// Spherical harmonics against DIPY 1.6 and MRtrix3 3.0.3 output (Testing/Data/sh, written by
// Testing/Python/make_sh_reference.py) and against identities that hold in any correct basis.
#include "be/SphericalHarmonics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using be::SHBasis;
using Rows = std::vector<std::vector<double>>;
using Dirs = std::vector<std::array<double, 3>>;

constexpr double kPi = 3.14159265358979323846;
constexpr SHBasis kBases[] = { SHBasis::MRtrix, SHBasis::Descoteaux07 };

Rows readRows(const std::string& name) {
  const std::string path = std::string(BE_TEST_DATA_DIR) + "/sh/" + name;
  std::ifstream in(path);
  if (!in)
    throw std::runtime_error("cannot open " + path);
  Rows rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#')
      continue;
    std::istringstream ss(line);
    std::vector<double> r;
    double v;
    while (ss >> v)
      r.push_back(v);
    rows.push_back(std::move(r));
  }
  return rows;
}

Dirs toDirs(const Rows& rows) {
  Dirs d;
  for (const auto& r : rows)
    d.push_back({ r.at(0), r.at(1), r.at(2) });
  return d;
}

Dirs randomDirections(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  Dirs d;
  while (int(d.size()) < n) {
    std::array<double, 3> v{ g(rng), g(rng), g(rng) };
    const double r = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (r < 1e-6)
      continue;
    d.push_back({ v[0] / r, v[1] / r, v[2] / r });
  }
  return d;
}

std::vector<float> randomCoefficients(int lmax, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> g;
  std::vector<float> c(size_t(be::shCoefficientCount(lmax)));
  for (auto& v : c)
    v = g(rng);
  return c;
}

double maxAbs(const std::vector<double>& v) {
  double m = 0;
  for (double x : v)
    m = std::max(m, std::abs(x));
  return m;
}

/// |a - b| <= tol * max|ref| elementwise: relative to the size of the function, because single
/// values near its zero crossings have no meaningful relative error.
void expectRelClose(const std::vector<double>& ours, const std::vector<double>& ref, double tol,
  const std::string& what) {
  ASSERT_EQ(ours.size(), ref.size()) << what;
  const double scale = std::max(maxAbs(ref), 1e-300);
  double worst = 0;
  size_t worstAt = 0;
  for (size_t i = 0; i < ref.size(); ++i) {
    const double e = std::abs(ours[i] - ref[i]) / scale;
    if (e > worst) {
      worst = e;
      worstAt = i;
    }
  }
  EXPECT_LE(worst, tol) << what << ": worst at " << worstAt << " ours " << ours[worstAt]
                        << " ref " << ref[worstAt];
}

/// Gauss-Legendre nodes/weights on [-1, 1] (Newton on P_n): with n nodes in cos(theta) and 2n
/// equispaced azimuths, products of harmonics up to degree 2n-1 integrate exactly.
void gaussLegendre(int n, std::vector<double>& x, std::vector<double>& w) {
  x.resize(size_t(n));
  w.resize(size_t(n));
  for (int i = 0; i < n; ++i) {
    double z = std::cos(kPi * (i + 0.75) / (n + 0.5)), dp = 0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1, p1 = z;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2.0 * k - 1) * z * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (z * p1 - p0) / (z * z - 1);
      const double dz = p1 / dp;
      z -= dz;
      if (std::abs(dz) < 1e-16)
        break;
    }
    x[size_t(i)] = z;
    w[size_t(i)] = 2.0 / ((1 - z * z) * dp * dp);
  }
}

double legendreP(int l, double x) {
  double p0 = 1, p1 = x;
  if (l == 0)
    return 1;
  for (int k = 2; k <= l; ++k) {
    const double p2 = ((2.0 * k - 1) * x * p1 - (k - 1.0) * p0) / k;
    p0 = p1;
    p1 = p2;
  }
  return p1;
}

struct Reference {
  Dirs dirs;
  Rows coefficients;
};

Reference loadReference() {
  Reference r{ toDirs(readRows("directions.txt")), readRows("coefficients.txt") };
  EXPECT_EQ(r.dirs.size(), 50u);
  EXPECT_EQ(r.coefficients.size(), 5u);
  for (const auto& c : r.coefficients)
    EXPECT_EQ(c.size(), 45u);
  return r;
}

void expectMatchesTool(SHBasis basis, const std::string& file) {
  const Reference ref = loadReference();
  const Rows values = readRows(file);
  ASSERT_EQ(values.size(), ref.coefficients.size()) << file;
  for (size_t k = 0; k < values.size(); ++k) {
    // The reference coefficients are float32-exact, so this cast loses nothing.
    const std::vector<float> c(ref.coefficients[k].begin(), ref.coefficients[k].end());
    expectRelClose(be::shToSphere(basis, 8, c.data(), ref.dirs), values[k], 1e-5,
      file + " vector " + std::to_string(k));
  }
}

void expectFitMatches(SHBasis basis, double smooth, const std::string& file) {
  const Reference ref = loadReference();
  const Rows amps = readRows("amplitudes.txt");
  const Rows expected = readRows(file);
  ASSERT_EQ(amps.size(), expected.size());
  const std::vector<double> f = be::shFitMatrix(basis, 8, ref.dirs, smooth);
  const size_t n = ref.dirs.size(), c = 45;
  ASSERT_EQ(f.size(), c * n);
  for (size_t k = 0; k < amps.size(); ++k) {
    ASSERT_EQ(amps[k].size(), n);
    std::vector<double> coef(c, 0.0);
    for (size_t j = 0; j < c; ++j)
      for (size_t i = 0; i < n; ++i)
        coef[j] += f[j * n + i] * amps[k][i];
    expectRelClose(coef, expected[k], 1e-5, file + " vector " + std::to_string(k));
  }
}

} // namespace

TEST(SphericalHarmonics, CoefficientCount) {
  const int expected[] = { 1, 6, 15, 28, 45, 66, 91, 120, 153 };
  for (int i = 0; i < 9; ++i)
    EXPECT_EQ(be::shCoefficientCount(2 * i), expected[i]);
  for (int bad : { -2, -1, 1, 3, 7, 9 })
    EXPECT_EQ(be::shCoefficientCount(bad), -1) << bad;
  EXPECT_EQ(be::shCoefficientCount(100000), -1); // would overflow int
}

TEST(SphericalHarmonics, LmaxFromCount) {
  const std::pair<int, int> known[] = { { 1, 0 }, { 6, 2 }, { 15, 4 }, { 28, 6 }, { 45, 8 },
    { 66, 10 }, { 91, 12 }, { 120, 14 }, { 153, 16 } };
  for (auto [count, lmax] : known)
    EXPECT_EQ(be::shLmaxFromCount(count), lmax) << count;
  for (int l = 0; l <= 400; l += 2)
    EXPECT_EQ(be::shLmaxFromCount(be::shCoefficientCount(l)), l);
  // 3, 10, 21: (l+1)(l+2)/2 for odd l; 16, 25, 81: full (l+1)^2 bases, which are not ours
  for (int bad : { -6, 0, 2, 3, 4, 5, 7, 10, 14, 16, 21, 25, 44, 46, 81, 152, 154 })
    EXPECT_EQ(be::shLmaxFromCount(bad), -1) << bad;
}

TEST(SphericalHarmonics, InvalidLmaxThrows) {
  std::vector<double> out;
  EXPECT_THROW(be::shEvaluate(SHBasis::MRtrix, 3, 0.1, 0.2, out), std::invalid_argument);
  EXPECT_THROW(be::shEvaluateDirection(SHBasis::Descoteaux07, -2, 0, 0, 1, out),
    std::invalid_argument);
  float c[6] = {}, d[6] = {};
  EXPECT_THROW(be::shConvert(SHBasis::MRtrix, SHBasis::Descoteaux07, 1, c, d),
    std::invalid_argument);
  EXPECT_THROW(be::shFitMatrix(SHBasis::MRtrix, 2, randomDirections(10, 1), -1.0),
    std::invalid_argument);
}

TEST(SphericalHarmonics, Y00IsConstant) {
  std::vector<double> out;
  for (SHBasis b : kBases)
    for (const auto& d : randomDirections(20, 7)) {
      be::shEvaluateDirection(b, 4, d[0], d[1], d[2], out);
      ASSERT_EQ(out.size(), 15u);
      EXPECT_NEAR(out[0], 1.0 / (2.0 * std::sqrt(kPi)), 1e-15);
    }
}

// Pins every sign, including the Condon-Shortley phase of the odd-m functions; these are the
// same closed forms make_sh_reference.py checks MRtrix's sh2amp and DIPY against.
TEST(SphericalHarmonics, ClosedFormsOrderTwo) {
  const double k = std::sqrt(15.0 / kPi);
  std::vector<double> mr, de;
  for (const auto& d : randomDirections(30, 11)) {
    const double x = d[0], y = d[1], z = d[2];
    const double ref[5] = { 0.5 * k * x * y, -0.5 * k * y * z,
      0.25 * std::sqrt(5.0 / kPi) * (3 * z * z - 1), -0.5 * k * x * z, 0.25 * k * (x * x - y * y) };
    be::shEvaluateDirection(SHBasis::MRtrix, 2, x, y, z, mr);
    be::shEvaluateDirection(SHBasis::Descoteaux07, 2, x, y, z, de);
    for (int m = -2; m <= 2; ++m) {
      EXPECT_NEAR(mr[size_t(3 + m)], ref[2 + m], 1e-14) << "MRtrix m=" << m;
      EXPECT_NEAR(de[size_t(3 - m)], ref[2 + m], 1e-14) << "Descoteaux07 m=" << -m;
    }
  }
}

TEST(SphericalHarmonics, MatchesMRtrixSh2amp) { expectMatchesTool(SHBasis::MRtrix, "mrtrix_sh2amp.txt"); }
TEST(SphericalHarmonics, MatchesDipyTournier07) { expectMatchesTool(SHBasis::MRtrix, "dipy_tournier07.txt"); }
TEST(SphericalHarmonics, MatchesDipyDescoteaux07) {
  expectMatchesTool(SHBasis::Descoteaux07, "dipy_descoteaux07.txt");
}

TEST(SphericalHarmonics, FitMatchesDipySfToSh) {
  expectFitMatches(SHBasis::Descoteaux07, 0.006, "dipy_descoteaux07_fit.txt");
}
TEST(SphericalHarmonics, FitMatchesMRtrixAmp2sh) {
  expectFitMatches(SHBasis::MRtrix, 0.0, "mrtrix_amp2sh.txt");
}

TEST(SphericalHarmonics, OrthonormalGaussQuadrature) {
  for (int lmax : { 8, 16 }) {
    const int nt = lmax + 2, np = 2 * nt; // exact for products up to degree 2*lmax
    std::vector<double> x, w;
    gaussLegendre(nt, x, w);
    const size_t c = size_t(be::shCoefficientCount(lmax));
    for (SHBasis b : kBases) {
      std::vector<double> gram(c * c, 0.0), y;
      for (int i = 0; i < nt; ++i)
        for (int j = 0; j < np; ++j) {
          be::shEvaluate(b, lmax, std::acos(x[size_t(i)]), 2 * kPi * j / np, y);
          const double wt = w[size_t(i)] * 2 * kPi / np;
          for (size_t p = 0; p < c; ++p)
            for (size_t q = 0; q <= p; ++q)
              gram[p * c + q] += wt * y[p] * y[q];
        }
      double worst = 0;
      for (size_t p = 0; p < c; ++p)
        for (size_t q = 0; q <= p; ++q)
          worst = std::max(worst, std::abs(gram[p * c + q] - (p == q ? 1.0 : 0.0)));
      EXPECT_LT(worst, 1e-12) << "lmax " << lmax << " basis " << int(b);
    }
  }
}

// Addition theorem sum_m Y_lm(u) Y_lm(v) = (2l+1)/(4 pi) P_l(u.v): true for any real orthonormal
// basis, so it checks the Legendre recurrence's stability well beyond lmax 16 without a
// reference, including at the poles and the equator.
TEST(SphericalHarmonics, AdditionTheoremHighOrder) {
  const int lmax = 40;
  Dirs dirs = randomDirections(12, 3);
  dirs.push_back({ 0, 0, 1 });
  dirs.push_back({ 0, 0, -1 });
  dirs.push_back({ 1, 0, 0 });
  dirs.push_back({ 0, std::sqrt(0.5), std::sqrt(0.5) });
  for (SHBasis b : kBases) {
    std::vector<double> yu, yv;
    for (size_t a = 0; a < dirs.size(); ++a)
      for (size_t c = a; c < dirs.size(); ++c) {
        const auto &u = dirs[a], &v = dirs[c];
        be::shEvaluateDirection(b, lmax, u[0], u[1], u[2], yu);
        be::shEvaluateDirection(b, lmax, v[0], v[1], v[2], yv);
        const double dot = std::clamp(u[0] * v[0] + u[1] * v[1] + u[2] * v[2], -1.0, 1.0);
        for (int l = 0; l <= lmax; l += 2) {
          double s = 0;
          for (int m = -l; m <= l; ++m)
            s += yu[size_t(l * (l + 1) / 2 + m)] * yv[size_t(l * (l + 1) / 2 + m)];
          const double ref = (2 * l + 1) / (4 * kPi) * legendreP(l, dot);
          EXPECT_NEAR(s, ref, 1e-11 * (2 * l + 1)) << "l " << l << " dirs " << a << "," << c;
        }
      }
  }
}

TEST(SphericalHarmonics, AnglesAndVectorsAgree) {
  std::vector<double> a, v, s;
  for (SHBasis b : kBases)
    for (const auto& d : randomDirections(25, 5)) {
      const double theta = std::acos(d[2]), phi = std::atan2(d[1], d[0]);
      be::shEvaluate(b, 8, theta, phi, a);
      be::shEvaluateDirection(b, 8, d[0], d[1], d[2], v);
      be::shEvaluateDirection(b, 8, 3.5 * d[0], 3.5 * d[1], 3.5 * d[2], s); // length ignored
      ASSERT_EQ(a.size(), 45u);
      for (size_t j = 0; j < a.size(); ++j) {
        EXPECT_NEAR(a[j], v[j], 1e-13);
        EXPECT_NEAR(s[j], v[j], 1e-13);
      }
      // Angles outside theta in [0, pi] still denote a point: (-theta, phi + pi) is d again.
      be::shEvaluate(b, 8, -theta, phi + kPi, s);
      for (size_t j = 0; j < a.size(); ++j)
        EXPECT_NEAR(s[j], v[j], 1e-13);
      // Even basis: antipodal directions give the same values.
      be::shEvaluateDirection(b, 8, -d[0], -d[1], -d[2], s);
      for (size_t j = 0; j < a.size(); ++j)
        EXPECT_NEAR(s[j], v[j], 1e-13);
    }
  // Zero vector is documented as +z.
  be::shEvaluateDirection(SHBasis::MRtrix, 4, 0, 0, 0, a);
  be::shEvaluateDirection(SHBasis::MRtrix, 4, 0, 0, 1, v);
  EXPECT_EQ(a, v);
}

TEST(SphericalHarmonics, ConvertPreservesFunction) {
  const Dirs dirs = randomDirections(300, 9);
  for (int lmax : { 0, 2, 8, 12 }) {
    const std::vector<float> c = randomCoefficients(lmax, 100 + unsigned(lmax));
    std::vector<float> toMr(c.size()), back(c.size());
    be::shConvert(SHBasis::Descoteaux07, SHBasis::MRtrix, lmax, c.data(), toMr.data());
    expectRelClose(be::shToSphere(SHBasis::MRtrix, lmax, toMr.data(), dirs),
      be::shToSphere(SHBasis::Descoteaux07, lmax, c.data(), dirs), 1e-12,
      "Descoteaux07->MRtrix lmax " + std::to_string(lmax));
    std::vector<float> toDe(c.size());
    be::shConvert(SHBasis::MRtrix, SHBasis::Descoteaux07, lmax, c.data(), toDe.data());
    expectRelClose(be::shToSphere(SHBasis::Descoteaux07, lmax, toDe.data(), dirs),
      be::shToSphere(SHBasis::MRtrix, lmax, c.data(), dirs), 1e-12,
      "MRtrix->Descoteaux07 lmax " + std::to_string(lmax));
    be::shConvert(SHBasis::MRtrix, SHBasis::Descoteaux07, lmax, toMr.data(), back.data());
    EXPECT_EQ(back, c);
    // In place, and identity for equal bases.
    std::vector<float> inPlace = c;
    be::shConvert(SHBasis::Descoteaux07, SHBasis::MRtrix, lmax, inPlace.data(), inPlace.data());
    EXPECT_EQ(inPlace, toMr);
    be::shConvert(SHBasis::MRtrix, SHBasis::MRtrix, lmax, c.data(), back.data());
    EXPECT_EQ(back, c);
  }
}

// Converting DIPY descoteaux07 coefficients must give MRtrix coefficients of the function DIPY
// evaluates: this is the path a DIPY-made ODF image takes before MRtrix-basis glyph code sees it.
TEST(SphericalHarmonics, ConvertedDipyCoefficientsKeepDipyValues) {
  const Reference ref = loadReference();
  const Rows desc = readRows("dipy_descoteaux07.txt");
  ASSERT_EQ(desc.size(), ref.coefficients.size());
  for (size_t k = 0; k < desc.size(); ++k) {
    const std::vector<float> c(ref.coefficients[k].begin(), ref.coefficients[k].end());
    std::vector<float> mr(c.size());
    be::shConvert(SHBasis::Descoteaux07, SHBasis::MRtrix, 8, c.data(), mr.data());
    expectRelClose(be::shToSphere(SHBasis::MRtrix, 8, mr.data(), ref.dirs), desc[k], 1e-5,
      "vector " + std::to_string(k));
  }
}

TEST(SphericalHarmonics, SamplingMatrixAndFit) {
  const Dirs dirs = randomDirections(200, 21);
  for (SHBasis b : kBases) {
    const int lmax = 8;
    const size_t c = 45, n = dirs.size();
    const std::vector<double> bm = be::shSamplingMatrix(b, lmax, dirs);
    ASSERT_EQ(bm.size(), n * c);
    std::vector<double> row;
    be::shEvaluateDirection(b, lmax, dirs[7][0], dirs[7][1], dirs[7][2], row);
    for (size_t j = 0; j < c; ++j)
      EXPECT_EQ(bm[7 * c + j], row[j]);
    // A band-limited function is recovered exactly by the unregularised fit.
    const std::vector<float> coef = randomCoefficients(lmax, 77);
    const std::vector<double> values = be::shToSphere(b, lmax, coef.data(), dirs);
    const std::vector<double> f = be::shFitMatrix(b, lmax, dirs);
    ASSERT_EQ(f.size(), c * n);
    for (size_t j = 0; j < c; ++j) {
      double s = 0;
      for (size_t i = 0; i < n; ++i)
        s += f[j * n + i] * values[i];
      EXPECT_NEAR(s, coef[j], 1e-10);
    }
  }
}

// Fewer directions than coefficients: the minimum-norm solution, finite, and still
// interpolating the samples (B F B = B).
TEST(SphericalHarmonics, FitUnderdeterminedIsMinimumNorm) {
  const Dirs dirs = randomDirections(20, 4);
  const size_t c = 45, n = dirs.size();
  const std::vector<double> bm = be::shSamplingMatrix(SHBasis::MRtrix, 8, dirs);
  const std::vector<double> f = be::shFitMatrix(SHBasis::MRtrix, 8, dirs);
  ASSERT_EQ(f.size(), c * n);
  for (double v : f)
    ASSERT_TRUE(std::isfinite(v));
  // B F should be the n x n identity when B has full row rank.
  for (size_t i = 0; i < n; ++i)
    for (size_t k = 0; k < n; ++k) {
      double s = 0;
      for (size_t j = 0; j < c; ++j)
        s += bm[i * c + j] * f[j * n + k];
      EXPECT_NEAR(s, i == k ? 1.0 : 0.0, 1e-9);
    }
  EXPECT_TRUE(be::shFitMatrix(SHBasis::MRtrix, 8, {}).empty());
}
