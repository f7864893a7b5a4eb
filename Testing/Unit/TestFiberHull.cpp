// Fiber hull: closed manifold oriented surfaces per bundle and component, fibers inside,
// volume ratio, the KeepOutsideFibers constraint, cavities, sparse memory, bad input, abort.
// Every check uses meshcheck (independent of the library) or a brute-force rasterization.
#include "be/FiberHull.h"

#include "FiberFixtures.h"
#include "MeshChecks.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <tuple>
#include <unordered_map>

namespace {

using fixtures::Fibers;
using meshcheck::V3;

/// The triangles of one hull component as a standalone mesh.
meshcheck::Mesh component(const be::FiberHullResult& r, int c)
{
  meshcheck::Mesh m;
  std::unordered_map<int64_t, int64_t> map;
  for (size_t t = 0; t < r.mesh.numTriangles(); ++t) {
    if (r.triangleComponent[t] != c) {
      continue;
    }
    std::array<int64_t, 3> tri;
    for (int k = 0; k < 3; ++k) {
      const int64_t v = r.mesh.triangles[3 * t + k];
      auto it = map.emplace(v, int64_t(m.p.size()));
      if (it.second) {
        m.p.push_back({ r.mesh.points[3 * v], r.mesh.points[3 * v + 1], r.mesh.points[3 * v + 2] });
      }
      tri[k] = it.first->second;
    }
    m.t.push_back(tri);
  }
  return m;
}

/// Fraction of the fiber points of `label` (all when label < 0) inside the union of the
/// given meshes or within tol of one of them.
double insideFraction(const Fibers& f, int label, const std::vector<meshcheck::Mesh>& hulls, double tol, size_t* outside = nullptr)
{
  std::vector<meshcheck::InsideTester> testers;
  for (const auto& h : hulls) {
    testers.emplace_back(h);
  }
  size_t n = 0, in = 0;
  for (size_t i = 0; i + 1 < f.offsets.size(); ++i) {
    if (label >= 0 && f.labels[i] != label) {
      continue;
    }
    for (int64_t v = f.offsets[i]; v < f.offsets[i + 1]; ++v) {
      const V3 p{ f.points[3 * v], f.points[3 * v + 1], f.points[3 * v + 2] };
      ++n;
      bool ok = false;
      for (size_t h = 0; h < hulls.size() && !ok; ++h) {
        ok = testers[h].inside(p);
      }
      for (size_t h = 0; h < hulls.size() && !ok && tol > 0; ++h) {
        ok = meshcheck::bruteDistance(hulls[h], p) <= tol;
      }
      in += ok ? 1 : 0;
    }
  }
  if (outside) {
    *outside = n - in;
  }
  return n ? double(in) / double(n) : 0.0;
}

/// Brute-force rasterized fiber volume: voxel centres (multiples of h) within r of a segment.
double bruteFiberVolume(const Fibers& f, int label, double h, double r)
{
  struct Seg {
    V3 a, b;
  };
  std::vector<Seg> segs;
  V3 lo{ 1e300, 1e300, 1e300 }, hi{ -1e300, -1e300, -1e300 };
  for (size_t i = 0; i + 1 < f.offsets.size(); ++i) {
    if (label >= 0 && f.labels[i] != label) {
      continue;
    }
    for (int64_t v = f.offsets[i]; v + 1 < f.offsets[i + 1]; ++v) {
      Seg s{ { f.points[3 * v], f.points[3 * v + 1], f.points[3 * v + 2] },
        { f.points[3 * v + 3], f.points[3 * v + 4], f.points[3 * v + 5] } };
      for (int a = 0; a < 3; ++a) {
        lo[a] = std::min({ lo[a], s.a[a], s.b[a] });
        hi[a] = std::max({ hi[a], s.a[a], s.b[a] });
      }
      segs.push_back(s);
    }
  }
  const double cell = r + h;
  std::unordered_map<int64_t, std::vector<int>> grid;
  auto key = [](int64_t i, int64_t j, int64_t k) { return (i * 100003 + j) * 100019 + k; };
  for (size_t s = 0; s < segs.size(); ++s) {
    int64_t c0[3], c1[3];
    for (int a = 0; a < 3; ++a) {
      c0[a] = int64_t(std::floor((std::min(segs[s].a[a], segs[s].b[a]) - r) / cell));
      c1[a] = int64_t(std::floor((std::max(segs[s].a[a], segs[s].b[a]) + r) / cell));
    }
    for (int64_t i = c0[0]; i <= c1[0]; ++i)
      for (int64_t j = c0[1]; j <= c1[1]; ++j)
        for (int64_t k = c0[2]; k <= c1[2]; ++k)
          grid[key(i, j, k)].push_back(int(s));
  }
  size_t count = 0;
  for (int64_t i = int64_t(std::floor((lo[0] - r) / h)); i <= int64_t(std::ceil((hi[0] + r) / h)); ++i)
    for (int64_t j = int64_t(std::floor((lo[1] - r) / h)); j <= int64_t(std::ceil((hi[1] + r) / h)); ++j)
      for (int64_t k = int64_t(std::floor((lo[2] - r) / h)); k <= int64_t(std::ceil((hi[2] + r) / h)); ++k) {
        const V3 p{ i * h, j * h, k * h };
        auto it = grid.find(key(int64_t(std::floor(p[0] / cell)), int64_t(std::floor(p[1] / cell)),
          int64_t(std::floor(p[2] / cell))));
        if (it == grid.end()) {
          continue;
        }
        for (int s : it->second) {
          if (meshcheck::pointSegment(p, segs[size_t(s)].a, segs[size_t(s)].b) < r) {
            ++count;
            break;
          }
        }
      }
  return double(count) * h * h * h;
}

void expectClosedManifold(const meshcheck::Mesh& m, const std::string& what)
{
  const auto e = meshcheck::edges(m);
  EXPECT_GT(m.t.size(), 100u) << what;
  EXPECT_EQ(e.notTwo, 0u) << what << ": edges not shared by exactly two triangles";
  EXPECT_EQ(e.sameDirection, 0u) << what << ": inconsistently oriented edges";
  EXPECT_EQ(meshcheck::nonManifoldVertices(m), 0u) << what << ": non-manifold vertices";
  EXPECT_EQ(meshcheck::selfIntersections(m), 0u) << what << ": self-intersecting triangle pairs";
  EXPECT_GT(meshcheck::signedVolume(m), 0.0) << what << ": not oriented outward";
}

TEST(MeshChecks, DetectIntersectionsAndTopologyErrors)
{
  // The checker itself: crossing triangles intersect, separated or coplanar-apart ones do not.
  const V3 a[3] = { V3{ 0, 0, 0 }, V3{ 2, 0, 0 }, V3{ 0, 2, 0 } };
  const V3 b[3] = { V3{ 0.5, 0.5, -1 }, V3{ 0.5, 0.5, 1 }, V3{ 1.5, -1, 0 } };
  const V3 c[3] = { V3{ 3, 0, 0 }, V3{ 5, 0, 0 }, V3{ 3, 2, 0 } };
  const V3 d[3] = { V3{ 0, 0, 0.01 }, V3{ 2, 0, 0.01 }, V3{ 0, 2, 0.01 } };
  EXPECT_TRUE(meshcheck::trianglesIntersect(a, b));
  EXPECT_FALSE(meshcheck::trianglesIntersect(a, c));
  EXPECT_FALSE(meshcheck::trianglesIntersect(a, d));
  meshcheck::Mesh tet;
  tet.p = { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } };
  tet.t = { { 0, 2, 1 }, { 0, 1, 3 }, { 0, 3, 2 }, { 1, 2, 3 } };
  EXPECT_EQ(meshcheck::edges(tet).notTwo, 0u);
  EXPECT_EQ(meshcheck::edges(tet).sameDirection, 0u);
  EXPECT_NEAR(meshcheck::signedVolume(tet), 1.0 / 6, 1e-12);
  EXPECT_TRUE(meshcheck::InsideTester(tet).inside({ 0.1, 0.1, 0.1 }));
  EXPECT_FALSE(meshcheck::InsideTester(tet).inside({ 0.5, 0.5, 0.5 }));
  tet.t.pop_back();
  EXPECT_EQ(meshcheck::edges(tet).notTwo, 3u);
}

