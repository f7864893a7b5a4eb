// Multi-tensor phantom: signal model, geometry and ground truth, noise statistics,
// reproducibility, parameter validation, speed; plus the raw export the DIPY check reads.
#include "be/GradientTable.h"
#include "be/Phantom.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

using V3 = std::array<double, 3>;
using be::PhantomConfiguration;
const double kPi = 3.14159265358979323846;

size_t index(const be::PhantomData& d, int i, int j, int k) {
  return size_t(i) + size_t(d.dimensions[0]) * (size_t(j) + size_t(d.dimensions[1]) * size_t(k));
}

V3 trueDir(const be::PhantomData& d, size_t v, int b) {
  const float* t = &d.trueDirections[v * 9 + size_t(3 * b)];
  return { t[0], t[1], t[2] };
}

double dot(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double norm(const V3& a) { return std::sqrt(dot(a, a)); }
double axialAngleDeg(const V3& a, const V3& b) {
  return std::acos(std::min(1.0, std::abs(dot(a, b)) / (norm(a) * norm(b)))) * 180 / kPi;
}

V3 position(const be::PhantomData& d, int i, int j, int k) {
  return { d.origin[0] + d.voxelSize * i, d.origin[1] + d.voxelSize * j, d.origin[2] + d.voxelSize * k };
}

be::PhantomParams noiseFree(PhantomConfiguration c = PhantomConfiguration::Crossing) {
  be::PhantomParams p;
  p.configuration = c;
  p.snr = 0;
  return p;
}

uint64_t fnv1a(const void* data, size_t n) {
  uint64_t h = 1469598103934665603ull;
  const auto* b = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < n; ++i)
    h = (h ^ b[i]) * 1099511628211ull;
  return h;
}

void expectInvalid(void (*mutate)(be::PhantomParams&), const std::string& name) {
  be::PhantomParams p;
  p.dimensions = { 8, 8, 4 };
  mutate(p);
  try {
    be::makePhantom(p);
    ADD_FAILURE() << "no invalid_argument for " << name;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
  }
}

} // namespace

// ---- signal model ---------------------------------------------------------------------------

TEST(Phantom, SignalFormulaMatchesHandComputedValues) {
  const V3 ev{ 1.7e-3, 0.3e-3, 0.3e-3 };
  const V3 x{ 1, 0, 0 }, y{ 0, 1, 0 }, z{ 0, 0, 1 };
  auto rel = [](double got, double want) { return std::abs(got - want) / want; };
  // Along the fibre: exp(-b l1); across: exp(-b l2).
  EXPECT_LT(rel(be::multiTensorSignal(100, 1000, x, { x }, { 1.0 }, ev, 0, 0), 100 * std::exp(-1.7)), 1e-14);
  EXPECT_LT(rel(be::multiTensorSignal(100, 1000, y, { x }, { 1.0 }, ev, 0, 0), 100 * std::exp(-0.3)), 1e-14);
  // Oblique: g^T D g = 1.7e-3*0.36 + 0.3e-3*0.64 = 0.804e-3.
  EXPECT_LT(rel(be::multiTensorSignal(100, 1000, { 0.6, 0.8, 0 }, { x }, { 1.0 }, ev, 0, 0), 100 * std::exp(-0.804)), 1e-14);
  // Axes are normalised, so a scaled axis is the same fibre.
  EXPECT_LT(rel(be::multiTensorSignal(100, 1000, { 0.6, 0.8, 0 }, { { 3, 0, 0 } }, { 1.0 }, ev, 0, 0), 100 * std::exp(-0.804)), 1e-14);
  // Two fibres sharing the voxel.
  EXPECT_LT(rel(be::multiTensorSignal(100, 1000, x, { x, y }, { 0.5, 0.5 }, ev, 0, 0),
              50 * (std::exp(-1.7) + std::exp(-0.3))), 1e-14);
  // Isotropic part only, and mixed.
  EXPECT_LT(rel(be::multiTensorSignal(100, 3000, z, {}, {}, ev, 1.0, 0.8e-3), 100 * std::exp(-2.4)), 1e-14);
  EXPECT_LT(rel(be::multiTensorSignal(80, 2000, z, { z }, { 0.7 }, ev, 0.3, 3e-3),
              80 * (0.7 * std::exp(-3.4) + 0.3 * std::exp(-6.0))), 1e-14);
  // b = 0: exactly S0 whatever the model.
  EXPECT_EQ(be::multiTensorSignal(100, 0, { 0, 0, 0 }, { x, y }, { 0.5, 0.5 }, ev, 0, 0), 100.0);
  // Unequal perpendicular eigenvalues: for e = z, DIPY's frame (minimal rotation of x onto z)
  // puts l2 along y and l3 along x.
  const V3 ev3{ 1.7e-3, 0.5e-3, 0.2e-3 };
  EXPECT_LT(rel(be::multiTensorSignal(1, 1000, y, { z }, { 1.0 }, ev3, 0, 0), std::exp(-0.5)), 1e-14);
  EXPECT_LT(rel(be::multiTensorSignal(1, 1000, x, { z }, { 1.0 }, ev3, 0, 0), std::exp(-0.2)), 1e-14);
  EXPECT_LT(rel(be::multiTensorSignal(1, 1000, z, { z }, { 1.0 }, ev3, 0, 0), std::exp(-1.7)), 1e-14);
  EXPECT_THROW(be::multiTensorSignal(1, 1000, z, { z }, { 0.5, 0.5 }, ev, 0, 0), std::invalid_argument);
  EXPECT_THROW(be::multiTensorSignal(1, 1000, z, { { 0, 0, 0 } }, { 1.0 }, ev, 0, 0), std::invalid_argument);
}

