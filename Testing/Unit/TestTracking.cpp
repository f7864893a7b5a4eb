// Deterministic peak tracking: geometry, accuracy on phantom crossings (truth and noisy peak
// fields), determinism across threads and seed partitions, stop reasons, bad input, the
// length cap, the distance transform, speed.
#include "be/Phantom.h"
#include "be/HARDIModel.h"
#include "be/SingleFiberResponse.h"
#include "be/Tracking.h"
#include "be/TractogramIO.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <random>
#include <set>
#include <stdexcept>
#include <string>

namespace {

using be::StopReason;
using be::Vec3;
const double kPi = 3.14159265358979323846;

double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }
Vec3 normalized(const Vec3& a) {
  const double n = norm(a);
  return { a[0] / n, a[1] / n, a[2] / n };
}
double axialAngleDeg(const Vec3& a, const Vec3& b) {
  return std::acos(std::min(1.0, std::abs(dot(a, b)) / (norm(a) * norm(b)))) * 180 / kPi;
}
/// Distance of p from the line through the origin along unit u.
double lineDistance(const Vec3& p, const Vec3& u) {
  const double t = dot(p, u);
  const Vec3 q{ p[0] - t * u[0], p[1] - t * u[1], p[2] - t * u[2] };
  return norm(q);
}

/// A peak field with its storage (the arrays the HARDI model will produce).
struct Field {
  be::VoxelGrid grid;
  std::vector<float> peaks, gfa, values;
  std::vector<uint8_t> count, ismi, mask;
  bool withGfa = true, withIsmi = true, withMask = false;
  double meanPeakErrorDeg = 0; ///< of the noisy variants: mean angle of the peaks to the truth
  be::PeakField view() const {
    be::PeakField f;
    f.grid = grid;
    f.peaks = peaks.data();
    f.peakCount = count.data();
    f.gfa = withGfa ? gfa.data() : nullptr;
    f.ismi = withIsmi ? ismi.data() : nullptr;
    f.mask = withMask ? mask.data() : nullptr;
    return f;
  }
  void resize(size_t nv) {
    peaks.assign(nv * 9, 0.f);
    gfa.assign(nv, 0.05f);
    count.assign(nv, 0);
    ismi.assign(nv, 0);
    mask.assign(nv, 1);
  }
  void setPeaks(size_t v, const std::vector<Vec3>& dirs) {
    count[v] = uint8_t(dirs.size());
    ismi[v] = uint8_t(std::min<size_t>(dirs.size(), 2));
    gfa[v] = dirs.empty() ? 0.05f : 0.5f;
    for (size_t q = 0; q < 3; ++q)
      for (size_t c = 0; c < 3; ++c)
        peaks[9 * v + 3 * q + c] = q < dirs.size() ? float(dirs[q][c]) : 0.f;
  }
};

be::VoxelGrid phantomGrid(const be::PhantomData& d) {
  be::VoxelGrid g;
  g.dims = d.dimensions;
  g.origin = d.origin;
  g.spacing = { d.voxelSize, d.voxelSize, d.voxelSize };
  return g;
}

/// Rotates u by a random small angle (each perpendicular component ~ N(0, sigma)).
Vec3 perturb(const Vec3& u, double sigmaDeg, std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, sigmaDeg * kPi / 180);
  const Vec3 h = std::abs(u[2]) < 0.9 ? Vec3{ 0, 0, 1 } : Vec3{ 1, 0, 0 };
  const Vec3 a = normalized({ h[1] * u[2] - h[2] * u[1], h[2] * u[0] - h[0] * u[2], h[0] * u[1] - h[1] * u[0] });
  const Vec3 b{ u[1] * a[2] - u[2] * a[1], u[2] * a[0] - u[0] * a[2], u[0] * a[1] - u[1] * a[0] };
  const double x = n(rng), y = n(rng);
  return normalized({ u[0] + x * a[0] + y * b[0], u[1] + x * a[1] + y * b[1], u[2] + x * a[2] + y * b[2] });
}

/// Peak field from the phantom's ground truth (directions packed, bundle order), optionally
/// with every direction perturbed by sigmaDeg and a random sign.
Field truthField(const be::PhantomData& d, double sigmaDeg = 0, uint64_t seed = 7) {
  Field f;
  f.grid = phantomGrid(d);
  f.resize(d.numVoxels());
  std::mt19937_64 rng(seed);
  double errSum = 0;
  size_t errCount = 0;
  for (size_t v = 0; v < d.numVoxels(); ++v) {
    std::vector<Vec3> dirs;
    for (int b = 0; b < 3; ++b) {
      const float* t = &d.trueDirections[v * 9 + size_t(3 * b)];
      if (t[0] == 0 && t[1] == 0 && t[2] == 0)
        continue;
      Vec3 u{ t[0], t[1], t[2] };
      if (sigmaDeg > 0) {
        const Vec3 truth = u;
        u = perturb(u, sigmaDeg, rng);
        errSum += axialAngleDeg(u, truth);
        ++errCount;
        if (rng() & 1)
          u = { -u[0], -u[1], -u[2] };
      }
      dirs.push_back(u);
    }
    f.setPeaks(v, dirs);
  }
  f.meanPeakErrorDeg = errCount ? errSum / double(errCount) : 0.0;
  return f;
}

be::PhantomParams crossing(double angle) {
  be::PhantomParams p;
  p.configuration = be::PhantomConfiguration::Crossing;
  p.crossingAngle = angle;
  p.snr = 0;
  p.numDirections = 6; // the signal is not used
  return p;
}

size_t nearestVoxel(const be::VoxelGrid& g, const Vec3& w) {
  const Vec3 c = g.worldToIndex(w);
  int idx[3];
  for (int a = 0; a < 3; ++a)
    idx[a] = std::min(std::max(int(std::floor(c[size_t(a)] + 0.5)), 0), g.dims[size_t(a)] - 1);
  return g.linearIndex(idx[0], idx[1], idx[2]);
}

/// Bit b of the bundle mask dilated by one voxel (3x3x3 cube).
std::vector<uint8_t> dilatedBundle(const be::PhantomData& d, int b) {
  const auto& n = d.dimensions;
  std::vector<uint8_t> out(d.numVoxels(), 0);
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) {
        bool any = false;
        for (int dk = -1; dk <= 1 && !any; ++dk)
          for (int dj = -1; dj <= 1 && !any; ++dj)
            for (int di = -1; di <= 1 && !any; ++di) {
              const int x = i + di, y = j + dj, z = k + dk;
              if (x < 0 || y < 0 || z < 0 || x >= n[0] || y >= n[1] || z >= n[2])
                continue;
              any = (d.bundleMask[size_t(x) + size_t(n[0]) * (size_t(y) + size_t(n[1]) * size_t(z))] >> b) & 1;
            }
        out[size_t(i) + size_t(n[0]) * (size_t(j) + size_t(n[1]) * size_t(k))] = any ? 1 : 0;
      }
  return out;
}

/// Seeds in a sphere on bundle b's axis, kept where the voxel holds bundle b only.
std::vector<Vec3> bundleSeeds(const be::PhantomData& d, const be::VoxelGrid& g, int b, const Vec3& axis, double t,
  double radius, int perVoxel) {
  const Vec3 c{ t * axis[0], t * axis[1], t * axis[2] };
  std::vector<Vec3> out;
  for (const Vec3& s : be::seedsInSphere(g, c, radius, perVoxel, 11))
    if (d.bundleMask[nearestVoxel(g, s)] == (1u << b))
      out.push_back(s);
  return out;
}

struct Metrics {
  size_t fibers = 0, jumped = 0, traversed = 0, points = 0, inDilated = 0;
  bool haveStops = true; ///< false for tractograms without StopReason (MRtrix's)
  double meanAngle = 0, maxAngle = 0;
  double jumpRate() const { return fibers ? double(jumped) / fibers : 1; }
  double inDilatedShare() const { return points ? double(inDilated) / points : 0; }
  double traversalShare() const { return fibers ? double(traversed) / fibers : 0; }
};

const be::NamedArray& array(const std::vector<be::NamedArray>& arrays, const std::string& name) {
  for (const auto& a : arrays)
    if (a.name == name)
      return a;
  throw std::runtime_error("no array " + name);
}

/// Scores fibers seeded in bundle b (straight, along axis): jumps into the other bundle's
/// voxels outside b's dilated mask, points in the dilated mask, tangent angle to the axis,
/// both ends leaving the volume.
Metrics score(const be::PhantomData& d, const be::VoxelGrid& g, const be::Tractogram& t, int b, const Vec3& axis) {
  const std::vector<uint8_t> dil = dilatedBundle(d, b);
  const auto& tangent = array(t.pointData, "Tangent").values;
  const auto& stop = array(t.cellData, "StopReason").values;
  Metrics m;
  double angleSum = 0;
  for (size_t f = 0; f < t.numStreamlines(); ++f) {
    bool jumped = false;
    for (int64_t p = t.offsets[f]; p < t.offsets[f + 1]; ++p) {
      const Vec3 x{ t.points[size_t(3 * p)], t.points[size_t(3 * p + 1)], t.points[size_t(3 * p + 2)] };
      const size_t v = nearestVoxel(g, x);
      const bool in = dil[v] != 0;
      m.inDilated += in ? 1 : 0;
      jumped = jumped || (!in && (d.bundleMask[v] & ~(1u << b)) != 0);
      const Vec3 tg{ tangent[size_t(3 * p)], tangent[size_t(3 * p + 1)], tangent[size_t(3 * p + 2)] };
      const double a = axialAngleDeg(tg, axis);
      angleSum += a;
      m.maxAngle = std::max(m.maxAngle, a);
      ++m.points;
    }
    m.jumped += jumped ? 1 : 0;
    m.traversed += stop[2 * f] == float(StopReason::LeftVolume) && stop[2 * f + 1] == float(StopReason::LeftVolume);
    m.haveStops = m.haveStops && stop[2 * f] >= 0;
  }
  m.fibers = t.numStreamlines();
  m.meanAngle = m.points ? angleSum / double(m.points) : 0;
  return m;
}