TEST(FiberHull, PhantomCrossingOneClosedHullPerBundle)
{
  const Fibers f = fixtures::phantom();
  const auto t0 = std::chrono::steady_clock::now();
  const be::FiberHullResult r = be::computeFiberHull(f.view(), be::FiberHullParams(), f.labels.data());
  const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("phantom crossing: %zu fibers, %zu points -> %d hulls, %zu triangles, voxel %.3f mm, %.3f s\n",
    f.offsets.size() - 1, f.numPoints(), r.numComponents, r.mesh.numTriangles(), r.voxelSize, sec);
  ASSERT_EQ(r.numComponents, 2);
  ASSERT_EQ(r.triangleBundle.size(), r.mesh.numTriangles());
  ASSERT_EQ(r.mesh.normals.size(), r.mesh.points.size());
  std::map<int, std::set<int>> bundles;
  for (size_t t = 0; t < r.mesh.numTriangles(); ++t) {
    bundles[r.triangleBundle[t]].insert(r.triangleComponent[t]);
  }
  ASSERT_EQ(bundles.size(), 2u);
  for (const auto& b : bundles) {
    ASSERT_EQ(b.second.size(), 1u) << "bundle " << b.first << " split";
    const meshcheck::Mesh m = component(r, *b.second.begin());
    expectClosedManifold(m, "bundle " + std::to_string(b.first));
    const double frac = insideFraction(f, b.first, { m }, 0.5 * r.voxelSize);
    const double vol = meshcheck::signedVolume(m);
    const double fvol = bruteFiberVolume(f, b.first, r.voxelSize, r.fiberRadius);
    std::printf("bundle %d: inside-or-within-half-voxel %.5f, hull %.0f mm3, rasterized fibers %.0f mm3, ratio %.3f\n",
      b.first, frac, vol, fvol, vol / fvol);
    EXPECT_GE(frac, 0.995);
    EXPECT_LE(vol / fvol, 1.6);
    EXPECT_GE(vol / fvol, 1.0);
  }
  // The library's own count of rasterized voxels agrees with the brute force.
  const double brute = bruteFiberVolume(f, 0, r.voxelSize, r.fiberRadius) + bruteFiberVolume(f, 1, r.voxelSize, r.fiberRadius);
  EXPECT_NEAR(r.fiberVolume / brute, 1.0, 0.01);
  EXPECT_LE(r.hullVolume / r.fiberVolume, 1.6);

  // Point normals: unit, outward (agree with the face normals around them).
  double agree = 0;
  std::vector<V3> fn(r.mesh.numPoints(), V3{ 0, 0, 0 });
  for (size_t t = 0; t < r.mesh.numTriangles(); ++t) {
    const float* p = r.mesh.points.data();
    const int64_t* i = &r.mesh.triangles[3 * t];
    const V3 a{ p[3 * i[0]], p[3 * i[0] + 1], p[3 * i[0] + 2] }, b{ p[3 * i[1]], p[3 * i[1] + 1], p[3 * i[1] + 2] },
      c{ p[3 * i[2]], p[3 * i[2] + 1], p[3 * i[2] + 2] };
    const V3 n = meshcheck::cross(meshcheck::sub(b, a), meshcheck::sub(c, a));
    for (int k = 0; k < 3; ++k) {
      fn[size_t(i[k])] = meshcheck::add(fn[size_t(i[k])], n);
    }
  }
  for (size_t v = 0; v < fn.size(); ++v) {
    const V3 n{ r.mesh.normals[3 * v], r.mesh.normals[3 * v + 1], r.mesh.normals[3 * v + 2] };
    EXPECT_NEAR(meshcheck::norm(n), 1.0, 1e-4);
    agree += meshcheck::dot(n, fn[v]) / meshcheck::norm(fn[v]) > 0.99 ? 1 : 0;
  }
  EXPECT_GE(agree / double(fn.size()), 0.999);
}