TEST(Phantom, SignalExpIsAccurateOverTheUsefulRange) {
  // The model uses its own exp (for bitwise reproducibility); check it against libm over
  // attenuations from 1 to 1e-300.
  const V3 ev{ 1e-3, 1e-3, 1e-3 };
  for (double bd = 0; bd < 690; bd = bd * 1.07 + 0.013) {
    const double got = be::multiTensorSignal(1, bd * 1000, { 0, 0, 1 }, { { 0, 0, 1 } }, { 1.0 }, ev, 0, 0);
    // Same argument as the model forms (-b * l1 * 1), so only exp itself is compared.
    const double want = std::exp(-(bd * 1000) * 1e-3);
    EXPECT_LE(std::abs(got - want), 4e-16 * want) << "b*D = " << bd;
  }
}

// ---- geometry and ground truth -------------------------------------------------------------

TEST(Phantom, CrossingMasksAndGroundTruth) {
  const auto d = be::makePhantom(noiseFree());
  ASSERT_EQ(d.numBundles, 2);
  EXPECT_EQ(d.numVolumes, 61);
  EXPECT_EQ(d.signal.size(), d.numVoxels() * 61);
  // Centred on the world origin.
  EXPECT_DOUBLE_EQ(d.origin[0], -39.0);
  EXPECT_DOUBLE_EQ(d.origin[2], -19.0);
  // The eight voxels around the centre are in both bundles and share them equally.
  for (int i : { 19, 20 })
    for (int j : { 19, 20 })
      for (int k : { 9, 10 }) {
        const size_t v = index(d, i, j, k);
        EXPECT_EQ(d.bundleMask[v], 3);
        EXPECT_EQ(d.fiberCount[v], 2);
        EXPECT_EQ(d.fractions[v * 3], 0.5f);
        EXPECT_EQ(d.fractions[v * 3 + 1], 0.5f);
        EXPECT_EQ(d.fractions[v * 3 + 2], 0.0f);
      }
  // Far corners are in neither: pure background.
  for (int i : { 0, 39 })
    for (int j : { 0, 39 })
      for (int k : { 0, 19 }) {
        const size_t v = index(d, i, j, k);
        EXPECT_EQ(d.bundleMask[v], 0);
        EXPECT_EQ(d.fiberCount[v], 0);
        for (int c = 0; c < 9; ++c)
          EXPECT_EQ(d.trueDirections[v * 9 + size_t(c)], 0.0f);
      }
  // Bundles run the whole extent: the ends of the x axis are in bundle 0 only.
  EXPECT_EQ(d.bundleMask[index(d, 0, 19, 9)], 1);
  EXPECT_EQ(d.bundleMask[index(d, 39, 20, 10)], 1);
  EXPECT_EQ(d.bundleMask[index(d, 19, 0, 9)], 2);
  // Membership is "distance to the centreline <= radius" everywhere.
  size_t in0 = 0;
  for (int k = 0; k < 20; ++k)
    for (int j = 0; j < 40; ++j)
      for (int i = 0; i < 40; ++i) {
        const V3 p = position(d, i, j, k);
        const size_t v = index(d, i, j, k);
        const double d0 = std::hypot(p[1], p[2]), d1 = std::hypot(p[0], p[2]);
        EXPECT_EQ((d.bundleMask[v] & 1) != 0, d0 <= 10.0) << i << " " << j << " " << k;
        EXPECT_EQ((d.bundleMask[v] & 2) != 0, d1 <= 10.0) << i << " " << j << " " << k;
        EXPECT_EQ(d.fiberCount[v], ((d.bundleMask[v] & 1) ? 1 : 0) + ((d.bundleMask[v] & 2) ? 1 : 0));
        in0 += d.bundleMask[v] & 1;
      }
  // ~ pi r^2 L / voxel volume.
  EXPECT_NEAR(double(in0), kPi * 100 * 80 / 8, 0.1 * kPi * 100 * 80 / 8);
}