void print(const char* what, const Metrics& m) {
  std::printf("  %-40s fibers %5zu  jump %.4f  inDilated %.5f  meanAngle %.3f deg (max %.2f)", what, m.fibers, m.jumpRate(),
    m.inDilatedShare(), m.meanAngle, m.maxAngle);
  if (m.haveStops)
    std::printf("  traversal %.4f", m.traversalShare());
  std::printf("\n");
}

bool sameBytes(const be::Tractogram& a, const be::Tractogram& b) {
  auto eqf = [](const std::vector<float>& x, const std::vector<float>& y) {
    return x.size() == y.size() && (x.empty() || std::memcmp(x.data(), y.data(), x.size() * sizeof(float)) == 0);
  };
  if (!eqf(a.points, b.points) || a.offsets != b.offsets || a.pointData.size() != b.pointData.size() ||
    a.cellData.size() != b.cellData.size())
    return false;
  for (size_t i = 0; i < a.pointData.size(); ++i)
    if (a.pointData[i].name != b.pointData[i].name || !eqf(a.pointData[i].values, b.pointData[i].values))
      return false;
  for (size_t i = 0; i < a.cellData.size(); ++i)
    if (a.cellData[i].name != b.cellData[i].name || !eqf(a.cellData[i].values, b.cellData[i].values))
      return false;
  return true;
}

/// A cubic grid with one straight single-fibre cylinder of radius r through the origin.
Field cylinderField(const be::VoxelGrid& g, const Vec3& axis, double r) {
  Field f;
  f.grid = g;
  f.resize(g.numVoxels());
  for (int k = 0; k < g.dims[2]; ++k)
    for (int j = 0; j < g.dims[1]; ++j)
      for (int i = 0; i < g.dims[0]; ++i) {
        const Vec3 w = g.indexToWorld({ double(i), double(j), double(k) });
        if (lineDistance(w, axis) <= r)
          f.setPeaks(g.linearIndex(i, j, k), { axis });
      }
  return f;
}

be::VoxelGrid cube(int n, double h) {
  be::VoxelGrid g;
  g.dims = { n, n, n };
  g.spacing = { h, h, h };
  const double o = -h * (n - 1) / 2.0;
  g.origin = { o, o, o };
  return g;
}

template <class F>
std::string errorOf(F f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "<no exception>";
}

} // namespace

// ---- geometry -----------------------------------------------------------------------------

TEST(TrackingGrid, WorldIndexRoundTripOnAnObliqueGrid) {
  be::VoxelGrid g;
  g.dims = { 10, 12, 8 };
  g.origin = { 3, -4, 5 };
  g.spacing = { 1.5, 2, 2.5 };
  const double c = std::cos(0.3), s = std::sin(0.3);
  g.direction = { c, -s, 0, s, c, 0, 0, 0, 1 };
  const Vec3 ijk{ 2.25, -0.4, 7.1 };
  const Vec3 w = g.indexToWorld(ijk);
  const Vec3 back = g.worldToIndex(w);
  for (int a = 0; a < 3; ++a)
    EXPECT_NEAR(back[size_t(a)], ijk[size_t(a)], 1e-12);
  EXPECT_NEAR(w[0], 3 + c * 1.5 * 2.25 - s * 2 * -0.4, 1e-12);
  EXPECT_TRUE(g.containsIndex({ -0.5, 11.5, 0 }));
  EXPECT_FALSE(g.containsIndex({ -0.51, 0, 0 }));
  EXPECT_FALSE(g.containsIndex({ std::nan(""), 0, 0 }));
  const auto m = g.voxelToWorld();
  EXPECT_NEAR(m[0] * ijk[0] + m[1] * ijk[1] + m[2] * ijk[2] + m[3], w[0], 1e-12);
}

TEST(TrackingDistance, MatchesBruteForceOnAnisotropicRandomMask) {
  be::VoxelGrid g;
  g.dims = { 9, 7, 6 };
  g.spacing = { 1.0, 2.0, 0.7 };
  std::mt19937_64 rng(3);
  std::vector<uint8_t> sites(g.numVoxels());
  for (auto& s : sites)
    s = (rng() % 23) == 0;
  for (bool exterior : { false, true }) {
    const auto d = be::squaredDistanceTransform(g, sites.data(), exterior);
    for (int k = 0; k < g.dims[2]; ++k)
      for (int j = 0; j < g.dims[1]; ++j)
        for (int i = 0; i < g.dims[0]; ++i) {
          double best = std::numeric_limits<double>::infinity();
          for (int z = -1; z <= g.dims[2]; ++z)
            for (int y = -1; y <= g.dims[1]; ++y)
              for (int x = -1; x <= g.dims[0]; ++x) {
                const bool outside = x < 0 || y < 0 || z < 0 || x >= g.dims[0] || y >= g.dims[1] || z >= g.dims[2];
                if (outside ? !exterior : !sites[g.linearIndex(x, y, z)])
                  continue;
                const double dx = (x - i) * g.spacing[0], dy = (y - j) * g.spacing[1], dz = (z - k) * g.spacing[2];
                best = std::min(best, dx * dx + dy * dy + dz * dz);
              }
          ASSERT_NEAR(d[g.linearIndex(i, j, k)], best, 1e-4 * (1 + best)) << i << "," << j << "," << k << " ext " << exterior;
        }
  }
}

TEST(TrackingDistance, SignedMapOfASlab) {
  be::VoxelGrid g;
  g.dims = { 20, 3, 3 };
  std::vector<uint8_t> m(g.numVoxels(), 0);
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 5; i < 15; ++i)
        m[g.linearIndex(i, j, k)] = 1;
  // Slab along x only: distance along x matters in the middle row; the y/z volume faces
  // (exterior counts as outside) are 1.5 voxels away from the middle row.
  const auto sd = be::signedDistanceMap(g, m.data());
  EXPECT_FLOAT_EQ(sd[g.linearIndex(5, 1, 1)], 0.5f);
  EXPECT_FLOAT_EQ(sd[g.linearIndex(7, 1, 1)], 1.5f);  // min(3, 2 to the y faces) - 0.5
  EXPECT_FLOAT_EQ(sd[g.linearIndex(4, 1, 1)], -0.5f);
  EXPECT_FLOAT_EQ(sd[g.linearIndex(0, 1, 1)], -4.5f);
  std::vector<uint8_t> empty(g.numVoxels(), 0);
  EXPECT_TRUE(std::isnan(be::signedDistanceMap(g, empty.data())[0]));
}

// ---- straight bundles ---------------------------------------------------------------------

TEST(Tracking, StraightObliqueBundleGivesStraightFibersAlongTruth) {
  const Vec3 axis = normalized({ 1, 2, 0.5 });
  for (auto integrator : { be::TrackingParams::RK2, be::TrackingParams::RK4 }) {
    for (auto interp : { be::TrackingParams::Trilinear, be::TrackingParams::Nearest }) {
      // Oblique grid with anisotropic voxels: world/index conversions must be consistent.
      be::VoxelGrid g = cube(30, 1.0);
      g.spacing = { 1.0, 1.2, 0.9 };
      const double c = std::cos(0.4), s = std::sin(0.4);
      g.direction = { c, 0, s, 0, 1, 0, -s, 0, c };
      g.origin = { -14, -17, -12 };
      const Field f = cylinderField(g, axis, 6);
      be::TrackingParams p;
      p.integrator = integrator;
      p.interpolation = interp;
      p.minLength = 5;
      const be::Tracker tracker(f.view(), p);
      be::TrackingStats st;
      const auto seeds = be::seedsInSphere(g, { 0, 0, 0 }, 3.0, 1, 5);
      ASSERT_GT(seeds.size(), 20u);
      const be::Tractogram t = be::trackAll(tracker, seeds, 2, 0, &st);
      t.validate();
      ASSERT_EQ(t.numStreamlines(), seeds.size());
      const auto& seedId = array(t.cellData, "SeedId").values;
      const auto& length = array(t.cellData, "Length").values;
      const auto& tangent = array(t.pointData, "Tangent").values;
      for (size_t fi = 0; fi < t.numStreamlines(); ++fi) {
        const Vec3 sd = seeds[size_t(seedId[fi])];
        for (int64_t q = t.offsets[fi]; q < t.offsets[fi + 1]; ++q) {
          const Vec3 x{ t.points[size_t(3 * q)] - sd[0], t.points[size_t(3 * q + 1)] - sd[1], t.points[size_t(3 * q + 2)] - sd[2] };
          ASSERT_LT(lineDistance(x, axis), 1e-4);
          ASSERT_LT(axialAngleDeg({ tangent[size_t(3 * q)], tangent[size_t(3 * q + 1)], tangent[size_t(3 * q + 2)] }, axis), 1e-3);
        }
        EXPECT_NEAR(length[fi], (t.offsets[fi + 1] - t.offsets[fi] - 1) * p.stepSize, 1e-4);
        EXPECT_GT(length[fi], 20.0); // crosses most of the cylinder inside the 30-voxel cube
      }
    }
  }
}