TEST(FiberHull, AllPhantomConfigurationsAreClosedManifolds)
{
  for (auto c : { be::PhantomConfiguration::Kissing, be::PhantomConfiguration::Fanning,
         be::PhantomConfiguration::ThreeWayCrossing }) {
    const Fibers f = fixtures::phantom(c);
    const be::FiberHullResult r = be::computeFiberHull(f.view(), be::FiberHullParams(), f.labels.data());
    ASSERT_GE(r.numComponents, 1);
    std::vector<meshcheck::Mesh> all;
    for (int k = 0; k < r.numComponents; ++k) {
      all.push_back(component(r, k));
      expectClosedManifold(all.back(), "configuration " + std::to_string(int(c)) + " hull " + std::to_string(k));
    }
    const double frac = insideFraction(f, -1, all, 0.5 * r.voxelSize);
    std::printf("configuration %d: %d hulls, inside %.5f, volume ratio %.3f\n", int(c), r.numComponents, frac,
      r.hullVolume / r.fiberVolume);
    EXPECT_GE(frac, 0.995);
    EXPECT_LE(r.hullVolume / r.fiberVolume, 1.6);
  }
}

TEST(FiberHull, MarchingTetrahedraFallbackIsClosedManifold)
{
  // The extractor used when the dual mesher's surface fails its checks, forced here.
  const Fibers f = fixtures::phantom(be::PhantomConfiguration::Fanning);
  be::FiberHullParams p;
  p.extraction = be::FiberHullParams::Extraction::MarchingTetrahedra;
  const be::FiberHullResult r = be::computeFiberHull(f.view(), p, f.labels.data());
  p.extraction = be::FiberHullParams::Extraction::Automatic;
  const be::FiberHullResult dual = be::computeFiberHull(f.view(), p, f.labels.data());
  std::printf("fanning: marching tetrahedra %zu triangles, dual mesher %zu\n", r.mesh.numTriangles(), dual.mesh.numTriangles());
  std::vector<meshcheck::Mesh> all;
  for (int k = 0; k < r.numComponents; ++k) {
    all.push_back(component(r, k));
    expectClosedManifold(all.back(), "marching tetrahedra hull " + std::to_string(k));
  }
  EXPECT_GE(insideFraction(f, -1, all, 0.5 * r.voxelSize), 0.995);
  EXPECT_LE(r.hullVolume / r.fiberVolume, 1.6);
  EXPECT_NEAR(r.hullVolume / dual.hullVolume, 1.0, 0.03);
}