TEST(Phantom, CrossingDirectionsAreUnitAndAtTheConfiguredAngle) {
  for (double angle : { 90.0, 60.0, 45.0, 30.0 }) {
    auto p = noiseFree();
    p.crossingAngle = angle;
    const auto d = be::makePhantom(p);
    size_t crossing = 0;
    for (size_t v = 0; v < d.numVoxels(); ++v) {
      if (d.bundleMask[v] != 3)
        continue;
      ++crossing;
      const V3 a = trueDir(d, v, 0), b = trueDir(d, v, 1);
      EXPECT_NEAR(norm(a), 1.0, 1e-6);
      EXPECT_NEAR(norm(b), 1.0, 1e-6);
      EXPECT_NEAR(axialAngleDeg(a, b), angle, 1e-4);
      EXPECT_NEAR(a[0], 1.0, 1e-7);
      EXPECT_NEAR(b[2], 0.0, 1e-7); // in the axial plane
    }
    EXPECT_GT(crossing, 100u) << angle;
  }
}

TEST(Phantom, NoiseFreeCrossingSignal) {
  const auto p = noiseFree();
  const auto d = be::makePhantom(p);
  const double l1 = p.fiberEigenvalues[0], l2 = p.fiberEigenvalues[1], b = p.bValue;
  // Centre voxel, 90 degree crossing: S = S0/2 (exp(-b(l2 + (l1-l2) gx^2)) + same with gy).
  const size_t v = index(d, 20, 20, 10);
  for (int t = 0; t < d.numVolumes; ++t) {
    const float s = d.signal[v * size_t(d.numVolumes) + size_t(t)];
    if (d.bvalues[size_t(t)] == 0) {
      EXPECT_EQ(s, 100.0f);
      continue;
    }
    const V3& g = d.directions[size_t(t)];
    const double want = 50 * (std::exp(-b * (l2 + (l1 - l2) * g[0] * g[0])) + std::exp(-b * (l2 + (l1 - l2) * g[1] * g[1])));
    EXPECT_NEAR(s, want, 1e-6 * want) << t;
    // ... and the shared model gives the same numbers.
    EXPECT_EQ(s, float(be::multiTensorSignal(100, b, g, { { 1, 0, 0 }, { 0, 1, 0 } }, { 0.5, 0.5 },
                   p.fiberEigenvalues, 0, 0)));
  }
  // Background: isotropic, the same in every direction.
  const size_t bg = index(d, 0, 0, 0);
  for (int t = p.numB0; t < d.numVolumes; ++t)
    EXPECT_NEAR(d.signal[bg * 61 + size_t(t)], 100 * std::exp(-b * p.backgroundDiffusivity), 1e-5);
  // The layout is symmetric under x -> -x and z -> -z (both bundles are symmetric and their
  // axes unchanged), so mirrored voxels have bit-identical signals.
  const size_t nt = size_t(d.numVolumes);
  for (int k = 0; k < 20; k += 3)
    for (int j = 0; j < 40; j += 3)
      for (int i = 0; i < 40; i += 3) {
        const float* a = &d.signal[index(d, i, j, k) * nt];
        EXPECT_EQ(std::memcmp(a, &d.signal[index(d, 39 - i, j, k) * nt], nt * 4), 0);
        EXPECT_EQ(std::memcmp(a, &d.signal[index(d, i, j, 19 - k) * nt], nt * 4), 0);
      }
  // A 60 degree crossing is still point-symmetric about the centre.
  auto p60 = p;
  p60.crossingAngle = 60;
  const auto e = be::makePhantom(p60);
  for (size_t w = 0; w < e.numVoxels(); w += 7)
    EXPECT_EQ(std::memcmp(&e.signal[w * nt], &e.signal[(e.numVoxels() - 1 - w) * nt], nt * 4), 0);
}

