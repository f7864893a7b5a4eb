// FSL gradient tables: parsing (good and every kind of bad input), the FSL <-> world convention
// and the HARDI direction sets.
#include "be/Error.h"
#include "be/GradientTable.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace {

using V3 = std::array<double, 3>;
const double kPi = 3.14159265358979323846;

std::string tmpPath(const std::string& name) { return std::string(BE_TEST_TMP_DIR) + "/" + name; }

void writeText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Expects a FormatError whose message names `file` and contains `problem`.
void expectFormatError(const std::string& bvals, const std::string& bvecs, const std::string& file,
  const std::string& problem) {
  try {
    be::parseFSLGradients(bvals, bvecs, "my.bval", "my.bvec");
    ADD_FAILURE() << "no FormatError for bvals='" << bvals << "' bvecs='" << bvecs << "'";
  } catch (const be::FormatError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(file), std::string::npos) << msg;
    EXPECT_NE(msg.find(problem), std::string::npos) << msg;
  }
}

std::array<double, 16> affine(const Eigen::Matrix3d& m, const Eigen::Vector3d& t = Eigen::Vector3d::Zero()) {
  std::array<double, 16> a{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j)
      a[size_t(4 * i + j)] = m(i, j);
    a[size_t(4 * i + 3)] = t(i);
  }
  a[15] = 1;
  return a;
}

void expectVec(const V3& got, const V3& want, double tol = 1e-12) {
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(got[size_t(c)], want[size_t(c)], tol) << "component " << c;
}

double axialAngleDeg(const V3& a, const V3& b) {
  const double c = std::abs(a[0] * b[0] + a[1] * b[1] + a[2] * b[2]);
  return std::acos(std::min(1.0, c)) * 180.0 / kPi;
}

} // namespace

TEST(GradientTable, ParsesThreeRowLayout) {
  const auto g = be::parseFSLGradients("0 1000 2000\n", "0 1 0\n0 0 0.6\n0 0 0.8\n");
  ASSERT_EQ(g.bvalues.size(), 3u);
  ASSERT_EQ(g.directions.size(), 3u);
  EXPECT_EQ(g.bvalues[1], 1000.0);
  EXPECT_EQ(g.bvalues[2], 2000.0);
  expectVec(g.directions[0], { 0, 0, 0 });
  expectVec(g.directions[1], { 1, 0, 0 });
  expectVec(g.directions[2], { 0, 0.6, 0.8 });
}

TEST(GradientTable, ParsesColumnLayoutCommasAndSloppyWhitespace) {
  // N rows of 3, commas, tabs, CRLF, trailing spaces, blank lines and a leading '+'.
  const auto g = be::parseFSLGradients(" 0, 1000 ,1000\t3000  \r\n\r\n",
    "0,0,0\r\n1, 0, 0 \r\n\t0 +1 0\n0,0,-1   \n\n\n");
  ASSERT_EQ(g.bvalues.size(), 4u);
  EXPECT_EQ(g.bvalues[3], 3000.0);
  expectVec(g.directions[1], { 1, 0, 0 });
  expectVec(g.directions[2], { 0, 1, 0 });
  expectVec(g.directions[3], { 0, 0, -1 });
}

TEST(GradientTable, ThreeByThreeIsReadAsThreeRows) {
  // FSL's own layout wins the only ambiguous shape.
  const auto g = be::parseFSLGradients("1000 1000 1000", "1 0 0\n0 1 0\n0 0 1");
  expectVec(g.directions[0], { 1, 0, 0 });
  const auto h = be::parseFSLGradients("1000 1000 1000", "0 1 0\n1 0 0\n0 0 1");
  expectVec(h.directions[0], { 0, 1, 0 });
  expectVec(h.directions[1], { 1, 0, 0 });
}

TEST(GradientTable, AcceptsSingleColumnBvals) {
  const auto g = be::parseFSLGradients("0\n1000\n", "0 1\n0 0\n0 0\n");
  ASSERT_EQ(g.bvalues.size(), 2u);
  EXPECT_EQ(g.bvalues[1], 1000.0);
}

TEST(GradientTable, RenormalisesWithinTolerance) {
  const auto g = be::parseFSLGradients("1000 1000", "1.009 0\n0 0.6\n0 -0.79\n");
  expectVec(g.directions[0], { 1, 0, 0 });
  const double n = std::sqrt(0.6 * 0.6 + 0.79 * 0.79);
  expectVec(g.directions[1], { 0, 0.6 / n, -0.79 / n });
}