TEST(FiberHull, CurvedAndTwistedBundles)
{
  // Not the straight phantom bundles: a U-shaped arc (180 degrees, radius 25 mm) and a helix
  // (radius 15 mm, pitch 30 mm), both with wobbling fibers, in one labelled set; then each
  // with a shrinking smoother, constraint off and on.
  Fibers f = fixtures::curved(
    [](double s) { return std::array<double, 3>{ 25 * std::cos(s / 25), 25 * std::sin(s / 25), 0.0 }; }, 4, 150,
    M_PI * 25, 0.8, 21, 0.6, 0);
  const double L = std::sqrt(15.0 * 15.0 * 4 * M_PI * M_PI + 30.0 * 30.0); // one turn
  fixtures::append(f, fixtures::curved(
                        [&](double s) {
                          const double t = 2 * M_PI * s / L;
                          return std::array<double, 3>{ 15 * std::cos(t) + 70, 15 * std::sin(t), 30 * t / (2 * M_PI) };
                        },
                        3.5, 150, 1.5 * L, 0.8, 22, 0.6, 1));
  const be::FiberHullResult r = be::computeFiberHull(f.view(), be::FiberHullParams(), f.labels.data());
  ASSERT_EQ(r.numComponents, 2);
  for (int k = 0; k < 2; ++k) {
    const meshcheck::Mesh m = component(r, k);
    int label = -1;
    for (size_t t = 0; t < r.mesh.numTriangles(); ++t) {
      if (r.triangleComponent[t] == k) {
        label = r.triangleBundle[t];
        break;
      }
    }
    expectClosedManifold(m, label ? "helix" : "arc");
    const double frac = insideFraction(f, label, { m }, 0.5 * r.voxelSize);
    const double ratio = meshcheck::signedVolume(m) / bruteFiberVolume(f, label, r.voxelSize, r.fiberRadius);
    std::printf("%s: %zu triangles, voxel %.3f, inside-or-within-half-voxel %.5f, volume ratio %.3f\n",
      label ? "helix" : "arc", m.t.size(), r.voxelSize, frac, ratio);
    EXPECT_GE(frac, 0.995);
    EXPECT_LE(ratio, 1.6);
    EXPECT_GE(ratio, 1.0);
  }
  be::FiberHullParams p;
  p.smoothing = be::FiberHullParams::Smoothing::Laplacian;
  p.smoothingIterations = 60;
  p.smoothingStrength = 0.7;
  p.closingSteps = 1;
  for (int keep = 0; keep < 2; ++keep) {
    p.keepOutsideFibers = keep == 1;
    const be::FiberHullResult q = be::computeFiberHull(f.view(), p, f.labels.data());
    std::vector<meshcheck::Mesh> all;
    for (int k = 0; k < q.numComponents; ++k) {
      all.push_back(component(q, k));
      if (keep) {
        expectClosedManifold(all.back(), "constrained curved hull");
      }
    }
    size_t outside = 0;
    insideFraction(f, -1, all, 0, &outside);
    std::printf("curved bundles, Laplacian x60, KeepOutsideFibers %d: %zu of %zu fiber points outside\n", keep, outside,
      f.numPoints());
    if (keep) {
      EXPECT_EQ(outside, 0u);
    } else {
      EXPECT_GT(outside, f.numPoints() / 100);
    }
  }
}