TEST(Phantom, ThreeWayCrossing) {
  const auto d = be::makePhantom(noiseFree(PhantomConfiguration::ThreeWayCrossing));
  ASSERT_EQ(d.numBundles, 3);
  const size_t v = index(d, 20, 19, 10);
  EXPECT_EQ(d.bundleMask[v], 7);
  EXPECT_EQ(d.fiberCount[v], 3);
  for (int b = 0; b < 3; ++b)
    EXPECT_FLOAT_EQ(d.fractions[v * 3 + size_t(b)], 1.0f / 3);
  EXPECT_NEAR(axialAngleDeg(trueDir(d, v, 0), trueDir(d, v, 1)), 90, 1e-5);
  EXPECT_NEAR(axialAngleDeg(trueDir(d, v, 0), trueDir(d, v, 2)), 90, 1e-5);
  EXPECT_NEAR(trueDir(d, v, 2)[2], 1.0, 1e-7);
  // Bundle 2 runs along z through the whole volume.
  EXPECT_EQ(d.bundleMask[index(d, 20, 20, 0)] & 4, 4);
  EXPECT_EQ(d.bundleMask[index(d, 0, 0, 0)], 0);
}

TEST(Phantom, KissingBundlesTouchAtTheCentreAndSeparate) {
  const auto p = noiseFree(PhantomConfiguration::Kissing);
  const auto d = be::makePhantom(p);
  ASSERT_EQ(d.numBundles, 2);
  // Both present at the centre, nearly parallel (tangent there).
  const size_t c = index(d, 20, 20, 10);
  EXPECT_EQ(d.bundleMask[c], 3);
  EXPECT_LT(axialAngleDeg(trueDir(d, c, 0), trueDir(d, c, 1)), 5.0);
  // At the x faces they no longer overlap; bundle 0 has bent to +y, bundle 1 to -y, each by
  // about crossingAngle/2.
  for (int i : { 0, 39 }) {
    double y0 = 0, y1 = 0, ang0 = 0;
    int n0 = 0, n1 = 0;
    for (int k = 0; k < 20; ++k)
      for (int j = 0; j < 40; ++j) {
        const size_t v = index(d, i, j, k);
        EXPECT_NE(d.bundleMask[v], 3) << i << " " << j << " " << k;
        const V3 pos = position(d, i, j, k);
        if (d.bundleMask[v] & 1) {
          y0 += pos[1];
          ang0 += axialAngleDeg(trueDir(d, v, 0), { 1, 0, 0 });
          ++n0;
        }
        if (d.bundleMask[v] & 2) {
          y1 += pos[1];
          ++n1;
        }
      }
    ASSERT_GT(n0, 0);
    ASSERT_GT(n1, 0);
    EXPECT_GT(y0 / n0, 10.0);
    EXPECT_LT(y1 / n1, -10.0);
    EXPECT_NEAR(ang0 / n0, p.crossingAngle / 2, 5.0);
  }
  // All directions are in the x-y plane and unit.
  for (size_t v = 0; v < d.numVoxels(); ++v)
    for (int b = 0; b < 2; ++b)
      if (d.bundleMask[v] & (1 << b)) {
        EXPECT_NEAR(norm(trueDir(d, v, b)), 1.0, 1e-6);
        EXPECT_EQ(trueDir(d, v, b)[2], 0.0);
      }
}

TEST(Phantom, FanningBundleWidensAndDiverges) {
  const auto p = noiseFree(PhantomConfiguration::Fanning);
  const auto d = be::makePhantom(p);
  ASSERT_EQ(d.numBundles, 2);
  int first = 0, last = 0;
  double maxSpread = 0;
  for (int k = 0; k < 20; ++k)
    for (int j = 0; j < 40; ++j) {
      first += d.bundleMask[index(d, 0, j, k)] & 1;
      const size_t v = index(d, 39, j, k);
      if (d.bundleMask[v] & 1) {
        ++last;
        const V3 t = trueDir(d, v, 0), pos = position(d, 39, j, k);
        maxSpread = std::max(maxSpread, axialAngleDeg(t, { 1, 0, 0 }));
        // Directions point away from an apex on the -x side: they lean towards the voxel's
        // offset from the axis.
        if (pos[1] > 2) {
          EXPECT_GT(t[1], 0);
        }
        if (pos[1] < -2) {
          EXPECT_LT(t[1], 0);
        }
      }
    }
  EXPECT_GT(first, 0);             // enters narrow ...
  EXPECT_GT(last, 4 * first);      // ... and fans out
  EXPECT_GT(maxSpread, 8.0);
  EXPECT_LT(maxSpread, 30.0);
  for (size_t v = 0; v < d.numVoxels(); ++v)
    if (d.bundleMask[v] & 1) {
      EXPECT_GT(trueDir(d, v, 0)[0], 0.8f);
      EXPECT_NEAR(norm(trueDir(d, v, 0)), 1.0, 1e-6);
    }
  // The straight bundle crosses the fan at the centre at crossingAngle.
  const size_t c = index(d, 20, 20, 10);
  EXPECT_EQ(d.bundleMask[c], 3);
  EXPECT_NEAR(axialAngleDeg(trueDir(d, c, 0), trueDir(d, c, 1)), p.crossingAngle, 3.0);
}

