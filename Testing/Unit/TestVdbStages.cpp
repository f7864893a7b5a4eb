// The hull's sparse-volume stages against the OpenVDB routines they stand in for: the
// trilinear sampler against openvdb::tools::BoxSampler, and the closing (fast sweepings over
// the part of the band near the dilated boundary) against the same sweepings over the whole
// band. Both shortcuts claim the same values; these tests hold them to it.
#include "VdbHull.h"

#include "FiberFixtures.h"

#include <openvdb/tools/FastSweeping.h>
#include <openvdb/tools/Interpolation.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <utility>
#include <vector>

namespace {

bool sameBits(float a, float b)
{
  return std::memcmp(&a, &b, sizeof a) == 0;
}

/// Two bundles: an arc and a crossing straight tube (gaps the closing fills, a concave joint).
fixtures::Fibers twoBundles()
{
  fixtures::Fibers f = fixtures::curved(
    [](double s) { return std::array<double, 3>{ 20 * std::cos(s / 20), 20 * std::sin(s / 20), 0.0 }; }, 3, 120,
    M_PI * 20, 0.8, 5, 0.5, 0);
  fixtures::append(f, fixtures::tube({ 0, 20, 0 }, { 0, 0, 1 }, 2.5, 80, 30, 0.7, 6, 0.4, 1));
  return f;
}

} // namespace

TEST(VdbStages, SampleWorldMatchesBoxSampler)
{
  // A level set with leaves, a leaf-free inside tile region and background outside; points
  // everywhere, many on and next to leaf borders (where the corners span leaves).
  openvdb::FloatGrid::Ptr g = openvdb::FloatGrid::create(3.0f);
  g->setTransform(openvdb::math::Transform::createLinearTransform(0.5));
  auto acc = g->getAccessor();
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> val(-3.0f, 3.0f);
  for (int x = -20; x < 20; ++x) {
    for (int y = -20; y < 20; ++y) {
      for (int z = -20; z < 20; ++z) {
        if ((x * x + y * y + z * z) % 7 != 0) {
          acc.setValue(openvdb::Coord(x, y, z), val(rng));
        }
      }
    }
  }
  g->tree().addTile(1, openvdb::Coord(64, 0, 0), -3.0f, false); // an inside tile (8^3)
  const auto cacc = g->getConstAccessor();
  std::uniform_real_distribution<double> pos(-12.0, 40.0);
  std::uniform_int_distribution<int> border(-3, 5);
  size_t compared = 0;
  for (int i = 0; i < 200000; ++i) {
    float p[3];
    for (int k = 0; k < 3; ++k) {
      // every fourth coordinate next to a leaf border (index 8 m - 1 .. 8 m + 1, in mm)
      p[k] = (i % 4 == 0) ? float((8.0 * border(rng) - 1.0 + 2.0 * pos(rng) / 52.0) * 0.5) : float(pos(rng));
    }
    const float got = be::detail::sampleWorld(cacc, 2.0, p);
    const openvdb::Vec3d ijk(p[0] * 2.0, p[1] * 2.0, p[2] * 2.0);
    const float want = openvdb::tools::BoxSampler::sample(cacc, ijk);
    ASSERT_TRUE(sameBits(got, want)) << "at " << p[0] << " " << p[1] << " " << p[2] << ": " << got << " vs " << want;
    ++compared;
  }
  EXPECT_EQ(compared, 200000u);
}

TEST(VdbStages, ClosingNearTheBoundaryEqualsTheWholeBandSweep)
{
  const fixtures::Fibers f = twoBundles();
  // (closing, dilation); closing 0 takes the one-sweep path
  for (const auto& cd : std::vector<std::pair<int, int>>{ { 0, 1 }, { 0, 2 }, { 1, 0 }, { 1, 1 }, { 2, 0 }, { 2, 1 }, { 4, 0 }, { 4, 1 } }) {
    const int closing = cd.first, dilation = cd.second;
    be::FiberHullParams in;
    in.voxelSize = 0.5;
    in.closingSteps = closing;
    in.dilationSteps = dilation;
    std::vector<std::string> warnings;
    const be::FiberHullParams p = be::detail::resolveHullParams(f.view(), in, warnings);
    for (bool narrow : { true, false }) {
      be::detail::Progress prog(nullptr);
      const be::detail::FiberVolume vol = be::detail::rasterizeFibers(f.view(), {}, p, prog, warnings, narrow);
      ASSERT_TRUE(vol.hullSdf && vol.fiberSdf);
      // the reference: the sweepings over the whole band, then the union with the tubes
      const float h = float(p.voxelSize);
      const float bg = vol.fiberSdf->background();
      openvdb::FloatGrid::Ptr ref = openvdb::tools::sdfToSdf(*vol.fiberSdf, float(closing + dilation) * h);
      be::detail::clampLevelSet(*ref, bg);
      if (closing > 0) {
        ref = openvdb::tools::sdfToSdf(*ref, float(-closing) * h);
        be::detail::clampLevelSet(*ref, bg);
      }
      auto fa = vol.fiberSdf->getConstAccessor();
      auto ha = vol.hullSdf->getConstAccessor();
      size_t near = 0, signs = 0;
      for (auto it = ref->tree().cbeginValueOn(); it; ++it) {
        const openvdb::Coord c = it.getCoord();
        const float want = std::min(*it, fa.getValue(c));
        const float got = ha.getValue(c);
        // every voxel: the same side; within 2 voxels of the surface (narrow) or anywhere
        // (whole band): the same value
        ASSERT_EQ(got < 0, want < 0) << "closing " << closing << " dilation " << dilation << " at " << c;
        ++signs;
        if (!narrow || std::abs(want) < 2 * h) {
          ASSERT_TRUE(sameBits(got, want)) << "closing " << closing << " dilation " << dilation << " narrow " << narrow
                                           << " at " << c << ": " << got << " vs " << want;
          ++near;
        }
      }
      std::printf("closing %d, dilation %d, %s: %zu voxels compared for sign, %zu for value; hull band %zu of %zu voxels\n",
        closing, dilation, narrow ? "narrow" : "whole band", signs, near, size_t(vol.hullSdf->activeVoxelCount()),
        size_t(ref->activeVoxelCount()));
      EXPECT_GT(near, 1000u);
      if (narrow) {
        EXPECT_LT(vol.hullSdf->activeVoxelCount(), ref->activeVoxelCount());
      } else {
        EXPECT_EQ(vol.hullSdf->activeVoxelCount(), ref->activeVoxelCount());
      }
    }
  }
}