TEST(FiberHull, SplitFibersGiveOneHullPerComponent)
{
  Fibers f = fixtures::tube({ 0, 0, 0 }, { 1, 0, 0 }, 4, 80, 40, 0.5, 1);
  fixtures::append(f, fixtures::tube({ 0, 30, 0 }, { 0, 0, 1 }, 3, 60, 30, 0.5, 2));
  be::FiberHullParams p;
  p.voxelSize = 0.5;
  const be::FiberHullResult r = be::computeFiberHull(f.view(), p); // no labels
  ASSERT_EQ(r.numComponents, 2);
  const meshcheck::Mesh a = component(r, 0), b = component(r, 1);
  expectClosedManifold(a, "first");
  expectClosedManifold(b, "second");
  EXPECT_GE(meshcheck::signedVolume(a), meshcheck::signedVolume(b)); // largest first
  EXPECT_GE(insideFraction(f, -1, { a, b }, 0.25), 0.995);
}

TEST(FiberHull, KeepOutsideFibersStopsFibersPokingThrough)
{
  // A sparse bundle and a strongly shrinking smoother: without the constraint the surface
  // cuts through the fibers, with it no fiber point ends outside.
  const Fibers f = fixtures::tube({ 0, 0, 0 }, { 1, 0, 0 }, 3, 25, 40, 0.5, 7, 0.8);
  be::FiberHullParams p;
  p.voxelSize = 0.4;
  p.smoothing = be::FiberHullParams::Smoothing::Laplacian;
  p.smoothingIterations = 60;
  p.smoothingStrength = 0.7;
  p.keepOutsideFibers = false;
  const be::FiberHullResult off = be::computeFiberHull(f.view(), p);
  p.keepOutsideFibers = true;
  const be::FiberHullResult on = be::computeFiberHull(f.view(), p);
  std::vector<meshcheck::Mesh> mOff, mOn;
  for (int k = 0; k < off.numComponents; ++k) {
    mOff.push_back(component(off, k));
  }
  for (int k = 0; k < on.numComponents; ++k) {
    mOn.push_back(component(on, k));
    expectClosedManifold(mOn.back(), "constrained");
  }
  size_t outOff = 0, outOn = 0;
  insideFraction(f, -1, mOff, 0, &outOff);
  insideFraction(f, -1, mOn, 0, &outOn);
  std::printf("fiber points outside the hull: %zu of %zu unconstrained, %zu constrained\n", outOff, f.numPoints(), outOn);
  EXPECT_GT(outOff, f.numPoints() / 100); // pokes through
  EXPECT_EQ(outOn, 0u);                   // none
}