// ---- noise ---------------------------------------------------------------------------------

namespace {
// E[|A + sigma (n1 + i n2)|] = sigma sqrt(pi/2) L_{1/2}(-A^2 / (2 sigma^2)).
double ricianMean(double A, double sigma) {
  const double x = -A * A / (2 * sigma * sigma);
  const double l = std::exp(x / 2) * ((1 - x) * std::cyl_bessel_i(0.0, -x / 2) - x * std::cyl_bessel_i(1.0, -x / 2));
  return sigma * std::sqrt(kPi / 2) * l;
}
} // namespace

TEST(Phantom, RicianNoiseStatistics) {
  for (double bValue : { 3000.0, 20000.0 }) {
    be::PhantomParams p;
    p.bValue = bValue;
    p.snr = 25;
    p.seed = 7;
    const auto d = be::makePhantom(p);
    const double sigma = p.S0 / p.snr;
    const double A = p.S0 * std::exp(-bValue * p.backgroundDiffusivity);
    // Background voxels: all have the same noise-free signal A in DW volumes and S0 in b=0.
    double sum = 0, sum2 = 0, b0sum = 0, b0sum2 = 0;
    size_t n = 0, nb0 = 0;
    for (size_t v = 0; v < d.numVoxels(); ++v) {
      if (d.fiberCount[v] != 0)
        continue;
      for (int t = 0; t < d.numVolumes; ++t) {
        const double s = d.signal[v * size_t(d.numVolumes) + size_t(t)];
        if (d.bvalues[size_t(t)] == 0) {
          b0sum += s;
          b0sum2 += s * s;
          ++nb0;
        } else {
          sum += s;
          sum2 += s * s;
          ++n;
        }
      }
    }
    ASSERT_GT(n, 500000u);
    const double mean = sum / n, m2 = sum2 / n;
    const double wantMean = ricianMean(A, sigma);
    // Standard error of the mean is < sigma/sqrt(n) ~ 0.005: 0.03 is a 6-sigma band.
    EXPECT_NEAR(mean, wantMean, 0.03) << "b=" << bValue;
    // E[S^2] = A^2 + 2 sigma^2 exactly for Rician data.
    EXPECT_NEAR(m2, A * A + 2 * sigma * sigma, 0.01 * (A * A + 2 * sigma * sigma)) << "b=" << bValue;
    const double sd = std::sqrt(m2 - mean * mean);
    const double wantSd = std::sqrt(A * A + 2 * sigma * sigma - wantMean * wantMean);
    EXPECT_NEAR(sd, wantSd, 0.01 * wantSd) << "b=" << bValue;
    // b=0 at SNR 25 is nearly Gaussian: mean ~ sqrt(S0^2 + sigma^2), sd ~ sigma.
    const double b0mean = b0sum / nb0;
    EXPECT_NEAR(b0mean, ricianMean(p.S0, sigma), 0.2);
    EXPECT_NEAR(std::sqrt(b0sum2 / nb0 - b0mean * b0mean), sigma, 0.15);
  }
  // At b=20000 the background is Rayleigh: mean sigma sqrt(pi/2).
  EXPECT_NEAR(ricianMean(0, 4), 4 * std::sqrt(kPi / 2), 1e-12);
}

TEST(Phantom, NoiseIsOffForNonPositiveOrInfiniteSnr) {
  const auto clean = be::makePhantom(noiseFree());
  for (double snr : { 0.0, -5.0, double(INFINITY), double(NAN) }) {
    be::PhantomParams p;
    p.snr = snr;
    p.seed = 99;
    EXPECT_EQ(be::makePhantom(p).signal, clean.signal) << snr;
  }
}

// ---- reproducibility -----------------------------------------------------------------------

TEST(Phantom, Deterministic) {
  be::PhantomParams p;
  p.dimensions = { 20, 18, 10 };
  p.configuration = PhantomConfiguration::Kissing;
  const auto a = be::makePhantom(p), b = be::makePhantom(p);
  ASSERT_EQ(a.signal.size(), b.signal.size());
  EXPECT_EQ(std::memcmp(a.signal.data(), b.signal.data(), a.signal.size() * 4), 0);
  EXPECT_EQ(a.trueDirections, b.trueDirections);
  p.seed = 2;
  const auto c = be::makePhantom(p);
  EXPECT_NE(std::memcmp(a.signal.data(), c.signal.data(), a.signal.size() * 4), 0);
  EXPECT_EQ(a.bundleMask, c.bundleMask); // the seed only drives the noise
  // Every voxel and volume got its own noise: different seeds differ almost everywhere.
  size_t same = 0;
  for (size_t i = 0; i < a.signal.size(); ++i)
    same += a.signal[i] == c.signal[i];
  EXPECT_LT(same, a.signal.size() / 100);
}