TEST(Tracking, WMDistanceIsTheDistanceToTheBundleWall) {
  const be::VoxelGrid g = cube(41, 1.0);
  const double R = 8;
  const Field f = cylinderField(g, { 1, 0, 0 }, R);
  be::TrackingParams p;
  const be::Tracker tracker(f.view(), p);
  const be::Tractogram t = be::trackAll(tracker, be::seedsInSphere(g, { 0, 0, 0 }, 7, 1, 2), 1);
  ASSERT_GT(t.numStreamlines(), 100u);
  const auto& wmd = array(t.pointData, "WMDistance").values;
  double worst = 0, bias = 0;
  size_t n = 0;
  for (size_t q = 0; q < t.numPoints(); ++q) {
    const Vec3 x{ t.points[3 * q], t.points[3 * q + 1], t.points[3 * q + 2] };
    if (std::abs(x[0]) > 20 - R - 1)
      continue; // near the x faces the volume edge is closer than the wall
    // The voxelised wall is jagged: it lies between R - 0.5 and R + 0.5 voxel from the axis.
    const double expect = R - std::hypot(x[1], x[2]);
    worst = std::max(worst, std::abs(wmd[q] - expect));
    bias += wmd[q] - expect;
    ++n;
  }
  std::printf("  WMDistance - (R - r): mean %.3f, worst %.3f mm over %zu points\n", bias / n, worst, n);
  EXPECT_LT(worst, 0.75);
  EXPECT_LT(std::abs(bias / n), 0.5); // the jagged wall's notches are nearer than R
  EXPECT_NEAR(tracker.sampleWMDistance({ 0, 0, 0 }), R, 0.6);
  EXPECT_LT(tracker.sampleWMDistance({ 0, 12, 0 }), 0.f);
}

// ---- phantom crossings --------------------------------------------------------------------

TEST(Tracking, CrossingsOnPhantomTruth) {
  for (double angle : { 90.0, 60.0, 45.0 }) {
    const be::PhantomParams pp = crossing(angle);
    const be::PhantomData d = be::makePhantom(pp);
    const be::VoxelGrid g = phantomGrid(d);
    const double a = angle * kPi / 180;
    const Vec3 axes[2] = { { 1, 0, 0 }, { std::cos(a), std::sin(a), 0 } };
    for (double sigma : { 0.0, 1.5, 5.0 }) {
      const Field f = truthField(d, sigma);
      be::TrackingParams p;
      const be::Tracker tracker(f.view(), p);
      // Noise-free and mildly noisy peaks (about what the HARDI model gives on the noise-free
      // phantom): within 2 degrees of the truth. Strong noise: well below the peaks' own error.
      const double angleLimit = sigma < 2 ? 2.0 : 0.6 * f.meanPeakErrorDeg;
      std::printf("crossing %.0f deg, peak noise sigma %.1f deg (mean peak error %.2f deg), angle limit %.2f\n", angle,
        sigma, f.meanPeakErrorDeg, angleLimit);
      for (int b = 0; b < 2; ++b) {
        // A sphere on the axis, 24 mm from the crossing, in the single-fibre part.
        const auto seeds = bundleSeeds(d, g, b, axes[b], -24, 6, 2);
        ASSERT_GT(seeds.size(), 100u);
        const be::Tractogram t = be::trackAll(tracker, seeds, 2);
        const Metrics m = score(d, g, t, b, axes[b]);
        char what[64];
        std::snprintf(what, sizeof(what), "bundle %d, sphere seeds", b);
        print(what, m);
        EXPECT_EQ(m.fibers, seeds.size());
        EXPECT_LE(m.jumpRate(), 0.01) << angle << " deg, bundle " << b;
        EXPECT_GE(m.inDilatedShare(), 0.99) << angle << " deg, bundle " << b;
        EXPECT_LE(m.meanAngle, angleLimit) << angle << " deg, bundle " << b;
        EXPECT_GE(m.traversalShare(), 0.95) << angle << " deg, bundle " << b;

        // Harder: every single-fibre voxel of the bundle, edges included.
        std::vector<uint8_t> only(d.numVoxels());
        for (size_t v = 0; v < d.numVoxels(); ++v)
          only[v] = d.bundleMask[v] == (1u << b);
        const be::Tractogram tm = be::trackAll(tracker, be::seedsFromMask(g, only.data(), 1, 3), 2);
        const Metrics mm = score(d, g, tm, b, axes[b]);
        std::snprintf(what, sizeof(what), "bundle %d, whole-mask seeds", b);
        print(what, mm);
        EXPECT_LE(mm.jumpRate(), 0.01) << angle << " deg, bundle " << b;
        EXPECT_GE(mm.inDilatedShare(), 0.99) << angle << " deg, bundle " << b;
        EXPECT_LE(mm.meanAngle, angleLimit) << angle << " deg, bundle " << b;
      }
    }
  }
}

/// The 45-degree crossing as the CSD model gives it at SNR 20 (measured on the DIPY-simulated
/// phantom, issue 4): in a share `merged` of the crossing voxels the two lobes merged into one
/// peak between the bundles; in the others both peaks are pulled `pull` degrees towards each
/// other; every peak has sigmaDeg of noise. Single-fibre voxels get sigmaDeg noise only.
Field crossingWithMergedLobes(const be::PhantomData& d, double merged, double pull, double sigmaDeg, uint64_t seed) {
  Field f;
  f.grid = phantomGrid(d);
  f.resize(d.numVoxels());
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0, 1);
  for (size_t v = 0; v < d.numVoxels(); ++v) {
    std::vector<Vec3> t;
    for (int b = 0; b < 3; ++b) {
      const float* p = &d.trueDirections[v * 9 + size_t(3 * b)];
      if (p[0] != 0 || p[1] != 0 || p[2] != 0)
        t.push_back(normalized({ p[0], p[1], p[2] }));
    }
    std::vector<Vec3> dirs;
    if (t.size() == 2) {
      if (dot(t[0], t[1]) < 0)
        t[1] = { -t[1][0], -t[1][1], -t[1][2] };
      const Vec3 mid = normalized({ t[0][0] + t[1][0], t[0][1] + t[1][1], t[0][2] + t[1][2] });
      if (u01(rng) < merged) {
        dirs.push_back(perturb(mid, sigmaDeg, rng));
      } else {
        const double half = std::acos(std::min(1.0, dot(t[0], mid)));
        const double s = std::sin(half - pull * kPi / 180) / std::sin(half);
        for (const Vec3& a : t) {
          // a rotated by `pull` towards mid, in their plane (slerp).
          const double c = std::sin(pull * kPi / 180) / std::sin(half);
          dirs.push_back(perturb(normalized({ s * a[0] + c * mid[0], s * a[1] + c * mid[1], s * a[2] + c * mid[2] }), sigmaDeg, rng));
        }
      }
    } else {
      for (const Vec3& a : t)
        dirs.push_back(perturb(a, sigmaDeg, rng));
    }
    f.setPeaks(v, dirs);
  }
  return f;
}

TEST(Tracking, MergedCrossingLobesDoNotHandFibersOver) {
  // With the last step as the reference for the peak choice (referenceLength 0) the
  // acceptance cone moves with the fiber: merged peaks between the bundles turn it a little,
  // which brings the next ones into the cone, until the other bundle's peaks are in it. The
  // default reference (the chord over one voxel) is not moved by single voxels.
  const be::PhantomData d = be::makePhantom(crossing(45));
  const be::VoxelGrid g = phantomGrid(d);
  const Vec3 axis{ 1, 0, 0 };
  const auto seeds = bundleSeeds(d, g, 0, axis, -24, 6, 2);
  ASSERT_GT(seeds.size(), 100u);
  // The field's parameters are those measured on HARDIModel(CSD) of the DIPY-simulated 45-degree,
  // SNR 20 phantom: 16% of the crossing voxels with a single (merged) peak, bundle 0's peak
  // pulled 1-4 degrees (median-mean) towards the other bundle, a few degrees of scatter. Here
  // the merged voxels are independent per voxel and sit exactly between the bundles, harsher
  // than the real field, where the default meets the 1% (check_tracking_scores.py,
  // ctest tracking_scores_peers): per draw the default jumps 0-15% here. The test checks the
  // mechanism: in every draw no more jumps and no fewer points in the bundle than with the
  // last step as the reference, and on average at least 1.5 times fewer jumps.
  double oldJumps = 0, newJumps = 0, newIn = 0;
  const int draws = 5;
  for (uint64_t seed = 1; seed <= uint64_t(draws); ++seed) {
    const Field f = crossingWithMergedLobes(d, 0.16, 3.0, 4.0, seed);
    Metrics m[2];
    for (int mode = 0; mode < 2; ++mode) {
      be::TrackingParams p;
      p.referenceLength = mode == 0 ? 0.0 : -1.0;
      const be::Tracker tracker(f.view(), p);
      m[mode] = score(d, g, be::trackAll(tracker, seeds, 2), 0, axis);
      char what[64];
      std::snprintf(what, sizeof(what), "draw %d, reference %s", int(seed), mode == 0 ? "last step" : "one voxel");
      print(what, m[mode]);
    }
    oldJumps += m[0].jumpRate() / draws;
    newJumps += m[1].jumpRate() / draws;
    newIn += m[1].inDilatedShare() / draws;
    EXPECT_LE(m[1].jumpRate(), m[0].jumpRate()) << "draw " << seed;
    EXPECT_GE(m[1].inDilatedShare(), m[0].inDilatedShare()) << "draw " << seed;
    EXPECT_LE(m[1].meanAngle, m[0].meanAngle) << "draw " << seed;
  }
  std::printf("  mean over %d draws: jumps %.4f (last step) vs %.4f (one voxel), in dilated mask %.4f\n", draws,
    oldJumps, newJumps, newIn);
  // The mechanism is real on this field (else the test would not test the option).
  EXPECT_GT(oldJumps, 0.03);
  EXPECT_GT(oldJumps, 1.5 * newJumps); // measured: 7.3% vs 4.2%
}

