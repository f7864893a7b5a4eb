// Distance to a surface and distance coloring: exact against analytic geometry (box, sphere)
// and brute force, far from the surface too, signs, open surfaces, orientation repair,
// duplicated points, the default hull, bad input, abort.
#include "be/FiberDistance.h"
#include "be/SurfaceDistance.h"

#include "FiberFixtures.h"
#include "MeshChecks.h"
#include "SurfaceFixtures.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <random>

namespace {

using fixtures::Surface;
using meshcheck::V3;

be::MeshView view(const Surface& s) { return { s.points.data(), s.numPoints(), s.tris.data(), s.numTriangles() }; }

double boxSigned(const V3& p, double hx, double hy, double hz)
{
  const double q[3] = { std::abs(p[0]) - hx, std::abs(p[1]) - hy, std::abs(p[2]) - hz };
  const double o = std::sqrt(std::pow(std::max(q[0], 0.0), 2) + std::pow(std::max(q[1], 0.0), 2) + std::pow(std::max(q[2], 0.0), 2));
  return o + std::min(std::max({ q[0], q[1], q[2] }), 0.0);
}

std::vector<V3> randomPoints(size_t n, double lo, double hi, unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(lo, hi);
  std::vector<V3> p(n);
  for (auto& x : p) {
    // float-representable, as the filter's points are
    x = { double(float(U(rng))), double(float(U(rng))), double(float(U(rng))) };
  }
  return p;
}

TEST(SurfaceDistance, BoxIsExactNearAndFar)
{
  const Surface s = fixtures::box(3, 2, 1);
  be::SurfaceDistance sd(view(s));
  ASSERT_TRUE(sd.isSigned()) << sd.unsignedReason();
  double maxErr = 0;
  for (const auto& p : randomPoints(5000, -6, 6, 1)) {
    maxErr = std::max(maxErr, std::abs(sd.distance(p.data()) - boxSigned(p, 3, 2, 1)));
  }
  for (const auto& p : randomPoints(2000, -500, 500, 2)) { // far away: no band, no saturation
    maxErr = std::max(maxErr, std::abs(sd.distance(p.data()) - boxSigned(p, 3, 2, 1)));
  }
  std::printf("box: max |error| %.3g mm\n", maxErr);
  EXPECT_LT(maxErr, 0.025); // the search may stop 0.02 mm short of proving the exact minimum
}

TEST(SurfaceDistance, SphereMatchesBruteForceAndRayParity)
{
  const Surface s = fixtures::sphere(10, 60, 120, 1.5, -2, 0.5);
  const meshcheck::Mesh m = meshcheck::toMesh(s.points, s.tris);
  ASSERT_GT(meshcheck::signedVolume(m), 0);
  be::SurfaceDistance sd(view(s));
  ASSERT_TRUE(sd.isSigned());
  const meshcheck::InsideTester inside(m);
  std::vector<V3> pts = randomPoints(1500, -25, 25, 3);
  const auto far = randomPoints(300, -2000, 2000, 4);
  pts.insert(pts.end(), far.begin(), far.end());
  std::vector<float> flat;
  for (const auto& p : pts) {
    flat.insert(flat.end(), { float(p[0]), float(p[1]), float(p[2]) });
  }
  std::vector<float> out(pts.size());
  sd.distances(flat.data(), pts.size(), out.data());
  double maxErr = 0;
  size_t signErr = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    const double ref = meshcheck::bruteDistance(m, pts[i]);
    const double sgn = inside.inside(pts[i]) ? -1 : 1;
    maxErr = std::max(maxErr, std::abs(std::abs(double(out[i])) - ref));
    signErr += (out[i] < 0) != (sgn < 0) && ref > 1e-6 ? 1 : 0;
    EXPECT_NEAR(sd.distance(pts[i].data()), out[i], 0.025 + 1e-6 * ref);
  }
  std::printf("sphere: max |error| vs brute force %.3g mm over %zu points (up to 3.5 m away), sign errors %zu\n",
    maxErr, pts.size(), signErr);
  EXPECT_LT(maxErr, 0.025); // the requirement is 0.05 mm
  EXPECT_EQ(signErr, 0u);
}