TEST(Phantom, GoldenChecksum) {
  // The phantom promises the same bytes on every platform and compiler (own exp/log/sin/cos and
  // RNG, no libm transcendentals). These checksums were recorded on x86-64/GCC 12; a mismatch
  // elsewhere means a platform-dependent operation crept in (or FMA contraction is on: build
  // Phantom.cpp with -ffp-contract=off), or the model changed on purpose and baselines built
  // from phantoms must be regenerated along with these numbers.
  const PhantomConfiguration configs[] = { PhantomConfiguration::Crossing, PhantomConfiguration::Kissing,
    PhantomConfiguration::Fanning, PhantomConfiguration::ThreeWayCrossing };
  const uint64_t golden[] = { 0xcf2f4ca88b669b43ull, 0xadc3eb1d46e3d754ull, 0xa4d13fdcb2adce78ull,
    0x24efee36ff74512cull };
  for (int c = 0; c < 4; ++c) {
    be::PhantomParams p;
    p.configuration = configs[c];
    p.dimensions = { 12, 10, 6 };
    p.crossingAngle = 70;
    p.bundleRadius = 5;
    p.numDirections = 30;
    p.numB0 = 2;
    p.seed = 12345;
    const auto d = be::makePhantom(p);
    uint64_t h = fnv1a(d.signal.data(), d.signal.size() * 4);
    h ^= fnv1a(d.trueDirections.data(), d.trueDirections.size() * 4) * 31;
    EXPECT_EQ(h, golden[c]) << "configuration " << c << ": 0x" << std::hex << h;
  }
}

// ---- parameters ----------------------------------------------------------------------------

TEST(Phantom, RejectsBadParameters) {
  expectInvalid([](be::PhantomParams& p) { p.dimensions[0] = 1; }, "dimensions[0]");
  expectInvalid([](be::PhantomParams& p) { p.dimensions[2] = 513; }, "dimensions[2]");
  expectInvalid([](be::PhantomParams& p) { p.dimensions = { 512, 512, 150 }; }, "dimensions");
  expectInvalid([](be::PhantomParams& p) { p.voxelSize = 0; }, "voxelSize");
  expectInvalid([](be::PhantomParams& p) { p.voxelSize = NAN; }, "voxelSize");
  expectInvalid([](be::PhantomParams& p) { p.crossingAngle = -1; }, "crossingAngle");
  expectInvalid([](be::PhantomParams& p) { p.crossingAngle = 90.5; }, "crossingAngle");
  expectInvalid([](be::PhantomParams& p) { p.bundleRadius = 0; }, "bundleRadius");
  expectInvalid([](be::PhantomParams& p) { p.bValue = -1000; }, "bValue");
  expectInvalid([](be::PhantomParams& p) { p.bValue = INFINITY; }, "bValue");
  expectInvalid([](be::PhantomParams& p) { p.numDirections = 5; }, "numDirections");
  expectInvalid([](be::PhantomParams& p) { p.numDirections = 513; }, "numDirections");
  expectInvalid([](be::PhantomParams& p) { p.numB0 = -1; }, "numB0");
  expectInvalid([](be::PhantomParams& p) { p.numB0 = 65; }, "numB0");
  expectInvalid([](be::PhantomParams& p) { p.S0 = 0; }, "S0");
  expectInvalid([](be::PhantomParams& p) { p.fiberEigenvalues[1] = 0; }, "fiberEigenvalues[1]");
  expectInvalid([](be::PhantomParams& p) { p.fiberEigenvalues[2] = -1e-3; }, "fiberEigenvalues[2]");
  expectInvalid([](be::PhantomParams& p) { p.backgroundDiffusivity = -1; }, "backgroundDiffusivity");
  expectInvalid([](be::PhantomParams& p) { p.configuration = PhantomConfiguration(7); }, "configuration");
  // Edges of the ranges are fine.
  be::PhantomParams p;
  p.dimensions = { 2, 2, 2 };
  p.numDirections = 6;
  p.numB0 = 0;
  p.crossingAngle = 0;
  for (auto c : { PhantomConfiguration::Crossing, PhantomConfiguration::Kissing, PhantomConfiguration::Fanning,
         PhantomConfiguration::ThreeWayCrossing }) {
    p.configuration = c;
    EXPECT_NO_THROW(be::makePhantom(p));
  }
  p.crossingAngle = 90;
  p.numB0 = 64;
  EXPECT_EQ(be::makePhantom(p).numVolumes, 70);
}