TEST(FiberHull, CavitiesAreFilled)
{
  // Fibers on latitude circles of a sphere: a closed shell whose inside is empty.
  Fibers f;
  const double R = 12;
  for (int i = 1; i < 40; ++i) {
    const double th = M_PI * i / 40.0;
    std::vector<float> ring;
    const int n = std::max(8, int(2 * M_PI * R * std::sin(th) / 0.5));
    for (int k = 0; k <= n; ++k) {
      const double ph = 2 * M_PI * k / n;
      ring.insert(ring.end(), { float(R * std::sin(th) * std::cos(ph)), float(R * std::sin(th) * std::sin(ph)),
                                float(R * std::cos(th)) });
    }
    f.add(ring);
  }
  be::FiberHullParams p;
  p.voxelSize = 0.5;
  const be::FiberHullResult r = be::computeFiberHull(f.view(), p);
  ASSERT_EQ(r.numComponents, 1);
  const meshcheck::Mesh m = component(r, 0);
  expectClosedManifold(m, "shell");
  EXPECT_TRUE(meshcheck::InsideTester(m).inside({ 0, 0, 0 })) << "the centre of the shell is not inside the hull";
  p.fillCavities = false;
  const be::FiberHullResult hollow = be::computeFiberHull(f.view(), p);
  EXPECT_EQ(hollow.numComponents, 2);
}