TEST(SurfaceDistance, OpenSurfaceGivesUnsignedDistances)
{
  Surface s = fixtures::box(1, 1, 1);
  s.tris.resize(s.tris.size() - 3); // a hole
  be::SurfaceDistance sd(view(s));
  EXPECT_FALSE(sd.isSigned());
  EXPECT_NE(sd.unsignedReason().find("not closed"), std::string::npos) << sd.unsignedReason();
  const meshcheck::Mesh m = meshcheck::toMesh(s.points, s.tris);
  for (const auto& p : randomPoints(500, -3, 3, 5)) {
    EXPECT_NEAR(sd.distance(p.data()), meshcheck::bruteDistance(m, p), 0.025);
  }
}

TEST(SurfaceDistance, OrientationIsRepairedAndSeamsMerged)
{
  // Inward normals, a few flipped triangles, and per-face points (as vtkCubeSource makes).
  for (int variant = 0; variant < 3; ++variant) {
    Surface s = fixtures::box(2, 2, 2, variant == 2);
    if (variant == 0) {
      for (size_t t = 0; t < s.numTriangles(); ++t) {
        std::swap(s.tris[3 * t + 1], s.tris[3 * t + 2]);
      }
    } else if (variant == 1) {
      std::swap(s.tris[1], s.tris[2]);
      std::swap(s.tris[3 * 7 + 1], s.tris[3 * 7 + 2]);
    }
    be::SurfaceDistance sd(view(s));
    ASSERT_TRUE(sd.isSigned()) << variant << ": " << sd.unsignedReason();
    if (variant < 2) {
      EXPECT_FALSE(sd.orientationNote().empty());
    }
    const double in[3] = { 0.5, 0.2, -0.3 }, out[3] = { 5, 0, 0 };
    EXPECT_NEAR(sd.distance(in), -1.5, 0.021) << variant;
    EXPECT_NEAR(sd.distance(out), 3.0, 0.021) << variant;
  }
}

TEST(SurfaceDistance, BadInput)
{
  be::MeshView empty;
  EXPECT_THROW(be::SurfaceDistance{ empty }, be::GeometryError);
  Surface s = fixtures::box(1, 1, 1);
  s.tris[4] = 99;
  EXPECT_THROW(be::SurfaceDistance{ view(s) }, be::GeometryError);
  s = fixtures::box(1, 1, 1);
  s.points[2] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(be::SurfaceDistance{ view(s) }, be::GeometryError);
  Surface flat;
  flat.add(0, 0, 0);
  flat.tri(0, 0, 0);
  EXPECT_THROW(be::SurfaceDistance{ view(flat) }, be::GeometryError);
  // NaN query points give NaN.
  const Surface b = fixtures::box(1, 1, 1);
  be::SurfaceDistance sd(view(b));
  const float q[6] = { std::numeric_limits<float>::quiet_NaN(), 0, 0, 3, 0, 0 };
  float o[2];
  sd.distances(q, 2, o);
  EXPECT_TRUE(std::isnan(o[0]));
  EXPECT_NEAR(o[1], 2.0f, 0.021);
}