TEST(GradientTable, ZeroDirectionsForBZero) {
  // Whatever a b=0 row says is dropped, even a non-unit vector.
  const auto g = be::parseFSLGradients("0 0 1000", "0 0.5 1\n0 0 0\n0 0 0\n");
  expectVec(g.directions[0], { 0, 0, 0 });
  expectVec(g.directions[1], { 0, 0, 0 });
  expectVec(g.directions[2], { 1, 0, 0 });
}

TEST(GradientTable, RejectsNonFinite) {
  expectFormatError("0 nan 1000", "0 1 1\n0 0 0\n0 0 0", "my.bval", "non-finite");
  expectFormatError("0 1000 1000", "0 1 inf\n0 0 0\n0 0 0", "my.bvec", "non-finite");
  expectFormatError("0 1000 1000", "0 1 1\n0 0 -Infinity\n0 0 0", "my.bvec", "non-finite");
  expectFormatError("0 1e999 1000", "0 1 1\n0 0 0\n0 0 0", "my.bval", "out of range");
}

TEST(GradientTable, RejectsNonNumericTokens) {
  expectFormatError("0 abc 1000", "0 1 1\n0 0 0\n0 0 0", "my.bval", "non-numeric token 'abc'");
  expectFormatError("0 1000 1000", "0 1 1\n0 0 0x\n0 0 0", "my.bvec", "line 2, value 3");
  expectFormatError("0 1000 1000", "0 1 1\n0 0 0\n0 0 1.0.0", "my.bvec", "non-numeric");
  expectFormatError("0 1000 1000", "# comment\n0 1 1\n0 0 0\n0 0 0", "my.bvec", "non-numeric");
}

TEST(GradientTable, RejectsRaggedRows) {
  expectFormatError("0 1000 1000", "0 1 1\n0 0\n0 0 0", "my.bvec", "ragged");
  expectFormatError("0 1000 1000 1000", "0 0 0\n1 0 0\n0 1\n0 0 1", "my.bvec", "ragged");
  expectFormatError("0 1000 1000 1000", "0 0 0 0\n1 0 0 0", "my.bvec", "3 rows or 3 columns");
  expectFormatError("0 1000\n1000", "1 0 0\n0 1 0\n0 0 1", "my.bval", "single row");
}

TEST(GradientTable, RejectsCountMismatch) {
  // The message names both files.
  expectFormatError("0 1000", "0 1 0\n0 0 1\n0 0 0", "my.bvec", "has 3 directions but my.bval has 2");
  expectFormatError("0 1000 1000 1000", "0 1 0\n0 0 1\n0 0 0", "my.bval", "4 b-values");
}

TEST(GradientTable, RejectsNegativeB) {
  expectFormatError("0 -1000 1000", "0 1 0\n0 0 1\n0 0 0", "my.bval", "negative b-value -1000 at position 2");
}

TEST(GradientTable, RejectsNonUnitVectors) {
  expectFormatError("0 1000 1000", "0 1 0.9\n0 0 0\n0 0 0", "my.bvec", "direction 3 has length 0.9");
  expectFormatError("0 1000 1000", "0 1 1\n0 0 1\n0 0 0", "my.bvec", "length");
  expectFormatError("0 1000", "0 0.001\n0 0\n0 0", "my.bvec", "length");
}

TEST(GradientTable, RejectsEmpty) {
  expectFormatError("", "0\n0\n0", "my.bval", "no b-values");
  expectFormatError(" \n\n", "0\n0\n0", "my.bval", "no b-values");
  expectFormatError("0", "\n", "my.bvec", "no gradient directions");
}

TEST(GradientTable, ReadsFilesAndNamesThemInErrors) {
  const std::string bvals = tmpPath("gt_read.bval"), bvecs = tmpPath("gt_read.bvec");
  writeText(bvals, "0 1000\n");
  writeText(bvecs, "0 0\n0 1\n0 0\n");
  const auto g = be::readFSLGradients(bvals, bvecs);
  expectVec(g.directions[1], { 0, 1, 0 });
  writeText(bvecs, "0 0\n0 1\n0 zz\n");
  try {
    be::readFSLGradients(bvals, bvecs);
    ADD_FAILURE() << "expected FormatError";
  } catch (const be::FormatError& e) {
    EXPECT_NE(std::string(e.what()).find(bvecs), std::string::npos) << e.what();
  }
  EXPECT_THROW(be::readFSLGradients(tmpPath("does_not_exist.bval"), bvecs), be::FormatError);
}