TEST(Tracking, NearestVsTrilinearOnNoisyPeaks) {
  // The reason the default is Trilinear: on noisy peaks it averages the per-voxel errors over
  // the 8 neighbours (RK stages add more samples), where Nearest copies each voxel's error.
  const be::PhantomData d = be::makePhantom(crossing(60));
  const be::VoxelGrid g = phantomGrid(d);
  const Vec3 axis{ 1, 0, 0 };
  const auto seeds = bundleSeeds(d, g, 0, axis, -24, 6, 2);
  for (double sigma : { 0.0, 5.0, 10.0 }) {
    const Field f = truthField(d, sigma, 21);
    Metrics m[2];
    for (int mode = 0; mode < 2; ++mode) {
      be::TrackingParams p;
      p.interpolation = mode == 0 ? be::TrackingParams::Trilinear : be::TrackingParams::Nearest;
      const be::Tracker tracker(f.view(), p);
      m[mode] = score(d, g, be::trackAll(tracker, seeds, 2), 0, axis);
      char what[64];
      std::snprintf(what, sizeof(what), "noise %2.0f deg, %s", sigma, mode == 0 ? "trilinear" : "nearest");
      print(what, m[mode]);
    }
    if (sigma > 0) {
      EXPECT_LT(m[0].meanAngle, m[1].meanAngle);
      EXPECT_GE(m[0].traversalShare(), m[1].traversalShare());
    }
  }
}

TEST(Tracking, CurvedFanningBundleFollowsTruth) {
  be::PhantomParams pp = crossing(90);
  pp.configuration = be::PhantomConfiguration::Fanning;
  const be::PhantomData d = be::makePhantom(pp);
  const be::VoxelGrid g = phantomGrid(d);
  const Field f = truthField(d);
  const be::Tracker tracker(f.view(), be::TrackingParams{});
  std::vector<Vec3> seeds;
  for (const Vec3& s : be::seedsInSphere(g, { -20, 0, 0 }, 4, 2, 1))
    if (d.bundleMask[nearestVoxel(g, s)] == 1)
      seeds.push_back(s);
  const be::Tractogram t = be::trackAll(tracker, seeds, 2);
  ASSERT_GT(t.numStreamlines(), 50u);
  // Compare with the exact fan direction at each point: from the apex.
  const double apex = 1.2 * (d.voxelSize * (d.dimensions[0] - 1) / 2.0) + d.voxelSize;
  const auto& tangent = array(t.pointData, "Tangent").values;
  double sum = 0;
  for (size_t q = 0; q < t.numPoints(); ++q) {
    const Vec3 truth{ t.points[3 * q] + apex, t.points[3 * q + 1], t.points[3 * q + 2] };
    sum += axialAngleDeg({ tangent[3 * q], tangent[3 * q + 1], tangent[3 * q + 2] }, truth);
  }
  std::printf("  fanning: %zu fibers, mean angle to the fan direction %.3f deg\n", t.numStreamlines(), sum / t.numPoints());
  EXPECT_LE(sum / double(t.numPoints()), 2.0);
}

TEST(Tracking, TightlyCurvedTorusBundle) {
  // A ring bundle (radius of curvature 10 mm) on 2 mm voxels: the direction turns 11 degrees
  // per voxel, so far neighbours' peaks fall outside the 15-degree preferred cone (default
  // peakAngle; 30 for comparison). Fibers must still go round (closed loop: MaxLength at
  // both ends) and stay on the ring.
  for (double sigma : { 0.0, 4.0 }) {
    be::VoxelGrid g = cube(20, 2.0);
    g.dims[2] = 6;
    g.origin[2] = -5;
    const double Rc = 10, r = 4;
    Field f;
    f.grid = g;
    f.resize(g.numVoxels());
    std::mt19937_64 rng(2);
    for (int k = 0; k < g.dims[2]; ++k)
      for (int j = 0; j < g.dims[1]; ++j)
        for (int i = 0; i < g.dims[0]; ++i) {
          const Vec3 w = g.indexToWorld({ double(i), double(j), double(k) });
          const double rho = std::hypot(w[0], w[1]);
          if (std::hypot(rho - Rc, w[2]) <= r) {
            Vec3 u{ -w[1] / rho, w[0] / rho, 0 };
            if (sigma > 0)
              u = perturb(u, sigma, rng);
            f.setPeaks(g.linearIndex(i, j, k), { u });
          }
        }
    for (double pa : { 15.0, 30.0 }) {
      be::TrackingParams p;
      p.maxLength = 2 * kPi * Rc * 1.5;
      p.peakAngle = pa;

      const be::Tracker tracker(f.view(), p);
      be::TrackingStats st;
      const auto seeds = be::seedsInSphere(g, { Rc, 0, 0 }, 3, 8, 4);
      const auto t = be::trackAll(tracker, seeds, 2, 0, &st);
      double worst = 0, sum = 0;
      for (size_t q = 0; q < t.numPoints(); ++q) {
        const double dev = std::hypot(std::hypot(t.points[3 * q], t.points[3 * q + 1]) - Rc, t.points[3 * q + 2]);
        worst = std::max(worst, dev);
        sum += dev;
      }
      std::printf("  torus, peakAngle %.0f, noise %.0f deg: %zu of %zu fibers, MaxLength ends %zu, mean/max "
                  "distance from the ring axis %.2f/%.2f mm\n",
        pa, sigma, st.fibers, seeds.size(), st.stops[size_t(StopReason::MaxLength)], sum / double(t.numPoints()), worst);
      EXPECT_EQ(st.fibers, seeds.size());
      // Noise costs the tight cone some averaging (fewer accepted neighbours) in this 2-voxel
      // thin ring: a few fibers random-walk out of it.
      EXPECT_GE(double(st.stops[size_t(StopReason::MaxLength)]), (sigma > 0 ? 0.7 : 0.95) * 2 * double(st.fibers));
      EXPECT_LT(worst, r + 1.0);
    }
  }
}

// ---- determinism --------------------------------------------------------------------------

TEST(Tracking, IdenticalBytesForAnyThreadCountAndSeedPartition) {
  const be::PhantomData d = be::makePhantom(crossing(45));
  const be::VoxelGrid g = phantomGrid(d);
  const Field f = truthField(d, 8.0, 5);
  for (auto integrator : { be::TrackingParams::RK2, be::TrackingParams::RK4 }) {
    be::TrackingParams p;
    p.integrator = integrator;
    const be::Tracker tracker(f.view(), p);
    std::vector<uint8_t> wm(d.numVoxels());
    for (size_t v = 0; v < d.numVoxels(); ++v)
      wm[v] = d.fiberCount[v] > 0;
    std::vector<Vec3> seeds;
    const auto maskSeeds = be::seedsFromMask(g, wm.data(), 1, 9);
    for (size_t i = 0; i < maskSeeds.size(); i += 2)
      seeds.push_back(maskSeeds[i]);
    ASSERT_GT(seeds.size(), 1500u);
    const be::Tractogram ref = be::trackAll(tracker, seeds, 1);
    ASSERT_GT(ref.numStreamlines(), 1000u);
    for (int threads : { 2, 4, 7 })
      EXPECT_TRUE(sameBytes(ref, be::trackAll(tracker, seeds, threads))) << threads << " threads";

    // Ranks: each tracks its slice with the matching seed-id offset; concatenation = 1 rank.
    for (int ranks : { 2, 3, 5 }) {
      be::Tractogram all;
      for (int r = 0; r < ranks; ++r) {
        const auto range = be::seedRangeForRank(seeds.size(), r, ranks);
        const std::vector<Vec3> part(seeds.begin() + long(range.first), seeds.begin() + long(range.second));
        const be::Tractogram t = be::trackAll(tracker, part, 2, int64_t(range.first));
        if (r == 0) {
          all = t;
          continue;
        }
        const int64_t base = int64_t(all.numPoints());
        all.points.insert(all.points.end(), t.points.begin(), t.points.end());
        for (size_t i = 1; i < t.offsets.size(); ++i)
          all.offsets.push_back(base + t.offsets[i]);
        for (size_t a = 0; a < t.pointData.size(); ++a)
          all.pointData[a].values.insert(all.pointData[a].values.end(), t.pointData[a].values.begin(), t.pointData[a].values.end());
        for (size_t a = 0; a < t.cellData.size(); ++a)
          all.cellData[a].values.insert(all.cellData[a].values.end(), t.cellData[a].values.begin(), t.cellData[a].values.end());
      }
      EXPECT_TRUE(sameBytes(ref, all)) << ranks << " ranks";
    }
  }
}

TEST(Tracking, SeedJitterDependsOnlyOnTheVoxel) {
  const be::VoxelGrid g = cube(12, 2.0);
  std::vector<uint8_t> a(g.numVoxels(), 0), b(g.numVoxels(), 0), ab(g.numVoxels(), 0);
  std::mt19937_64 rng(1);
  for (size_t v = 0; v < g.numVoxels(); ++v) {
    const int r = int(rng() % 3);
    a[v] = r == 1;
    b[v] = r == 2;
    ab[v] = r != 0;
  }
  auto key = [](const Vec3& x) { return std::array<double, 3>{ x[0], x[1], x[2] }; };
  std::set<std::array<double, 3>> parts, whole;
  for (const auto& x : be::seedsFromMask(g, a.data(), 3, 42))
    parts.insert(key(x));
  for (const auto& x : be::seedsFromMask(g, b.data(), 3, 42))
    parts.insert(key(x));
  const auto all = be::seedsFromMask(g, ab.data(), 3, 42);
  for (const auto& x : all)
    whole.insert(key(x));
  EXPECT_EQ(parts, whole);
  EXPECT_EQ(whole.size(), all.size()); // no duplicates
  // Same seed, same points; another seed, other points; all inside their voxel.
  EXPECT_EQ(all, be::seedsFromMask(g, ab.data(), 3, 42));
  EXPECT_NE(all, be::seedsFromMask(g, ab.data(), 3, 43));
  for (const auto& x : all) {
    const Vec3 c = g.worldToIndex(x);
    EXPECT_TRUE(ab[nearestVoxel(g, x)]) << c[0] << " " << c[1] << " " << c[2];
  }
  // Sphere and box seeds are inside their shapes and equally reproducible.
  const auto sph = be::seedsInSphere(g, { 1, -2, 0.5 }, 5, 4, 8);
  EXPECT_GT(sph.size(), 4 * 50u);
  for (const auto& x : sph)
    EXPECT_LE(norm({ x[0] - 1, x[1] + 2, x[2] - 0.5 }), 5.0);
  EXPECT_EQ(sph, be::seedsInSphere(g, { 1, -2, 0.5 }, 5, 4, 8));
  const auto box = be::seedsInBox(g, { -3, -3, -1 }, { 4, 2, 1 }, 2, 8);
  EXPECT_GT(box.size(), 10u); // 70 mm^3 of 8 mm^3 voxels, 2 per voxel: ~17
  for (const auto& x : box) {
    EXPECT_TRUE(x[0] >= -3 && x[0] <= 4 && x[1] >= -3 && x[1] <= 2 && x[2] >= -1 && x[2] <= 1);
  }
  // Partitions of a seed list.
  size_t covered = 0;
  for (int r = 0; r < 7; ++r) {
    const auto rg = be::seedRangeForRank(100, r, 7);
    EXPECT_EQ(rg.first, covered);
    covered = rg.second;
  }
  EXPECT_EQ(covered, 100u);
}