// ---- speed ---------------------------------------------------------------------------------

TEST(Phantom, BuildTime64x64x32) {
  be::PhantomParams p;
  p.dimensions = { 64, 64, 32 };
  p.voxelSize = 2.0;
  p.numDirections = 60;
  p.numB0 = 1;
  const auto t0 = std::chrono::steady_clock::now();
  const auto d = be::makePhantom(p);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(d.signal.size(), size_t(64) * 64 * 32 * 61);
  RecordProperty("seconds", std::to_string(s));
  std::printf("[ info ] 64x64x32 x 61-volume noisy crossing phantom: %.3f s\n", s);
  // Release builds take a fraction of a second; the bound leaves room for sanitizer and
  // debug builds.
  EXPECT_LT(s, 15.0);
}

// ---- export for Testing/Python/check_phantom_dipy.py ---------------------------------------

namespace {
void writeRaw(const std::filesystem::path& path, const void* data, size_t bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(static_cast<const char*>(data), std::streamsize(bytes));
  ASSERT_TRUE(bool(out)) << path;
}
} // namespace

// Writes noise-free phantoms of every configuration as raw little-endian files into
// $BE_PHANTOM_EXPORT (or BE_TEST_TMP_DIR/phantom_export when the variable is "1"), one folder
// per case: dims.txt (nx ny nz nvolumes), params.txt (key value), signal.f32 (voxel-major,
// x fastest), bvals.txt / bvecs.txt (FSL layout, but WORLD directions), truedirs.f32 (9 per
// voxel), fractions.f32 (3 per voxel), mask.u8.
TEST(Phantom, ExportForDipyCheck) {
  const char* env = std::getenv("BE_PHANTOM_EXPORT");
  if (!env || !*env)
    GTEST_SKIP() << "BE_PHANTOM_EXPORT not set";
  const std::filesystem::path root =
    std::string(env) == "1" ? std::filesystem::path(BE_TEST_TMP_DIR) / "phantom_export" : std::filesystem::path(env);
  struct Case {
    const char* name;
    PhantomConfiguration config;
    V3 ev;
    double angle;
  };
  const Case cases[] = {
    { "crossing", PhantomConfiguration::Crossing, { 1.7e-3, 0.3e-3, 0.3e-3 }, 60 },
    { "kissing", PhantomConfiguration::Kissing, { 1.7e-3, 0.3e-3, 0.3e-3 }, 90 },
    { "fanning", PhantomConfiguration::Fanning, { 1.7e-3, 0.3e-3, 0.3e-3 }, 75 },
    { "threeway", PhantomConfiguration::ThreeWayCrossing, { 1.7e-3, 0.3e-3, 0.3e-3 }, 90 },
    // Unequal perpendicular eigenvalues exercise the tensor frame convention.
    { "crossing_anisoperp", PhantomConfiguration::Crossing, { 1.5e-3, 0.5e-3, 0.2e-3 }, 50 },
  };
  for (const Case& c : cases) {
    be::PhantomParams p;
    p.configuration = c.config;
    p.dimensions = { 24, 20, 12 };
    p.voxelSize = 1.5;
    p.bundleRadius = 6;
    p.crossingAngle = c.angle;
    p.numDirections = 45;
    p.numB0 = 2;
    p.bValue = 2500;
    p.snr = 0;
    p.fiberEigenvalues = c.ev;
    const auto d = be::makePhantom(p);
    const auto dir = root / c.name;
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "dims.txt") << d.dimensions[0] << " " << d.dimensions[1] << " " << d.dimensions[2] << " "
                                    << d.numVolumes << "\n";
    std::ofstream params(dir / "params.txt");
    params.precision(17);
    params << "configuration " << int(p.configuration) << "\nS0 " << p.S0 << "\nbValue " << p.bValue
           << "\nfiberEigenvalues " << p.fiberEigenvalues[0] << " " << p.fiberEigenvalues[1] << " "
           << p.fiberEigenvalues[2] << "\nbackgroundDiffusivity " << p.backgroundDiffusivity << "\nvoxelSize "
           << d.voxelSize << "\norigin " << d.origin[0] << " " << d.origin[1] << " " << d.origin[2]
           << "\nbvecsSpace world\n";
    params.close();
    be::GradientTable g;
    g.bvalues = d.bvalues;
    g.directions = d.directions;
    be::writeFSLGradients((dir / "bvals.txt").string(), (dir / "bvecs.txt").string(), g);
    writeRaw(dir / "signal.f32", d.signal.data(), d.signal.size() * 4);
    writeRaw(dir / "truedirs.f32", d.trueDirections.data(), d.trueDirections.size() * 4);
    writeRaw(dir / "fractions.f32", d.fractions.data(), d.fractions.size() * 4);
    writeRaw(dir / "mask.u8", d.bundleMask.data(), d.bundleMask.size());
  }
  std::printf("[ info ] phantoms exported to %s\n", root.string().c_str());
}