TEST(GradientTable, WriteReadRoundTripIsExact) {
  be::GradientTable g;
  g.bvalues = { 0, 1000, 2995.5 };
  const auto dirs = be::hemisphereDirections(2);
  g.directions = { { 0, 0, 0 }, dirs[0], dirs[1] };
  const std::string bvals = tmpPath("gt_rt.bval"), bvecs = tmpPath("gt_rt.bvec");
  be::writeFSLGradients(bvals, bvecs, g);
  // FSL layout: one row of b-values, three rows of components.
  const std::string text = readText(bvecs);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 3);
  EXPECT_EQ(readText(bvals), "0 1000 2995.5\n");
  const auto r = be::readFSLGradients(bvals, bvecs);
  EXPECT_EQ(r.bvalues, g.bvalues);
  for (size_t i = 0; i < 3; ++i)
    expectVec(r.directions[i], g.directions[i], 1e-15);
  g.bvalues.pop_back();
  EXPECT_THROW(be::writeFSLGradients(bvals, bvecs, g), std::invalid_argument);
}

TEST(GradientTable, FslToWorldIdentityFlipsX) {
  // Identity affine: det > 0, so FSL's bvecs have x negated relative to the voxel axes.
  const auto a = affine(Eigen::Matrix3d::Identity() * 2.5);
  const auto w = be::fslToWorld({ { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 }, { 0.6, 0.8, 0 }, { 0, 0, 0 } }, a);
  expectVec(w[0], { -1, 0, 0 });
  expectVec(w[1], { 0, 1, 0 });
  expectVec(w[2], { 0, 0, 1 });
  expectVec(w[3], { -0.6, 0.8, 0 });
  expectVec(w[4], { 0, 0, 0 });
}

TEST(GradientTable, FslToWorldFlippedXIsUsedAsIs) {
  // LAS storage (det < 0) is FSL's native radiological case: no extra flip, only the axes'.
  Eigen::Matrix3d m = Eigen::Vector3d(-2, 2, 3).asDiagonal();
  const auto w = be::fslToWorld({ { 1, 0, 0 }, { 0.6, 0.8, 0 }, { 0, 0.6, -0.8 } }, affine(m, { 90, -126, -72 }));
  expectVec(w[0], { -1, 0, 0 });
  expectVec(w[1], { -0.6, 0.8, 0 });
  expectVec(w[2], { 0, 0.6, -0.8 });
}

TEST(GradientTable, FslToWorldObliqueRotation) {
  // Oblique, anisotropic, with and without a flip: g_world = R F g_fsl.
  const Eigen::Matrix3d rot = (Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
    Eigen::AngleAxisd(-0.5, Eigen::Vector3d(1, 1, 0).normalized())).toRotationMatrix();
  const Eigen::Vector3d g(0.48, -0.6, 0.64);
  for (double flip : { 1.0, -1.0 }) {
    const Eigen::Matrix3d m = rot * Eigen::Vector3d(1.5 * flip, 2.0, 3.5).asDiagonal();
    Eigen::Matrix3d r = rot * Eigen::Vector3d(flip, 1, 1).asDiagonal();
    Eigen::Vector3d expected = r * (m.determinant() > 0 ? Eigen::Vector3d(-g.x(), g.y(), g.z()) : g);
    const auto w = be::fslToWorld({ { g.x(), g.y(), g.z() } }, affine(m, { 1, 2, 3 }));
    expectVec(w[0], { expected.x(), expected.y(), expected.z() });
  }
}

TEST(GradientTable, WorldToFslInvertsFslToWorld) {
  const auto dirs = be::hemisphereDirections(20);
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.2, -1, 0.4).normalized()).toRotationMatrix();
  Eigen::Matrix3d shear = Eigen::Matrix3d::Identity();
  shear(0, 1) = 0.2;
  for (const Eigen::Matrix3d& m : { Eigen::Matrix3d(Eigen::Matrix3d::Identity()),
         Eigen::Matrix3d(Eigen::Vector3d(-1, 1, 1).asDiagonal()), Eigen::Matrix3d(rot * Eigen::Vector3d(2, 2, 3).asDiagonal()),
         Eigen::Matrix3d(rot * Eigen::Vector3d(2, -2, 3).asDiagonal()), Eigen::Matrix3d(rot * shear) }) {
    const auto a = affine(m);
    const auto back = be::fslToWorld(be::worldToFSL(dirs, a), a);
    for (size_t i = 0; i < dirs.size(); ++i)
      expectVec(back[i], dirs[i], 1e-12);
    const auto fsl = be::worldToFSL(be::fslToWorld(dirs, a), a);
    for (size_t i = 0; i < dirs.size(); ++i)
      expectVec(fsl[i], dirs[i], 1e-12);
  }
}