// ---- stop reasons -------------------------------------------------------------------------

namespace {
/// Straight x bundle filling a 40x10x10 grid of 1 mm voxels; seed at the centre.
Field xField() {
  be::VoxelGrid g;
  g.dims = { 40, 10, 10 };
  g.origin = { -19.5, -4.5, -4.5 };
  Field f;
  f.grid = g;
  f.resize(g.numVoxels());
  for (size_t v = 0; v < g.numVoxels(); ++v)
    f.setPeaks(v, { { 1, 0, 0 } });
  return f;
}

be::FiberResult trackOne(const Field& f, const be::TrackingParams& p, const Vec3& seed = { 0.1, 0.2, 0.3 }) {
  const be::Tracker tracker(f.view(), p);
  be::TrackingWorkspace ws;
  be::FiberResult r;
  tracker.trackSeed(seed, 17, ws, r);
  return r;
}

/// Applies fn to every voxel with x > 5 mm.
template <class Fn>
void beyond(Field& f, Fn fn) {
  for (int k = 0; k < f.grid.dims[2]; ++k)
    for (int j = 0; j < f.grid.dims[1]; ++j)
      for (int i = 0; i < f.grid.dims[0]; ++i)
        if (f.grid.indexToWorld({ double(i), double(j), double(k) })[0] > 5)
          fn(f.grid.linearIndex(i, j, k));
}
} // namespace

TEST(TrackingStop, EveryReasonIsRecorded) {
  be::TrackingParams p;
  {
    const auto r = trackOne(xField(), p);
    EXPECT_EQ(r.stopForward, StopReason::LeftVolume);
    EXPECT_EQ(r.stopBackward, StopReason::LeftVolume);
    EXPECT_EQ(r.seedId, 17);
    EXPECT_NEAR(r.points.front()[0], -19.9, 0.5 + 1e-9); // within one step of the -x face (-20)
    EXPECT_NEAR(r.points.back()[0], 19.9, 0.5 + 1e-9);
    EXPECT_EQ(r.points[r.seedIndex], (Vec3{ 0.1, 0.2, 0.3 }));
  }
  {
    Field f = xField();
    f.withMask = true;
    beyond(f, [&](size_t v) { f.mask[v] = 0; });
    const auto r = trackOne(f, p);
    EXPECT_EQ(r.stopForward, StopReason::OutsideMask);
    EXPECT_EQ(r.stopBackward, StopReason::LeftVolume);
    EXPECT_LE(r.points.back()[0], 5.0); // the last voxel inside the mask ends at x = 5
    EXPECT_GT(r.points.back()[0], 4.5);
  }
  {
    Field f = xField();
    beyond(f, [&](size_t v) { f.gfa[v] = 0.02f; });
    const auto r = trackOne(f, p);
    EXPECT_EQ(r.stopForward, StopReason::LowAnisotropy);
    EXPECT_NEAR(r.points.back()[0], 4.5 + (0.5 - 0.1) / (0.5 - 0.02), 0.5); // GFA crosses 0.1 there
  }
  {
    Field f = xField();
    beyond(f, [&](size_t v) { f.ismi[v] = 0; });
    EXPECT_EQ(trackOne(f, p).stopForward, StopReason::Isotropic);
  }
  {
    // A 90-degree turn: no peak within the angle limits ahead.
    Field f = xField();
    beyond(f, [&](size_t v) { f.setPeaks(v, { { 0, 1, 0 } }); });
    const auto r = trackOne(f, p);
    EXPECT_EQ(r.stopForward, StopReason::MaxAngle);
    EXPECT_LT(r.points.back()[0], 6.0);
  }
  {
    // Peaks gone (no GFA, no ISMI to stop earlier).
    Field f = xField();
    f.withGfa = f.withIsmi = false;
    beyond(f, [&](size_t v) { f.setPeaks(v, {}); });
    const auto r = trackOne(f, p);
    EXPECT_EQ(r.stopForward, StopReason::NoDirection);
    EXPECT_TRUE(std::isnan(r.gfa[0]));
    EXPECT_EQ(r.ismi[0], 1); // from the peak count
  }
  {
    be::TrackingParams q = p;
    q.maxLength = 12;
    const auto r = trackOne(xField(), q);
    EXPECT_EQ(r.stopForward, StopReason::MaxLength);
    EXPECT_EQ(r.stopBackward, StopReason::MaxLength);
    EXPECT_DOUBLE_EQ(r.length, 12.0);
    EXPECT_EQ(r.points.size(), 25u);
  }
  {
    be::TrackingParams q = p;
    q.bidirectional = false;
    const auto r = trackOne(xField(), q);
    EXPECT_EQ(r.stopBackward, StopReason::SeedPoint);
    EXPECT_EQ(r.seedIndex, 0u);
    EXPECT_EQ(r.stopForward, StopReason::LeftVolume);
  }
  EXPECT_STREQ(be::stopReasonName(StopReason::Isotropic), "Isotropic");
  EXPECT_STREQ(be::stopReasonName(StopReason(200)), "Unknown");
}

TEST(TrackingStop, MultipleFiberVoxelsFollowTheIncomingDirection) {
  // Every voxel holds x (main) and y: starting along x, the fiber goes straight through; a
  // single-fibre label (ISMI 1) restricts the choice to the main peak.
  Field f = xField();
  for (size_t v = 0; v < f.grid.numVoxels(); ++v)
    f.setPeaks(v, { { 1, 0, 0 }, { 0, 1, 0 } });
  const auto r = trackOne(f, be::TrackingParams{});
  EXPECT_EQ(r.stopForward, StopReason::LeftVolume);
  EXPECT_NEAR(r.length, 39.5, 0.6);
  for (const auto& x : r.points)
    ASSERT_NEAR(x[1], 0.2, 1e-9);
  // Main peak by PeakValue: y larger, so a seed starts along y.
  std::vector<float> values(3 * f.grid.numVoxels(), 0.f);
  for (size_t v = 0; v < f.grid.numVoxels(); ++v) {
    values[3 * v] = 0.3f;
    values[3 * v + 1] = 0.6f;
  }
  be::PeakField pf = f.view();
  pf.peakValues = values.data();
  const be::Tracker t(pf, be::TrackingParams{});
  be::TrackingWorkspace ws;
  be::FiberResult r2;
  t.trackSeed({ 0.1, 0.2, 0.3 }, 0, ws, r2);
  EXPECT_NEAR(r2.length, 9.5, 0.6); // across the 10-voxel y extent
  for (const auto& x : r2.points)
    ASSERT_NEAR(x[0], 0.1, 1e-9);
}

// ---- bad input ----------------------------------------------------------------------------

TEST(TrackingBadInput, ReferenceLengthIsChecked) {
  const Field f = xField();
  for (double bad : { std::nan(""), 1e300, 400.0 }) {
    be::TrackingParams p;
    p.referenceLength = bad;
    const std::string e = errorOf([&] { be::Tracker t(f.view(), p); });
    EXPECT_NE(e.find("referenceLength"), std::string::npos) << bad << ": " << e;
  }
  be::TrackingParams p;
  p.referenceLength = 0.1; // shorter than a step: the last step is the reference
  EXPECT_NO_THROW(be::Tracker(f.view(), p));
}