TEST(FiberHull, MemoryFollowsTheBundleNotTheBoundingBox)
{
  // Measured as the bytes OpenVDB's trees hold at their largest (Tree::memUsage), compared
  // with what one dense float image of the bounding box would take.
  be::FiberHullParams p;
  p.voxelSize = 0.5;
  p.smoothingIterations = 0; // the grids are gone before smoothing; this keeps the test short
  auto measure = [&](const Fibers& f, const char* what) {
    const be::FiberHullResult r = be::computeFiberHull(f.view(), p);
    float lo[3] = { 1e30f, 1e30f, 1e30f }, hi[3] = { -1e30f, -1e30f, -1e30f };
    for (size_t i = 0; i < f.numPoints(); ++i) {
      for (int a = 0; a < 3; ++a) {
        lo[a] = std::min(lo[a], f.points[3 * i + a]);
        hi[a] = std::max(hi[a], f.points[3 * i + a]);
      }
    }
    double box = 1;
    for (int a = 0; a < 3; ++a) {
      box *= (hi[a] - lo[a] + 10) / p.voxelSize;
    }
    double area = 0;
    for (size_t t = 0; t < r.mesh.numTriangles(); ++t) {
      const float* P = r.mesh.points.data();
      const int64_t* i = &r.mesh.triangles[3 * t];
      const V3 a{ P[3 * i[0]], P[3 * i[0] + 1], P[3 * i[0] + 2] }, b{ P[3 * i[1]], P[3 * i[1] + 1], P[3 * i[1] + 2] },
        c{ P[3 * i[2]], P[3 * i[2] + 1], P[3 * i[2] + 2] };
      area += 0.5 * meshcheck::norm(meshcheck::cross(meshcheck::sub(b, a), meshcheck::sub(c, a)));
    }
    std::printf("%-34s hull area %8.0f mm2, sparse grids %7.2f MB (%zu active voxels), dense float box %8.1f MB\n",
      what, area, r.peakGridBytes / 1e6, r.activeVoxels, 4 * box / 1e6);
    EXPECT_GT(r.peakGridBytes, 0u);
    return std::make_tuple(double(r.peakGridBytes), area, 4 * box);
  };
  // An oblique bundle across the box, and the same twice as long: surface x2, box x8.
  const double s = 1 / std::sqrt(3.0);
  const auto a = measure(fixtures::tube({ 0, 0, 0 }, { s, s, s }, 4, 200, 170, 1.0, 3), "oblique bundle 170 mm");
  const auto b = measure(fixtures::tube({ 0, 0, 0 }, { s, s, s }, 4, 200, 340, 1.0, 3), "oblique bundle 340 mm");
  EXPECT_LT(std::get<0>(a) / std::get<2>(a), 0.5);
  EXPECT_LT(std::get<0>(b) / std::get<2>(b), 0.15);
  const double growth = std::get<0>(b) / std::get<0>(a), surfaceGrowth = std::get<1>(b) / std::get<1>(a);
  EXPECT_LT(growth, 1.15 * surfaceGrowth); // with the surface (x2), not the box (x8); below
  EXPECT_GT(growth, 0.6 * surfaceGrowth);   // it by the grids' fixed part (partly filled leaves)
  // Two short bundles 30 mm apart and 300 mm apart: the same surface, a box 10x longer.
  Fibers near = fixtures::tube({ 0, 0, 0 }, { 1, 0, 0 }, 3, 100, 20, 0.5, 5);
  fixtures::append(near, fixtures::tube({ 0, 30, 0 }, { 1, 0, 0 }, 3, 100, 20, 0.5, 6));
  Fibers far = fixtures::tube({ 0, 0, 0 }, { 1, 0, 0 }, 3, 100, 20, 0.5, 5);
  fixtures::append(far, fixtures::tube({ 0, 300, 0 }, { 1, 0, 0 }, 3, 100, 20, 0.5, 6));
  const auto n = measure(near, "two bundles 30 mm apart");
  const auto fa = measure(far, "two bundles 300 mm apart");
  EXPECT_NEAR(std::get<1>(fa) / std::get<1>(n), 1.0, 0.01);
  EXPECT_NEAR(std::get<0>(fa) / std::get<0>(n), 1.0, 0.15); // box x9, memory the same
}