TEST(GradientTable, RejectsSingularAffine) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
  m(2, 2) = 0;
  EXPECT_THROW(be::fslToWorld({ { 1, 0, 0 } }, affine(m)), std::invalid_argument);
  m(2, 2) = NAN;
  EXPECT_THROW(be::worldToFSL({ { 1, 0, 0 } }, affine(m)), std::invalid_argument);
}

TEST(GradientTable, HemisphereDirectionsAreEvenlySpread) {
  for (int n : { 6, 30, 60, 64, 128 }) {
    const auto d = be::hemisphereDirections(n);
    ASSERT_EQ(d.size(), size_t(n));
    double minAngle = 180;
    for (size_t i = 0; i < d.size(); ++i) {
      const double len = std::sqrt(d[i][0] * d[i][0] + d[i][1] * d[i][1] + d[i][2] * d[i][2]);
      EXPECT_NEAR(len, 1.0, 1e-14);
      EXPECT_GE(d[i][2], 0.0);
      for (size_t j = i + 1; j < d.size(); ++j)
        minAngle = std::min(minAngle, axialAngleDeg(d[i], d[j]));
    }
    // A perfect hexagonal packing of the hemisphere would give ~1.2*sqrt(2*pi/n) rad; good
    // electrostatic sets reach ~80% of that, a plain Fibonacci lattice much less near the
    // equator.
    const double packing = std::sqrt(2 * kPi / n / (std::sqrt(3.0) / 2)) * 180 / kPi;
    EXPECT_GT(minAngle, 0.7 * packing) << "n=" << n;
    if (n == 60) {
      EXPECT_GT(minAngle, 12.0);
    }
  }
}

TEST(GradientTable, HemisphereDirectionsAreDeterministic) {
  const auto a = be::hemisphereDirections(60), b = be::hemisphereDirections(60);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i)
    for (size_t c = 0; c < 3; ++c)
      EXPECT_EQ(a[i][c], b[i][c]); // bitwise: the set is part of a phantom's identity
  EXPECT_EQ(be::hemisphereDirections(1).size(), 1u);
  EXPECT_THROW(be::hemisphereDirections(0), std::invalid_argument);
  EXPECT_THROW(be::hemisphereDirections(4097), std::invalid_argument);
}

// Compares fslToWorld with MRtrix3's -fslgrad import. The fixture folder comes from
// Testing/Python/check_fslgrad_mrtrix.py OUTDIR: affine.txt (4x4 voxel-to-world, rows), bvals,
// bvecs, and mrtrix_dwgrad.txt (`mrinfo -dwgrad`: gx gy gz b per volume); a second case with
// the opposite determinant sign may sit in OUTDIR/posdet.
TEST(GradientTable, MatchesMRtrix) {
  const char* env = std::getenv("BE_MRTRIX_FIXTURE_DIR");
  if (!env || !*env)
    GTEST_SKIP() << "BE_MRTRIX_FIXTURE_DIR not set";
  int checked = 0;
  for (const std::string& dir : { std::string(env), std::string(env) + "/posdet" }) {
    std::ifstream af(dir + "/affine.txt");
    if (!af) {
      ASSERT_NE(dir, std::string(env)) << "missing " << dir << "/affine.txt";
      continue;
    }
    std::array<double, 16> a{};
    for (double& v : a)
      ASSERT_TRUE(bool(af >> v)) << dir << "/affine.txt";
    const auto g = be::readFSLGradients(dir + "/bvals", dir + "/bvecs");
    const auto world = be::fslToWorld(g.directions, a);
    std::ifstream mr(dir + "/mrtrix_dwgrad.txt");
    ASSERT_TRUE(bool(mr)) << dir;
    for (size_t i = 0; i < world.size(); ++i) {
      double x, y, z, b;
      ASSERT_TRUE(bool(mr >> x >> y >> z >> b)) << dir << " row " << i;
      EXPECT_NEAR(b, g.bvalues[i], 1e-3) << dir << " row " << i;
      EXPECT_NEAR(world[i][0], x, 1e-5) << dir << " row " << i;
      EXPECT_NEAR(world[i][1], y, 1e-5) << dir << " row " << i;
      EXPECT_NEAR(world[i][2], z, 1e-5) << dir << " row " << i;
    }
    ++checked;
  }
  EXPECT_GE(checked, 1);
}
