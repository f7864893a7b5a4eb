// Bundle intersection: the Steinmetz solid of two crossing cylinders (16 r^3 / 3), the
// Overlap surface distance against the analytic outline, the mask image, fibers as the
// second bundle, disjoint bundles, bad input.
#include "be/BundleIntersection.h"

#include "FiberFixtures.h"
#include "SurfaceFixtures.h"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using fixtures::Surface;

be::MeshView view(const Surface& s) { return { s.points.data(), s.numPoints(), s.tris.data(), s.numTriangles() }; }

/// Volume of the intersection of perpendicular crossing cylinders of radii a >= b.
double crossingVolume(double a, double b)
{
  const int n = 20000;
  double v = 0;
  for (int i = 0; i < n; ++i) {
    const double t = b * (i + 0.5) / n;
    v += std::sqrt(b * b - t * t) * std::sqrt(a * a - t * t);
  }
  return 8 * v * b / n;
}

TEST(BundleIntersection, CrossingCylindersGiveTheSteinmetzSolid)
{
  const double r = 10;
  const Surface A = fixtures::cylinder(r, 60, 0), B = fixtures::cylinder(r, 60, 1);
  const be::MeshView va = view(A), vb = view(B);
  const be::BundleIntersectionResult res = be::intersectBundles(va, nullptr, &vb);
  const double exact = 16 * r * r * r / 3;
  std::printf("crossing cylinders r=%.0f: overlap %.1f mm3, exact %.1f (%.2f%%), voxel %.2f mm\n", r, res.overlapVolume,
    exact, 100 * (res.overlapVolume / exact - 1), res.voxelSize);
  EXPECT_NEAR(res.overlapVolume / exact, 1.0, 0.05);
  EXPECT_NEAR(crossingVolume(r, r) / exact, 1.0, 1e-4); // the numeric reference agrees

  // Overlap along the line y = r, z = 0 of A: the outline sits at |x| = r (|x| = r|cos th|
  // in general), so Overlap = |x| - r outside and -r at x = 0.
  ASSERT_EQ(res.overlap.size(), A.numPoints());
  double maxErr = 0;
  int n = 0;
  for (size_t i = 0; i < A.numPoints(); ++i) {
    const float* p = &A.points[3 * i];
    if (std::abs(p[1] - r) > 1e-3 || std::abs(p[2]) > 1e-3) {
      continue;
    }
    const double x = std::abs(p[0]);
    if (x > 29) {
      continue; // cap rim
    }
    const double expect = x - r; // inside (negative) and outside: the outline's nearest point is at |x| = r
    maxErr = std::max(maxErr, std::abs(res.overlap[i] - expect));
    ++n;
  }
  std::printf("Overlap along y=r: max |error| %.3f mm over %d points (voxel %.2f)\n", maxErr, n, res.voxelSize);
  ASSERT_GT(n, 20);
  EXPECT_LT(maxErr, 2 * res.voxelSize);

  // The mask image holds the same solid.
  size_t ones = 0;
  for (uint8_t m : res.image.mask) {
    ones += m;
  }
  const double maskVolume = double(ones) * std::pow(res.image.spacing, 3);
  EXPECT_NEAR(maskVolume / exact, 1.0, 0.05);
  EXPECT_EQ(res.image.mask.size(), size_t(res.image.dims[0]) * res.image.dims[1] * res.image.dims[2]);
  EXPECT_LE(res.image.origin[0], -30.0);
  EXPECT_GE(res.image.origin[0] + res.image.spacing * (res.image.dims[0] - 1), 30.0);
  EXPECT_TRUE(res.warnings.empty());
}

TEST(BundleIntersection, FibersAsTheSecondBundle)
{
  const Surface A = fixtures::cylinder(10, 60, 0);
  const fixtures::Fibers f = fixtures::tube({ 0, 0, 0 }, { 0, 1, 0 }, 7, 600, 60, 0.5, 12);
  const be::MeshView va = view(A);
  const be::FiberView fv = f.view();
  const be::BundleIntersectionResult res = be::intersectBundles(va, &fv, nullptr);
  const double lo = crossingVolume(10, 7), hi = crossingVolume(10, 7 + 2 * res.voxelSize);
  std::printf("cylinder x fiber tube: overlap %.1f mm3, expected between %.1f and %.1f\n", res.overlapVolume, lo, hi);
  EXPECT_GT(res.overlapVolume, 0.97 * lo);
  EXPECT_LT(res.overlapVolume, 1.03 * hi);
  size_t negative = 0;
  for (float o : res.overlap) {
    negative += o < 0 ? 1 : 0;
  }
  EXPECT_GT(negative, 0u);
  EXPECT_LT(negative, res.overlap.size() / 2);
}

TEST(BundleIntersection, DisjointBundlesAndBadInput)
{
  const Surface A = fixtures::cylinder(5, 30, 0), far = fixtures::sphere(3, 20, 40, 0, 50, 0);
  const be::MeshView va = view(A), vf = view(far);
  const auto res = be::intersectBundles(va, nullptr, &vf);
  EXPECT_EQ(res.overlapVolume, 0.0);
  ASSERT_FALSE(res.warnings.empty());
  for (float o : res.overlap) {
    EXPECT_GT(o, 0.f);
  }
  be::MeshView empty;
  EXPECT_THROW(be::intersectBundles(empty, nullptr, &vf), be::GeometryError);
  EXPECT_THROW(be::intersectBundles(va, nullptr, nullptr), be::GeometryError);
  be::FiberView nofibers;
  EXPECT_THROW(be::intersectBundles(va, &nofibers, nullptr), be::GeometryError);
  be::BundleIntersectionParams p;
  p.voxelSize = 1e-5;
  EXPECT_THROW(be::intersectBundles(va, nullptr, &vf, p), be::GeometryError);
  int calls = 0;
  EXPECT_THROW(be::intersectBundles(va, nullptr, &vf, {}, [&](double) { return ++calls < 2; }), be::Aborted);
}

} // namespace