// ---- ground-truth streamlines -------------------------------------------------------------

namespace {
// Index of the voxel nearest to world point x, or -1 outside.
long nearestVoxel(const be::PhantomData& d, const float* x) {
  long idx[3];
  for (int a = 0; a < 3; ++a) {
    idx[a] = std::lround((x[a] - d.origin[a]) / d.voxelSize);
    if (idx[a] < 0 || idx[a] >= d.dimensions[a])
      return -1;
  }
  return idx[0] + d.dimensions[0] * (idx[1] + long(d.dimensions[1]) * idx[2]);
}
}

TEST(Phantom, StreamlinesFollowTheirBundles) {
  for (auto cfg : { be::PhantomConfiguration::Crossing, be::PhantomConfiguration::Kissing,
         be::PhantomConfiguration::Fanning, be::PhantomConfiguration::ThreeWayCrossing }) {
    be::PhantomParams p;
    p.configuration = cfg;
    p.crossingAngle = 60;
    p.snr = 0;
    const be::PhantomData d = be::makePhantom(p);
    const be::Tractogram t = be::makePhantomStreamlines(p, 50);
    ASSERT_NO_THROW(t.validate());
    ASSERT_EQ(t.cellData.size(), 1u);
    ASSERT_EQ(t.cellData[0].name, "Bundle");
    std::vector<int> perBundle(3, 0);
    size_t inside = 0, total = 0;
    double worstAngle = 0;
    for (size_t s = 0; s < t.numStreamlines(); ++s) {
      const int b = int(t.cellData[0].values[s]);
      ASSERT_GE(b, 0);
      ASSERT_LT(b, d.numBundles);
      ++perBundle[b];
      const int64_t first = t.offsets[s], last = t.offsets[s + 1];
      EXPECT_GE(last - first, 10) << "streamline " << s << " is too short";
      for (int64_t i = first; i < last; ++i) {
        const float* x = &t.points[3 * i];
        const long v = nearestVoxel(d, x);
        ASSERT_GE(v, 0) << "point outside the volume";
        ++total;
        if (d.bundleMask[v] & (1u << b))
          ++inside;
        if (i + 1 < last && (d.bundleMask[v] & (1u << b))) {
          double tan[3], n = 0;
          for (int a = 0; a < 3; ++a) {
            tan[a] = x[3 + a] - x[a];
            n += tan[a] * tan[a];
          }
          const float* truth = &d.trueDirections[9 * v + 3 * b];
          const double c = std::abs(tan[0] * truth[0] + tan[1] * truth[1] + tan[2] * truth[2]) / std::sqrt(n);
          worstAngle = std::max(worstAngle, std::acos(std::min(1.0, c)) * 180.0 / M_PI);
        }
      }
    }
    for (int b = 0; b < d.numBundles; ++b)
      EXPECT_EQ(perBundle[b], 50) << "bundle " << b << " config " << int(cfg);
    // Points lie in their bundle's mask (nearest voxel; the mask is sampled at voxel centres,
    // so a few rim points may fall in a neighbouring voxel).
    EXPECT_GE(double(inside) / double(total), 0.97) << "config " << int(cfg);
    EXPECT_LT(worstAngle, 12.0) << "config " << int(cfg);
  }
}

TEST(Phantom, StreamlinesCrossTheWholeStraightBundle) {
  be::PhantomParams p;
  p.crossingAngle = 90;
  const be::Tractogram t = be::makePhantomStreamlines(p, 20, 1.0);
  const double span = p.voxelSize * (p.dimensions[0] - 1);
  for (size_t s = 0; s < t.numStreamlines(); ++s) {
    if (t.cellData[0].values[s] != 0.f)
      continue;
    const float* a = &t.points[3 * t.offsets[s]];
    const float* b = &t.points[3 * (t.offsets[s + 1] - 1)];
    EXPECT_NEAR(std::abs(b[0] - a[0]), span, 2.0) << "bundle 0 runs along x through the volume";
    EXPECT_NEAR(b[1], a[1], 1e-4);
    EXPECT_NEAR(b[2], a[2], 1e-4);
  }
  EXPECT_THROW(be::makePhantomStreamlines(p, 0), std::invalid_argument);
}