TEST(FiberDistance, DefaultHullIsTheFibersOwn)
{
  const fixtures::Fibers f = fixtures::phantom();
  const be::FiberDistanceResult r = be::computeFiberDistance(f.view(), nullptr, {}, f.labels.data());
  ASSERT_EQ(r.distance.size(), f.numPoints());
  ASSERT_GT(r.hull.numTriangles(), 1000u);
  EXPECT_TRUE(r.isSigned);
  // Against brute force on each bundle's own hull, for a sample of the points.
  ASSERT_EQ(r.hullTriangleBundle.size(), r.hull.numTriangles());
  std::map<int, meshcheck::Mesh> own;
  for (int b : { 0, 1 }) {
    std::vector<int64_t> tris;
    for (size_t t = 0; t < r.hull.numTriangles(); ++t) {
      if (r.hullTriangleBundle[t] == b) {
        tris.insert(tris.end(), r.hull.triangles.begin() + 3 * t, r.hull.triangles.begin() + 3 * t + 3);
      }
    }
    own[b] = meshcheck::toMesh(r.hull.points, tris);
  }
  std::vector<int> pointBundle(f.numPoints());
  for (size_t c = 0; c + 1 < f.offsets.size(); ++c) {
    for (int64_t v = f.offsets[c]; v < f.offsets[c + 1]; ++v) {
      pointBundle[size_t(v)] = f.labels[c];
    }
  }
  double maxErr = 0, minD = 1e9, maxD = -1e9;
  size_t inside = 0;
  for (size_t i = 0; i < f.numPoints(); ++i) {
    inside += r.distance[i] <= 0 ? 1 : 0;
    minD = std::min(minD, double(r.distance[i]));
    maxD = std::max(maxD, double(r.distance[i]));
    if (i % 37 == 0) {
      const V3 p{ f.points[3 * i], f.points[3 * i + 1], f.points[3 * i + 2] };
      maxErr = std::max(maxErr, std::abs(std::abs(double(r.distance[i])) - meshcheck::bruteDistance(own[pointBundle[i]], p)));
    }
  }
  std::printf("phantom fibers to their hulls: %.4f inside, range %.2f .. %.2f mm, max |error| %.3g mm\n",
    double(inside) / f.numPoints(), minD, maxD, maxErr);
  EXPECT_LT(maxErr, 0.05);
  EXPECT_GE(double(inside) / f.numPoints(), 0.995);
  EXPECT_LT(minD, -5.0); // bundle centres lie deep inside
}

TEST(FiberDistance, AnotherSurfaceAndProgress)
{
  const fixtures::Fibers f = fixtures::tube({ 0, 0, 0 }, { 1, 0, 0 }, 3, 20, 40, 0.5, 9);
  const Surface s = fixtures::sphere(5, 40, 80, 30, 0, 0); // off to the side
  const be::MeshView v = view(s);
  std::vector<double> seen;
  const auto r = be::computeFiberDistance(f.view(), &v, {}, nullptr, [&](double x) {
    seen.push_back(x);
    return true;
  });
  ASSERT_EQ(r.distance.size(), f.numPoints());
  for (size_t i = 0; i < f.numPoints(); ++i) {
    const double dx = f.points[3 * i] - 30.0, dy = f.points[3 * i + 1], dz = f.points[3 * i + 2];
    const double sphereDist = std::sqrt(dx * dx + dy * dy + dz * dz) - 5.0;
    EXPECT_NEAR(r.distance[i], sphereDist, 0.045); // polyhedron within 0.02 mm of the sphere, search slack 0.02
  }
  ASSERT_FALSE(seen.empty());
  EXPECT_DOUBLE_EQ(seen.back(), 1.0);
  int calls = 0;
  EXPECT_THROW(be::computeFiberDistance(f.view(), nullptr, {}, nullptr, [&](double) { return ++calls < 2; }), be::Aborted);
  be::FiberView none;
  EXPECT_THROW(be::computeFiberDistance(none, &v), be::GeometryError);
}

TEST(SurfaceDistance, MillionPointsSpeed)
{
  // Reported, not asserted tightly (the benchmark compares against VTK): 1M points against a
  // ~100k-triangle sphere, points in fiber order.
  const Surface s = fixtures::sphere(20, 224, 224);
  be::SurfaceDistance sd(view(s));
  const fixtures::Fibers f = fixtures::tube({ 0, 0, 0 }, { 1, 0, 0 }, 15, 10000, 50, 0.5, 11, 2.0);
  std::vector<float> out(f.numPoints());
  const auto t0 = std::chrono::steady_clock::now();
  sd.distances(f.points.data(), f.numPoints(), out.data());
  const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%zu points against %zu triangles: %.3f s\n", f.numPoints(), sd.numTriangles(), sec);
  EXPECT_LT(sec, 10.0);
}

} // namespace