TEST(TrackingBadInput, ClearMessages) {
  const Field f = xField();
  be::PeakField noPeaks = f.view();
  noPeaks.peaks = nullptr;
  EXPECT_NE(errorOf([&] { be::Tracker(noPeaks, be::TrackingParams{}); }).find("no peak direction array"), std::string::npos);
  auto paramError = [&](void (*mutate)(be::TrackingParams&)) {
    be::TrackingParams p;
    mutate(p);
    return errorOf([&] { be::Tracker(f.view(), p); });
  };
  EXPECT_NE(paramError([](be::TrackingParams& p) { p.stepSize = 0; }).find("stepSize must be a positive"), std::string::npos);
  EXPECT_NE(paramError([](be::TrackingParams& p) { p.stepSize = -0.5; }).find("stepSize"), std::string::npos);
  EXPECT_NE(paramError([](be::TrackingParams& p) { p.stepSize = std::nan(""); }).find("stepSize"), std::string::npos);
  EXPECT_NE(paramError([](be::TrackingParams& p) { p.maxLength = std::numeric_limits<double>::infinity(); }).find("maxLength"),
    std::string::npos);
  EXPECT_NE(paramError([](be::TrackingParams& p) { p.maxLength = 5; }).find("minLength"), std::string::npos);
  EXPECT_NE(paramError([](be::TrackingParams& p) { p.maxAngle = 0; }).find("maxAngle"), std::string::npos);
  EXPECT_NE(paramError([](be::TrackingParams& p) { p.stepSize = 1e-9; }).find("too many"), std::string::npos);
  EXPECT_NE(paramError([](be::TrackingParams& p) { p.integrator = be::TrackingParams::Integrator(9); }).find("integrator"),
    std::string::npos);
  be::PeakField badGrid = f.view();
  badGrid.grid.spacing[1] = 0;
  EXPECT_NE(errorOf([&] { be::Tracker(badGrid, be::TrackingParams{}); }).find("spacing[1]"), std::string::npos);
  badGrid = f.view();
  badGrid.grid.direction = { 1, 0, 0, 1, 0, 0, 0, 0, 1 };
  EXPECT_NE(errorOf([&] { be::Tracker(badGrid, be::TrackingParams{}); }).find("singular"), std::string::npos);
  EXPECT_NE(errorOf([&] { be::seedsInSphere(f.grid, { 0, 0, 0 }, -1, 1); }).find("radius"), std::string::npos);
  EXPECT_NE(errorOf([&] { be::seedsFromMask(f.grid, f.mask.data(), 0); }).find("seedsPerVoxel"), std::string::npos);
  EXPECT_NE(errorOf([&] { be::seedsFromMask(f.grid, nullptr, 1); }).find("null"), std::string::npos);
  EXPECT_NE(errorOf([&] { be::seedsInBox(f.grid, { 1, 0, 0 }, { 0, 1, 1 }, 1); }).find("boxMin[0]"), std::string::npos);
  EXPECT_NE(errorOf([&] { be::seedRangeForRank(10, 3, 3); }).find("out of range"), std::string::npos);
}

TEST(TrackingBadInput, SeedsOutsideTheVolumeGiveAWarningAndNoFibers) {
  const Field f = xField();
  const be::Tracker tracker(f.view(), be::TrackingParams{});
  const double nan = std::nan("");
  const std::vector<Vec3> seeds{ { 100, 0, 0 }, { 0, -50, 0 }, { nan, 0, 0 }, { 0, 0, 1e300 } };
  be::TrackingStats st;
  const be::Tractogram t = be::trackAll(tracker, seeds, 2, 0, &st);
  t.validate();
  EXPECT_EQ(t.numStreamlines(), 0u);
  EXPECT_EQ(st.seedsOutsideVolume, 4u);
  ASSERT_FALSE(st.warnings.empty());
  EXPECT_NE(st.warnings.back().find("4 of 4 seeds lie outside the volume"), std::string::npos);
  // The output still has its arrays, empty.
  EXPECT_EQ(array(t.pointData, "WMDistance").values.size(), 0u);
  EXPECT_EQ(array(t.cellData, "StopReason").components, 2);
  // No seeds at all: a warning too.
  be::trackAll(tracker, {}, 2, 0, &st);
  EXPECT_NE(st.warnings.back().find("no seed"), std::string::npos);
}

TEST(TrackingBadInput, NaNDirectionsNeitherCrashNorPoison) {
  const be::PhantomData d = be::makePhantom(crossing(60));
  Field f = truthField(d);
  std::mt19937_64 rng(4);
  for (size_t v = 0; v < d.numVoxels(); ++v)
    if (rng() % 5 == 0)
      for (int c = 0; c < 3; ++c)
        f.peaks[9 * v + size_t(c)] = std::nanf("");
  f.gfa[0] = std::nanf("");
  be::TrackingStats st;
  const be::Tracker tracker(f.view(), be::TrackingParams{});
  std::vector<uint8_t> wm(d.numVoxels());
  for (size_t v = 0; v < d.numVoxels(); ++v)
    wm[v] = d.fiberCount[v] > 0;
  const be::Tractogram t = be::trackAll(tracker, be::seedsFromMask(f.grid, wm.data(), 1, 1), 2, 0, &st);
  t.validate();
  EXPECT_GT(t.numStreamlines(), 100u);
  for (float x : t.points)
    ASSERT_TRUE(std::isfinite(x));
  for (const auto& a : t.pointData)
    for (float x : a.values)
      ASSERT_TRUE(std::isfinite(x)) << a.name;
  ASSERT_FALSE(st.warnings.empty());
  EXPECT_NE(st.warnings.front().find("NaN"), std::string::npos);

  // All NaN: nothing to track, a warning, no fibers.
  std::fill(f.peaks.begin(), f.peaks.end(), std::nanf(""));
  const be::Tracker none(f.view(), be::TrackingParams{});
  const be::Tractogram t2 = be::trackAll(none, be::seedsFromMask(f.grid, wm.data(), 1, 1), 2, 0, &st);
  EXPECT_EQ(t2.numStreamlines(), 0u);
  bool warned = false;
  for (const auto& w : st.warnings)
    warned = warned || w.find("no voxel has a usable peak") != std::string::npos;
  EXPECT_TRUE(warned);
}

TEST(TrackingBadInput, LengthCapStopsEndlessFibers) {
  // A circular field (closed loops, everything "white matter"): without the cap the fiber
  // would circle for ever.
  be::VoxelGrid g = cube(41, 1.0);
  g.dims[2] = 3;
  g.origin[2] = -1;
  Field f;
  f.grid = g;
  f.resize(g.numVoxels());
  for (int k = 0; k < g.dims[2]; ++k)
    for (int j = 0; j < g.dims[1]; ++j)
      for (int i = 0; i < g.dims[0]; ++i) {
        const Vec3 w = g.indexToWorld({ double(i), double(j), double(k) });
        const double r = std::hypot(w[0], w[1]);
        if (r > 0.5)
          f.setPeaks(g.linearIndex(i, j, k), { { -w[1] / r, w[0] / r, 0 } });
      }
  be::TrackingParams p;
  p.maxLength = 500;
  p.integrator = be::TrackingParams::RK4;
  const be::Tracker tracker(f.view(), p);
  be::TrackingStats st;
  const auto t = be::trackAll(tracker, { { 12, 0, 0 }, { 0, -8, 0 } }, 1, 0, &st);
  ASSERT_EQ(t.numStreamlines(), 2u);
  const auto& length = array(t.cellData, "Length").values;
  const auto& stop = array(t.cellData, "StopReason").values;
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_LE(length[i], 500.0f);
    EXPECT_GE(length[i], 500.0f - 0.5f);
    EXPECT_EQ(stop[2 * i], float(StopReason::MaxLength));
    EXPECT_EQ(stop[2 * i + 1], float(StopReason::MaxLength));
  }
  // The loop stays on its circle (RK4 on the exact circular field).
  for (size_t q = size_t(t.offsets[0]); q < size_t(t.offsets[1]); ++q)
    ASSERT_NEAR(std::hypot(t.points[3 * q], t.points[3 * q + 1]), 12.0, 0.3);
}

TEST(TrackingBadInput, MinLengthDropsShortFibers) {
  Field f = xField();
  beyond(f, [&](size_t v) { f.gfa[v] = 0.0f; });
  be::TrackingParams p;
  p.minLength = 30; // from x=0.1 the fiber reaches ~ -20 .. 5.4: 25 mm
  const be::Tracker tracker(f.view(), p);
  be::TrackingStats st;
  const auto t = be::trackAll(tracker, { { 0.1, 0, 0 }, { -10, 0, 0 } }, 1, 0, &st);
  EXPECT_EQ(t.numStreamlines(), 0u);
  EXPECT_EQ(st.tooShort, 2u);
}

// ---- speed --------------------------------------------------------------------------------

TEST(TrackingTiming, ThousandFibers) {
  const be::PhantomData d = be::makePhantom(crossing(60));
  const Field f = truthField(d, 5.0, 3);
  std::vector<uint8_t> wm(d.numVoxels());
  for (size_t v = 0; v < d.numVoxels(); ++v)
    wm[v] = d.fiberCount[v] > 0;
  auto seeds = be::seedsFromMask(f.grid, wm.data(), 1, 1);
  ASSERT_GE(seeds.size(), 1000u);
  seeds.resize(1000);
  for (auto integrator : { be::TrackingParams::RK2, be::TrackingParams::RK4 }) {
    be::TrackingParams p;
    p.integrator = integrator;
    const auto t0 = std::chrono::steady_clock::now();
    const be::Tracker tracker(f.view(), p);
    const auto t1 = std::chrono::steady_clock::now();
    for (int threads : { 1, 0 }) {
      const auto a = std::chrono::steady_clock::now();
      be::TrackingStats st;
      const auto t = be::trackAll(tracker, seeds, threads, 0, &st);
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
      std::printf("  %s, %s thread(s): %zu seeds -> %zu fibers, %zu points in %.1f ms: %.0f seeds/s "
                  "(Tracker setup %.1f ms, %d^3-ish volume)\n",
        integrator == be::TrackingParams::RK2 ? "RK2" : "RK4", threads == 1 ? "1" : "all", seeds.size(), st.fibers,
        t.numPoints(), s * 1e3, double(seeds.size()) / s, std::chrono::duration<double>(t1 - t0).count() * 1e3,
        d.dimensions[0]);
      EXPECT_GT(st.fibers, 900u);
    }
  }
  // Setup (the distance transform) on a brain-sized grid.
  be::VoxelGrid g = cube(128, 1.5);
  g.dims[2] = 90;
  Field big = cylinderField(g, normalized({ 1, 1, 0 }), 30);
  const auto a = std::chrono::steady_clock::now();
  const be::Tracker tracker(big.view(), be::TrackingParams{});
  std::printf("  Tracker setup on 128x128x90: %.0f ms\n",
    std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count() * 1e3);
}