TEST(FiberHull, BadInput)
{
  be::FiberView empty;
  EXPECT_THROW(be::computeFiberHull(empty, {}), be::GeometryError);

  const float nan = std::numeric_limits<float>::quiet_NaN();
  Fibers allNan;
  allNan.add({ nan, nan, nan, nan, 0, 0 });
  try {
    be::computeFiberHull(allNan.view(), {});
    ADD_FAILURE() << "no error for fibers without finite points";
  } catch (const be::GeometryError& e) {
    EXPECT_NE(std::string(e.what()).find("finite"), std::string::npos) << e.what();
  }

  // Some NaN points: skipped with a warning, the rest makes a hull.
  Fibers mixed = fixtures::tube({ 0, 0, 0 }, { 1, 0, 0 }, 3, 30, 20, 0.5, 4);
  mixed.points[3 * 10 + 1] = nan;
  const auto rm = be::computeFiberHull(mixed.view(), {});
  EXPECT_GE(rm.numComponents, 1);
  bool warned = false;
  for (const auto& w : rm.warnings) {
    warned = warned || w.find("not finite") != std::string::npos;
  }
  EXPECT_TRUE(warned);

  // Empty fibers (cells without points), the last one too, with explicit point indices (so a
  // read past the last vertex would leave the index array): ignored.
  {
    const Fibers t = fixtures::tube({ 0, 0, 0 }, { 1, 0, 0 }, 3, 10, 10, 0.5, 4);
    const be::FiberView tv = t.view();
    std::vector<int64_t> offsets{ 0 };
    for (size_t i = 0; i < tv.numFibers; ++i) {
      offsets.push_back(tv.offsets[i + 1]);
      if (i == 0) {
        offsets.push_back(tv.offsets[i + 1]); // an empty fiber after the first
      }
    }
    offsets.push_back(offsets.back()); // and one at the end
    std::vector<int64_t> indices(size_t(offsets.back()));
    for (size_t v = 0; v < indices.size(); ++v) {
      indices[v] = tv.pointOf(v);
    }
    be::FiberView withEmpty = tv;
    withEmpty.offsets = offsets.data();
    withEmpty.numFibers = offsets.size() - 1;
    withEmpty.indices = indices.data();
    const auto re = be::computeFiberHull(withEmpty, {});
    const auto rt = be::computeFiberHull(tv, {});
    EXPECT_EQ(re.mesh.points, rt.mesh.points);
  }

  // Single-point fibers: balls, with a warning.
  Fibers single;
  single.add({ 0, 0, 0 });
  single.add({ 0.5f, 0, 0 });
  be::FiberHullParams p;
  p.voxelSize = 0.25;
  p.fiberRadius = 1.5;
  const auto rs = be::computeFiberHull(single.view(), p);
  ASSERT_EQ(rs.numComponents, 1);
  expectClosedManifold(component(rs, 0), "balls");
  EXPECT_FALSE(rs.warnings.empty());

  // Degenerate parameters: clear errors.
  const Fibers f = fixtures::tube({ 0, 0, 0 }, { 1, 0, 0 }, 3, 10, 10, 0.5, 4);
  auto expectError = [&](be::FiberHullParams q, const char* word) {
    try {
      be::computeFiberHull(f.view(), q);
      ADD_FAILURE() << "no error, expected one mentioning " << word;
    } catch (const be::GeometryError& e) {
      EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
    }
  };
  be::FiberHullParams q;
  q.voxelSize = std::nan("");
  expectError(q, "VoxelSize");
  q = {};
  q.voxelSize = 1e-6;
  expectError(q, "VoxelSize");
  q = {};
  q.closingSteps = -1;
  expectError(q, "ClosingSteps");
  q = {};
  q.smoothingStrength = 1.5;
  expectError(q, "SmoothingStrength");
  q = {};
  q.smoothingStrength = 0;
  expectError(q, "SmoothingStrength");
}

TEST(FiberHull, ProgressAndAbort)
{
  const Fibers f = fixtures::phantom();
  std::vector<double> seen;
  be::computeFiberHull(f.view(), {}, f.labels.data(), [&](double x) {
    seen.push_back(x);
    return true;
  });
  ASSERT_GT(seen.size(), 5u);
  for (size_t i = 1; i < seen.size(); ++i) {
    EXPECT_GE(seen[i], seen[i - 1] - 1e-12);
  }
  EXPECT_DOUBLE_EQ(seen.back(), 1.0);
  int calls = 0;
  EXPECT_THROW(be::computeFiberHull(f.view(), {}, f.labels.data(), [&](double) { return ++calls < 3; }), be::Aborted);
}

TEST(FiberHull, AutomaticVoxelSize)
{
  const Fibers f = fixtures::tube({ 0, 0, 0 }, { 1, 0, 0 }, 3, 10, 80, 0.5, 4);
  EXPECT_NEAR(be::automaticVoxelSize(f.view()), 0.8, 1e-6);
  Fibers point;
  point.add({ 1, 2, 3 });
  EXPECT_DOUBLE_EQ(be::automaticVoxelSize(point.view()), 1.0);
}

} // namespace