// ---- against MRtrix3 tckgen SD_STREAM -----------------------------------------------------
//
// Same data for both: the phantom's DWI signal -> response from the true single-fibre voxels
// (amp2response) -> CSD FOD (dwi2fod csd). SD_STREAM tracks the FOD; this tracker tracks the
// FOD's peaks (sh2peaks). Both stop at the true white-matter mask and use the same step,
// angle and lengths; seeds fill the same sphere in one bundle. Skipped without MRtrix3.

namespace {

bool haveMRtrix() {
  return std::system("command -v tckgen && command -v dwi2fod && command -v sh2peaks && command -v amp2response && "
                     "command -v mrconvert >/dev/null 2>&1") == 0;
}

int run(const std::string& cmd) {
  const int rc = std::system((cmd + " -quiet -force -nthreads 2 >/dev/null 2>&1").c_str());
  EXPECT_EQ(rc, 0) << cmd;
  return rc;
}

/// Writes a Float32LE .mif; data in the phantom's order (x fastest), or voxel-major (the 4th
/// axis fastest) for 4-D images.
void writeMif(const std::string& path, const be::PhantomData& d, int volumes, const float* data,
  const std::vector<std::string>& extra = {}) {
  std::string h = "mrtrix image\ndim: " + std::to_string(d.dimensions[0]) + "," + std::to_string(d.dimensions[1]) + "," +
    std::to_string(d.dimensions[2]) + (volumes > 1 ? "," + std::to_string(volumes) : std::string()) + "\n";
  char buf[256];
  std::snprintf(buf, sizeof(buf), "vox: %g,%g,%g%s\n", d.voxelSize, d.voxelSize, d.voxelSize, volumes > 1 ? ",1" : "");
  h += buf;
  h += volumes > 1 ? "layout: +1,+2,+3,+0\n" : "layout: +0,+1,+2\n";
  h += "datatype: Float32LE\n";
  for (int r = 0; r < 3; ++r) {
    std::snprintf(buf, sizeof(buf), "transform: %d,%d,%d,%.17g\n", r == 0, r == 1, r == 2, d.origin[size_t(r)]);
    h += buf;
  }
  for (const auto& e : extra)
    h += e + "\n";
  const size_t offset = ((h.size() + 64) / 16 + 1) * 16;
  h += "file: . " + std::to_string(offset) + "\nEND\n";
  h.resize(offset, '\0');
  FILE* f = std::fopen(path.c_str(), "wb");
  ASSERT_TRUE(f) << path;
  std::fwrite(h.data(), 1, h.size(), f);
  std::fwrite(data, sizeof(float), d.numVoxels() * size_t(volumes), f);
  std::fclose(f);
}

/// Reads a Float32LE .mif written by mrconvert -strides 2,3,4,1 (voxel-major).
std::vector<float> readMif(const std::string& path, size_t expectValues) {
  FILE* f = std::fopen(path.c_str(), "rb");
  EXPECT_TRUE(f) << path;
  if (!f)
    return {};
  std::string header;
  char line[4096];
  size_t offset = 0;
  while (std::fgets(line, sizeof(line), f)) {
    const std::string s(line);
    header += s;
    if (s.rfind("file: . ", 0) == 0)
      offset = std::stoul(s.substr(8));
    if (s.rfind("END", 0) == 0)
      break;
  }
  EXPECT_NE(header.find("datatype: Float32LE"), std::string::npos) << header;
  EXPECT_NE(header.find("layout: +1,+2,+3,+0"), std::string::npos) << header;
  std::vector<float> v(expectValues);
  std::fseek(f, long(offset), SEEK_SET);
  EXPECT_EQ(std::fread(v.data(), sizeof(float), v.size(), f), v.size());
  std::fclose(f);
  return v;
}

/// Both ends within a voxel of the volume's faces.
double geometricTraversal(const be::PhantomData& d, const be::Tractogram& t) {
  const double h = d.voxelSize;
  auto nearFace = [&](size_t p) {
    for (int a = 0; a < 3; ++a) {
      const double half = h * d.dimensions[size_t(a)] / 2.0; // volume edge: centres +- half a voxel
      if (std::abs(t.points[3 * p + size_t(a)]) >= half - h)
        return true;
    }
    return false;
  };
  size_t n = 0;
  for (size_t f = 0; f < t.numStreamlines(); ++f)
    n += nearFace(size_t(t.offsets[f])) && nearFace(size_t(t.offsets[f + 1] - 1));
  return t.numStreamlines() ? double(n) / double(t.numStreamlines()) : 0.0;
}

void addTangents(be::Tractogram& t) {
  be::NamedArray tg{ "Tangent", 3, std::vector<float>(t.points.size()) };
  for (size_t f = 0; f < t.numStreamlines(); ++f) {
    const size_t a = size_t(t.offsets[f]), b = size_t(t.offsets[f + 1]);
    for (size_t p = a; p < b; ++p) {
      const size_t i = p > a ? p - 1 : p, j = p + 1 < b ? p + 1 : p;
      const Vec3 u = normalized({ double(t.points[3 * j]) - t.points[3 * i], double(t.points[3 * j + 1]) - t.points[3 * i + 1],
        double(t.points[3 * j + 2]) - t.points[3 * i + 2] });
      for (int c = 0; c < 3; ++c)
        tg.values[3 * p + size_t(c)] = float(u[size_t(c)]);
    }
  }
  t.pointData.push_back(std::move(tg));
  t.cellData.push_back({ "StopReason", 2, std::vector<float>(2 * t.numStreamlines(), -1.f) });
}

/// The phantom's DWI as a .mif with its gradient scheme (dw_scheme lines), for MRtrix.
void writeDwiMif(const std::string& path, const be::PhantomData& d) {
  std::vector<std::string> scheme;
  char buf[160];
  for (int t = 0; t < d.numVolumes; ++t) {
    std::snprintf(buf, sizeof(buf), "dw_scheme: %.9g,%.9g,%.9g,%g", d.directions[size_t(t)][0], d.directions[size_t(t)][1],
      d.directions[size_t(t)][2], d.bvalues[size_t(t)]);
    scheme.push_back(buf);
  }
  writeMif(path, d, d.numVolumes, d.signal.data(), scheme);
}

/// Our tracker and tckgen SD_STREAM on dir/fod.mif from the same 6 mm seed sphere in bundle 0
/// (x = -24 mm), same step, angle, lengths and white-matter mask (dir/wm.mif); SD_STREAM gets
/// 2000 seeds. Both scored against the phantom.
struct SdStreamComparison {
  be::VoxelGrid grid;
  std::vector<Vec3> seeds; ///< ours
  be::Tractogram ours, sd;
  Metrics mo, ms;
  double to = 0, ts = 0; ///< share of streamlines with both ends at the volume's faces
};

/// False (and a test failure from run()) when tckgen failed.
bool compareWithSdStream(const be::PhantomData& d, const be::Tracker& tracker, const std::filesystem::path& dir,
  SdStreamComparison& out) {
  auto P = [&](const char* name) { return (dir / name).string(); };
  out.grid = phantomGrid(d);
  const be::VoxelGrid& g = out.grid;
  const Vec3 c{ -24, 0, 0 };
  out.seeds = be::seedsInSphere(g, c, 6, 4, 1);
  out.ours = be::trackAll(tracker, out.seeds, 2);
  char buf[160];
  std::snprintf(buf, sizeof(buf), "%g,%g,%g,6", c[0], c[1], c[2]);
  if (run("tckgen " + P("fod.mif") + " " + P("sd.tck") + " -algorithm SD_STREAM -seed_sphere " + buf +
        " -seeds 2000 -select 0 -step 0.5 -angle 45 -minlength 10 -maxlength 300 -cutoff 0.1 -mask " + P("wm.mif")))
    return false;
  out.sd = be::readTractogram(P("sd.tck"));
  addTangents(out.sd);
  out.mo = score(d, g, out.ours, 0, { 1, 0, 0 });
  out.ms = score(d, g, out.sd, 0, { 1, 0, 0 });
  out.to = geometricTraversal(d, out.ours);
  out.ts = geometricTraversal(d, out.sd);
  return true;
}

} // namespace

TEST(TrackingMRtrix, TraversalShareAtLeastSdStream) {
  if (!haveMRtrix())
    GTEST_SKIP() << "MRtrix3 (tckgen, dwi2fod, sh2peaks, amp2response, mrconvert) not on PATH";
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(BE_TEST_TMP_DIR) / "tracking_mrtrix";
  fs::create_directories(dir);
  auto P = [&](const char* name) { return (dir / name).string(); };
  for (double snr : { 0.0, 25.0 }) {
    for (double angle : { 90.0, 60.0, 45.0 }) {
      be::PhantomParams pp = crossing(angle);
      pp.numDirections = 60;
      pp.snr = snr;
      const be::PhantomData d = be::makePhantom(pp);
      const size_t nv = d.numVoxels();
      writeDwiMif(P("dwi.mif"), d);
      std::vector<float> sf(nv), wm(nv), dirs(3 * nv, 0.f);
      for (size_t v = 0; v < nv; ++v) {
        sf[v] = d.fiberCount[v] == 1;
        wm[v] = d.fiberCount[v] > 0;
        for (int b = 0; b < 3 && d.fiberCount[v] == 1; ++b)
          if (d.trueDirections[9 * v + size_t(3 * b)] != 0 || d.trueDirections[9 * v + size_t(3 * b + 1)] != 0)
            for (int c = 0; c < 3; ++c)
              dirs[3 * v + size_t(c)] = d.trueDirections[9 * v + size_t(3 * b + c)];
      }
      writeMif(P("sf.mif"), d, 1, sf.data());
      writeMif(P("wm.mif"), d, 1, wm.data());
      writeMif(P("dirs.mif"), d, 3, dirs.data());
      if (run("amp2response " + P("dwi.mif") + " " + P("sf.mif") + " " + P("dirs.mif") + " " + P("resp.txt") + " -shells 3000") ||
        run("dwi2fod csd " + P("dwi.mif") + " " + P("resp.txt") + " " + P("fod.mif") + " -shells 3000 -mask " + P("wm.mif")) ||
        run("sh2peaks " + P("fod.mif") + " " + P("peaks0.mif") + " -num 3 -mask " + P("wm.mif")) ||
        run("mrconvert " + P("peaks0.mif") + " " + P("peaks.mif") + " -strides 2,3,4,1 -datatype float32le"))
        return;
      const std::vector<float> raw = readMif(P("peaks.mif"), 9 * nv);

      // The peak field: unit directions by decreasing amplitude; peaks under 25% of the main
      // one dropped (spurious CSD lobes); ISMI from the count; the anisotropy stop and the
      // mask are the truth white matter, as SD_STREAM's -mask.
      Field f;
      f.grid = phantomGrid(d);
      f.resize(nv);
      f.values.assign(3 * nv, 0.f);
      double errSum = 0;
      size_t errN = 0;
      for (size_t v = 0; v < nv; ++v) {
        std::vector<std::pair<double, Vec3>> pk;
        for (int q = 0; q < 3; ++q) {
          const Vec3 u{ raw[9 * v + size_t(3 * q)], raw[9 * v + size_t(3 * q + 1)], raw[9 * v + size_t(3 * q + 2)] };
          const double a = norm(u);
          if (std::isfinite(a) && a > 0)
            pk.push_back({ a, normalized(u) });
        }
        std::sort(pk.begin(), pk.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
        std::vector<Vec3> use;
        for (const auto& x : pk)
          if (x.first >= 0.25 * pk[0].first)
            use.push_back(x.second);
        if (!wm[v])
          use.clear();
        f.setPeaks(v, use);
        for (size_t q = 0; q < use.size(); ++q)
          f.values[3 * v + q] = float(pk[q].first);
        // Peak accuracy in single-fibre voxels, for context.
        if (d.fiberCount[v] == 1 && !use.empty()) {
          errSum += axialAngleDeg(use[0], { dirs[3 * v], dirs[3 * v + 1], dirs[3 * v + 2] });
          ++errN;
        }
      }
      be::PeakField pf = f.view();
      pf.peakValues = f.values.data();
      be::TrackingParams tp;
      const be::Tracker tracker(pf, tp);
      SdStreamComparison cmp;
      if (!compareWithSdStream(d, tracker, dir, cmp))
        return;
      const be::Tractogram &ours = cmp.ours, &sd = cmp.sd;
      const size_t nSeeds = cmp.seeds.size();
      const Metrics &mo = cmp.mo, &ms = cmp.ms;
      const double to = cmp.to, ts = cmp.ts;
      std::printf("SNR %g, crossing %.0f deg: FOD main-peak error in single-fibre voxels %.2f deg\n", snr, angle,
        errSum / double(errN));
      print("be::Tracker on sh2peaks", mo);
      print("tckgen SD_STREAM on the FOD", ms);
      // SD_STREAM starts from a random direction and often locks on a small spurious lobe
      // (amplitude above the 0.1 cutoff): many seeds give no or sub-minLength streamlines.
      // The comparison below is per output streamline, the stricter one for us.
      std::printf("  traversal (both ends at the volume faces) per output streamline: ours %.4f, SD_STREAM %.4f; per "
                  "seed: ours %.4f (%zu seeds), SD_STREAM %.4f (2000 seeds)\n",
        to, ts, to * double(ours.numStreamlines()) / double(nSeeds), nSeeds, ts * double(sd.numStreamlines()) / 2000.0);
      EXPECT_GE(to, ts - 0.01) << "SNR " << snr << ", " << angle << " deg";
      EXPECT_LE(mo.jumpRate(), 0.01);
      EXPECT_GE(mo.inDilatedShare(), 0.99);
    }
  }
}

// The HARDI model with CSD (response estimated, peaks refined) feeding this tracker, against
// MRtrix's own pipeline on the same DWI: dwi2response fa -> dwi2fod csd -> tckgen SD_STREAM.
// 45-degree crossing at SNR 25, same seed sphere, step, angle, lengths and white-matter mask.
TEST(TrackingMRtrix, CSDModelAt45DegreesAgainstSdStream) {
  if (!haveMRtrix() || std::system("command -v dwi2response >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "MRtrix3 (dwi2response, dwi2fod, tckgen) not on PATH";
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(BE_TEST_TMP_DIR) / "tracking_csd_mrtrix";
  fs::create_directories(dir);
  auto P = [&](const char* name) { return (dir / name).string(); };
  be::PhantomParams pp = crossing(45);
  pp.numDirections = 60;
  pp.snr = 25;
  const be::PhantomData d = be::makePhantom(pp);
  const size_t nv = d.numVoxels(), nt = size_t(d.numVolumes);
  writeDwiMif(P("dwi.mif"), d);
  std::vector<float> wm(nv), ones(nv, 1.f);
  for (size_t v = 0; v < nv; ++v)
    wm[v] = d.fiberCount[v] > 0;
  writeMif(P("wm.mif"), d, 1, wm.data());
  writeMif(P("all.mif"), d, 1, ones.data());
  if (run("dwi2response fa " + P("dwi.mif") + " " + P("resp.txt") + " -mask " + P("all.mif") + " -lmax 8 -scratch " +
        dir.string()) ||
    run("dwi2fod csd " + P("dwi.mif") + " " + P("resp.txt") + " " + P("fod.mif") + " -lmax 8 -mask " + P("wm.mif")))
    return;

  be::HARDIModelParams mp;
  mp.shOrder = 8;
  const be::HARDIModel shell(mp, d.bvalues, d.directions);
  mp.csd = true;
  mp.csdResponse = be::estimateResponse(shell, d.signal.data(), nv, nullptr, {}).coefficients;
  const be::HARDIModel model(mp, d.bvalues, d.directions);
  be::HARDIModel::Workspace ws(model);
  be::VoxelResult r;
  Field f;
  f.grid = phantomGrid(d);
  f.resize(nv);
  f.values.assign(3 * nv, 0.f);
  for (size_t v = 0; v < nv; ++v) {
    if (!wm[v])
      continue; // the same white-matter mask SD_STREAM gets
    model.fitVoxel(d.signal.data() + v * nt, ws, r);
    std::copy(r.peaks.begin(), r.peaks.end(), f.peaks.begin() + std::ptrdiff_t(9 * v));
    std::copy(r.peakValues.begin(), r.peakValues.end(), f.values.begin() + std::ptrdiff_t(3 * v));
    f.count[v] = r.peakCount;
    f.gfa[v] = r.gfa;
    f.ismi[v] = r.ismi;
  }
  be::PeakField pf = f.view();
  pf.peakValues = f.values.data();
  const be::Tracker tracker(pf, be::TrackingParams{});
  SdStreamComparison cmp;
  if (!compareWithSdStream(d, tracker, dir, cmp))
    return;
  const be::VoxelGrid& g = cmp.grid;
  const std::vector<Vec3>& seeds = cmp.seeds;
  const be::Tractogram &ours = cmp.ours, &sd = cmp.sd;
  const Metrics &mo = cmp.mo, &ms = cmp.ms;
  const double to = cmp.to, ts = cmp.ts;
  std::printf("45-degree crossing, SNR 25, CSD on both sides:\n");
  print("be::Tracker on HARDIModel CSD peaks", mo);
  print("tckgen SD_STREAM on dwi2fod csd", ms);
  std::printf("  jumps into the other bundle: ours %zu of %zu (%.4f), SD_STREAM %zu of %zu (%.4f)\n", mo.jumped, mo.fibers,
    mo.jumpRate(), ms.jumped, ms.fibers, ms.jumpRate());
  std::printf("  traversal (both ends at the volume faces) per streamline: ours %.4f, SD_STREAM %.4f\n", to, ts);
  if (ms.jumped > 0)
    EXPECT_LT(mo.jumpRate(), ms.jumpRate());
  else
    EXPECT_EQ(mo.jumped, 0u);
  EXPECT_GE(to, ts - 0.01);
  // Per seed as well (SD_STREAM's seed count is fixed, its output count random).
  const double perSeedOurs = to * double(ours.numStreamlines()) / double(seeds.size());
  const double perSeedSd = ts * double(sd.numStreamlines()) / 2000.0;
  std::printf("  traversal per seed: ours %.4f (%zu seeds), SD_STREAM %.4f (2000 seeds)\n", perSeedOurs, seeds.size(),
    perSeedSd);
  EXPECT_GE(perSeedOurs, perSeedSd);

  // For context, not checked: the default CSA model on the same data and seeds.
  const be::HARDIModel csa(be::HARDIModelParams{}, d.bvalues, d.directions);
  be::HARDIModel::Workspace wsc(csa);
  for (size_t v = 0; v < nv; ++v) {
    if (!wm[v])
      continue;
    csa.fitVoxel(d.signal.data() + v * nt, wsc, r);
    std::copy(r.peaks.begin(), r.peaks.end(), f.peaks.begin() + std::ptrdiff_t(9 * v));
    std::copy(r.peakValues.begin(), r.peakValues.end(), f.values.begin() + std::ptrdiff_t(3 * v));
    f.count[v] = r.peakCount;
    f.gfa[v] = r.gfa;
    f.ismi[v] = r.ismi;
  }
  be::PeakField pfc = f.view();
  pfc.peakValues = f.values.data();
  const be::Tractogram withCsa = be::trackAll(be::Tracker(pfc, be::TrackingParams{}), seeds, 2);
  print("be::Tracker on HARDIModel CSA peaks", score(d, g, withCsa, 0, { 1, 0, 0 }));
}
