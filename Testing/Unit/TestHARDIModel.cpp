// HARDI model (CSA ODF, GFA, peaks, ISMI) and its sphere mesh: accuracy on noise-free phantom
// voxels, bad input, determinism, thread use, and the SH-input path. The comparison with DIPY
// is Testing/Python/check_hardi_dipy.py (test hardi_matches_dipy).
#include "be/GradientTable.h"
#include "be/HARDIModel.h"
#include "be/Phantom.h"
#include "be/SphereMesh.h"
#include "be/SphericalHarmonics.h"

#include "DiffusionFixtures.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace {

using namespace dfix;

/// Noise-free multi-tensor voxel (fibres of equal fraction; none: isotropic 0.8e-3).
std::vector<float> voxel(const Acquisition& a, const std::vector<V3>& fibres) {
  std::vector<double> f(fibres.size(), fibres.empty() ? 0.0 : 1.0 / double(fibres.size()));
  std::vector<float> s;
  for (size_t i = 0; i < a.bvalues.size(); ++i)
    s.push_back(float(be::multiTensorSignal(100, a.bvalues[i], a.directions[i], fibres, f,
      { 1.7e-3, 0.3e-3, 0.3e-3 }, fibres.empty() ? 1.0 : 0.0, 0.8e-3)));
  return s;
}

/// Direction at angle deg from a in the plane of a and b.
bool bitwiseEqual(const be::VoxelResult& a, const be::VoxelResult& b) {
  return std::memcmp(a.sh.data(), b.sh.data(), sizeof(a.sh)) == 0 && std::memcmp(&a.gfa, &b.gfa, 4) == 0 &&
    std::memcmp(a.peaks.data(), b.peaks.data(), sizeof(a.peaks)) == 0 &&
    std::memcmp(a.peakValues.data(), b.peakValues.data(), sizeof(a.peakValues)) == 0 &&
    a.peakCount == b.peakCount && a.ismi == b.ismi && std::memcmp(&a.ismiIndex, &b.ismiIndex, 4) == 0 &&
    a.valid == b.valid && a.status == b.status;
}

void expectAllFinite(const be::VoxelResult& r) {
  for (float v : r.sh)
    EXPECT_TRUE(std::isfinite(v));
  for (float v : r.peaks)
    EXPECT_TRUE(std::isfinite(v));
  for (float v : r.peakValues)
    EXPECT_TRUE(std::isfinite(v));
  EXPECT_TRUE(std::isfinite(r.gfa));
  EXPECT_TRUE(std::isfinite(r.ismiIndex));
}

void expectMasked(const be::VoxelResult& r, be::VoxelStatus status) {
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.status, status);
  expectAllFinite(r);
  EXPECT_EQ(r.gfa, 0.0f);
  EXPECT_EQ(r.peakCount, 0);
  EXPECT_EQ(r.ismi, 0);
  EXPECT_EQ(r.ismiIndex, 0.0f);
  for (float v : r.sh)
    EXPECT_EQ(v, 0.0f);
}

template <typename F>
void expectInvalid(F&& f, const std::string& fragment) {
  try {
    f();
    ADD_FAILURE() << "no std::invalid_argument (expected one mentioning '" << fragment << "')";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

} // namespace

// ---- sphere mesh ----------------------------------------------------------------------------

TEST(HARDISphereMesh, IcosphereFoldsOntoAHemisphere) {
  for (int s = 0; s <= 5; ++s) {
    const auto m = be::SphereMesh::icosphere(s);
    const size_t full = 10 * (size_t(1) << (2 * s)) + 2;
    ASSERT_EQ(m.vertices.size(), full / 2) << s;
    // Full sphere: E = 3(V - 2), F = 2(V - 2); folding halves each.
    EXPECT_EQ(m.edges.size(), 3 * (full - 2) / 2) << s;
    EXPECT_EQ(m.faces.size(), (full - 2)) << s;
    std::vector<int> degree(m.vertices.size(), 0);
    for (const auto& e : m.edges) {
      EXPECT_LT(e[0], e[1]);
      ++degree[e[0]];
      ++degree[e[1]];
    }
    for (size_t i = 0; i < m.vertices.size(); ++i) {
      const V3& v = m.vertices[i];
      EXPECT_NEAR(dot(v, v), 1.0, 1e-12);
      // The kept member of each antipodal pair.
      EXPECT_TRUE(v[2] > 0 || (v[2] == 0 && (v[1] > 0 || (v[1] == 0 && v[0] > 0)))) << i;
      EXPECT_TRUE(degree[i] == 5 || degree[i] == 6) << degree[i];
    }
  }
  // Spacing as documented.
  EXPECT_NEAR(be::SphereMesh::icosphere(3).meanEdgeAngle() * 180 / kPi, 8.6, 0.1);
  EXPECT_NEAR(be::SphereMesh::icosphere(4).meanEdgeAngle() * 180 / kPi, 4.3, 0.1);
  EXPECT_NEAR(be::SphereMesh::icosphere(5).meanEdgeAngle() * 180 / kPi, 2.2, 0.1);
  // No two vertices are the same axis.
  const auto m = be::SphereMesh::icosphere(3);
  for (size_t i = 0; i < m.vertices.size(); ++i)
    for (size_t j = i + 1; j < m.vertices.size(); ++j)
      EXPECT_LT(std::abs(dot(m.vertices[i], m.vertices[j])), 1 - 1e-6);
  // Deterministic.
  const auto a = be::SphereMesh::icosphere(4), b = be::SphereMesh::icosphere(4);
  EXPECT_TRUE(a.vertices == b.vertices && a.edges == b.edges && a.faces == b.faces);
}

TEST(HARDISphereMesh, BadMeshesAreRejected) {
  expectInvalid([] { be::SphereMesh::icosphere(-1); }, "subdivisions");
  expectInvalid([] { be::SphereMesh::icosphere(8); }, "subdivisions");
  // A tetrahedron is not antipodally symmetric.
  expectInvalid([] {
    be::SphereMesh::fromSymmetricMesh({ { 1, 1, 1 }, { 1, -1, -1 }, { -1, 1, -1 }, { -1, -1, 1 } },
      { { 0, 1, 2 }, { 0, 1, 3 }, { 0, 2, 3 }, { 1, 2, 3 } });
  }, "antipod");
  // The octahedron is; faces out of range and NaN vertices are not.
  const std::vector<V3> oct{ { 1, 0, 0 }, { -1, 0, 0 }, { 0, 1, 0 }, { 0, -1, 0 }, { 0, 0, 1 }, { 0, 0, -1 } };
  const auto m = be::SphereMesh::fromSymmetricMesh(oct, { { 0, 2, 4 }, { 1, 3, 5 } });
  EXPECT_EQ(m.vertices.size(), 3u);
  EXPECT_EQ(m.edges.size(), 3u);
  expectInvalid([&] { be::SphereMesh::fromSymmetricMesh(oct, { { 0, 2, 6 } }); }, "face 0");
  auto nanOct = oct;
  nanOct[2][1] = std::nan("");
  expectInvalid([&] { be::SphereMesh::fromSymmetricMesh(nanOct, { { 0, 2, 4 } }); }, "vertex 2");
  expectInvalid([] { be::SphereMesh::fromHemisphere({ { 1, 0, 0 } }, {}); }, "at least 2");
  expectInvalid([] { be::SphereMesh::fromHemisphere({ { 1, 0, 0 }, { 0, 0, 0 } }, { { 0, 1 } }); }, "vertex 1");
  expectInvalid([] { be::SphereMesh::fromHemisphere({ { 1, 0, 0 }, { 0, 1, 0 } }, { { 0, 2 } }); }, "out of range");
  expectInvalid([] { be::SphereMesh::fromHemisphere({ { 1, 0, 0 }, { 0, 1, 0 } }, { { 1, 1 } }); }, "itself");
  // The model refuses a mesh without edges.
  const auto a = acquisition();
  be::SphereMesh noEdges = be::SphereMesh::fromHemisphere({ { 1, 0, 0 }, { 0, 1, 0 } }, {});
  expectInvalid([&] { be::HARDIModel(be::HARDIModelParams{}, a.bvalues, a.directions, noEdges); }, "edges");
}

// ---- the SH function the peaks are refined on ------------------------------------------------

TEST(HARDIModel, OdfValueMatchesSHEvaluation) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  for (int order : { 2, 4, 6, 8 }) {
    be::HARDIModelParams p;
    p.shOrder = order;
    const be::HARDIModel model(p);
    std::vector<float> c(size_t(model.numCoefficients()));
    for (float& v : c)
      v = float(g(rng));
    std::vector<V3> dirs{ { 0, 0, 1 }, { 0, 0, -1 }, { 1, 0, 0 }, { 0, 1e-300, 1 } };
    for (int i = 0; i < 200; ++i)
      dirs.push_back(unit({ g(rng), g(rng), g(rng) }));
    const std::vector<double> want = be::shToSphere(be::SHBasis::MRtrix, order, c.data(), dirs);
    for (size_t i = 0; i < dirs.size(); ++i)
      EXPECT_NEAR(model.odfValue(c.data(), dirs[i]), want[i], 1e-12 * (1 + std::abs(want[i]))) << order << " " << i;
  }
}

// ---- accuracy on noise-free voxels ----------------------------------------------------------

TEST(HARDIModel, SingleFibrePeakWithinOneDegree) {
  // Every single-fibre voxel of a noise-free phantom whose second bundle is oblique (60 degrees).
  be::PhantomParams pp;
  pp.snr = 0;
  pp.crossingAngle = 60;
  pp.dimensions = { 30, 30, 6 };
  const auto d = be::makePhantom(pp);
  const be::HARDIModel model(be::HARDIModelParams{}, d.bvalues, d.directions);
  be::HARDIModel::Workspace ws(model);
  be::VoxelResult r;
  int n = 0;
  double worst = 0;
  for (size_t v = 0; v < d.numVoxels(); ++v) {
    if (d.fiberCount[v] != 1)
      continue;
    model.fitVoxel(d.signal.data() + v * size_t(d.numVolumes), ws, r);
    ASSERT_TRUE(r.valid);
    ASSERT_EQ(r.peakCount, 1);
    EXPECT_EQ(r.ismi, 1);
    const float* t = &d.trueDirections[v * 9 + (d.bundleMask[v] & 1 ? 0 : 3)];
    worst = std::max(worst, axialAngleDeg(peak(r, 0), { t[0], t[1], t[2] }));
    EXPECT_NEAR(dot(peak(r, 0), peak(r, 0)), 1.0, 1e-6);
    ++n;
  }
  EXPECT_GT(n, 100);
  EXPECT_LT(worst, 1.0);

  // Directions off every axis and off the mesh vertices: the refined peak is on the continuous
  // maximum, the unrefined one only on the nearest vertex.
  const auto a = acquisition();
  be::HARDIModelParams coarse;
  coarse.refinePeaks = false;
  const be::HARDIModel unrefined(coarse, a.bvalues, a.directions);
  be::HARDIModel::Workspace wu(unrefined);
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  double worstRefined = 0, worstVertex = 0;
  for (int i = 0; i < 50; ++i) {
    const V3 f = unit({ g(rng), g(rng), g(rng) });
    const auto s = voxel(a, { f });
    model.fitVoxel(s.data(), ws, r);
    ASSERT_EQ(r.peakCount, 1);
    worstRefined = std::max(worstRefined, axialAngleDeg(peak(r, 0), f));
    unrefined.fitVoxel(s.data(), wu, r);
    worstVertex = std::max(worstVertex, axialAngleDeg(peak(r, 0), f));
  }
  EXPECT_LT(worstRefined, 1.0);
  EXPECT_GT(worstVertex, worstRefined);
}

TEST(HARDIModel, CrossingsGiveTwoPeaksNearTruth) {
  const auto a = acquisition();
  const be::HARDIModel model(be::HARDIModelParams{}, a.bvalues, a.directions);
  be::HARDIModel::Workspace ws(model);
  be::VoxelResult r;
  std::mt19937 rng(11);
  std::normal_distribution<double> g;
  for (double angle : { 90.0, 60.0 }) {
    double worst = 0;
    for (int i = 0; i < 20; ++i) {
      const V3 f1 = unit({ g(rng), g(rng), g(rng) });
      const V3 f2 = rotateTowards(f1, unit({ g(rng), g(rng), g(rng) }), angle);
      model.fitVoxel(voxel(a, { f1, f2 }).data(), ws, r);
      ASSERT_TRUE(r.valid);
      ASSERT_EQ(r.peakCount, 2) << angle;
      EXPECT_EQ(r.ismi, 2);
      EXPECT_GE(r.ismiIndex, 1.0f + float(model.params().ismiMultipleRatio));
      EXPECT_GE(r.peakValues[0], r.peakValues[1]);
      // Match the two peaks to the two fibres either way round.
      const double e1 = std::max(axialAngleDeg(peak(r, 0), f1), axialAngleDeg(peak(r, 1), f2));
      const double e2 = std::max(axialAngleDeg(peak(r, 0), f2), axialAngleDeg(peak(r, 1), f1));
      worst = std::max(worst, std::min(e1, e2));
      if (angle == 60) {
        // The order-6 CSA ODF of a 60-degree crossing has its maxima ~67.5 degrees apart
        // (DIPY's CsaOdfModel on a 46210-vertex sphere: 67.53): each ~3.7 degrees off the
        // fibre, a property of the ODF, not of the search.
        EXPECT_GT(axialAngleDeg(peak(r, 0), peak(r, 1)), 66.0);
        EXPECT_LT(axialAngleDeg(peak(r, 0), peak(r, 1)), 69.0);
      }
    }
    EXPECT_LT(worst, angle == 90 ? 0.5 : 4.5) << angle;
  }
  // A three-way crossing (x, y, z) gives three peaks.
  model.fitVoxel(voxel(a, { { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } }).data(), ws, r);
  ASSERT_EQ(r.peakCount, 3);
  for (const V3& f : { V3{ 1, 0, 0 }, V3{ 0, 1, 0 }, V3{ 0, 0, 1 } }) {
    double best = 180;
    for (int k = 0; k < 3; ++k)
      best = std::min(best, axialAngleDeg(peak(r, k), f));
    EXPECT_LT(best, 1.0);
  }
}

TEST(HARDIModel, IsotropicVoxel) {
  const auto a = acquisition();
  const be::HARDIModel model(be::HARDIModelParams{}, a.bvalues, a.directions);
  be::HARDIModel::Workspace ws(model);
  be::VoxelResult r;
  model.fitVoxel(voxel(a, {}).data(), ws, r);
  ASSERT_TRUE(r.valid);
  EXPECT_LT(r.gfa, 1e-4);
  EXPECT_EQ(r.ismi, 0);
  EXPECT_LT(r.ismiIndex, 1e-3);
  EXPECT_EQ(r.peakCount, 0);
  // The CSA ODF integrates to one: c00 = 1 / (2 sqrt(pi)).
  EXPECT_FLOAT_EQ(r.sh[0], float(0.5 / std::sqrt(kPi)));
  // Fibre voxels have a high GFA.
  model.fitVoxel(voxel(a, { { 1, 0, 0 } }).data(), ws, r);
  EXPECT_GT(r.gfa, 0.5);
}

TEST(HARDIModel, ISMIIndexAndClassAgree) {
  const auto d = [] {
    be::PhantomParams pp;
    pp.snr = 20;
    pp.dimensions = { 30, 30, 6 };
    return be::makePhantom(pp);
  }();
  const be::HARDIModel model(be::HARDIModelParams{}, d.bvalues, d.directions);
  be::HARDIModel::Workspace ws(model);
  be::VoxelResult r;
  const float multiple = float(1.0 + model.params().ismiMultipleRatio);
  int seen[3] = { 0, 0, 0 };
  for (size_t v = 0; v < d.numVoxels(); ++v) {
    model.fitVoxel(d.signal.data() + v * size_t(d.numVolumes), ws, r);
    ASSERT_TRUE(r.valid);
    ASSERT_LE(r.ismi, 2);
    ++seen[r.ismi];
    EXPECT_GE(r.ismiIndex, 0.0f);
    EXPECT_LE(r.ismiIndex, 2.0f);
    const int fromIndex = r.ismiIndex < 1.0f ? 0 : r.ismiIndex >= multiple ? 2 : 1;
    EXPECT_EQ(int(r.ismi), fromIndex) << r.ismiIndex;
    if (r.ismi == 0) {
      EXPECT_FLOAT_EQ(r.ismiIndex, std::min(r.gfa / float(model.params().ismiGFAThreshold), std::nextafter(1.0f, 0.0f)));
    }
    if (r.ismi == 2) {
      EXPECT_GE(r.peakCount, 2);
    }
  }
  EXPECT_GT(seen[0], 0);
  EXPECT_GT(seen[1], 0);
  EXPECT_GT(seen[2], 0);
}

// ---- consistency ----------------------------------------------------------------------------

TEST(HARDIModel, DeterministicAndThreadSafe) {
  be::PhantomParams pp;
  pp.snr = 20;
  pp.dimensions = { 24, 24, 4 };
  const auto d = be::makePhantom(pp);
  const be::HARDIModel model(be::HARDIModelParams{}, d.bvalues, d.directions);
  const size_t nv = d.numVoxels(), nt = size_t(d.numVolumes);
  std::vector<be::VoxelResult> first(nv), again(nv), threaded(nv);
  {
    be::HARDIModel::Workspace ws(model);
    for (size_t v = 0; v < nv; ++v)
      model.fitVoxel(d.signal.data() + v * nt, ws, first[v]);
    // A fresh workspace and a second model built the same way give the same bits.
    const be::HARDIModel model2(be::HARDIModelParams{}, d.bvalues, d.directions);
    be::HARDIModel::Workspace ws2(model2);
    for (size_t v = nv; v-- > 0;)
      model2.fitVoxel(d.signal.data() + v * nt, ws2, again[v]);
  }
  // Four threads, interleaved voxels, one workspace each, one shared model.
  std::vector<std::thread> threads;
  for (size_t t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      be::HARDIModel::Workspace ws(model);
      for (size_t v = t; v < nv; v += 4)
        model.fitVoxel(d.signal.data() + v * nt, ws, threaded[v]);
    });
  for (auto& th : threads)
    th.join();
  for (size_t v = 0; v < nv; ++v) {
    ASSERT_TRUE(bitwiseEqual(first[v], again[v])) << v;
    ASSERT_TRUE(bitwiseEqual(first[v], threaded[v])) << v;
  }
}

TEST(HARDIModel, FromSHEqualsFitVoxel) {
  be::PhantomParams pp;
  pp.snr = 20;
  pp.dimensions = { 24, 24, 4 };
  const auto d = be::makePhantom(pp);
  for (int order : { 4, 6, 8 }) {
    be::HARDIModelParams p;
    p.shOrder = order;
    const be::HARDIModel dwiModel(p, d.bvalues, d.directions);
    const be::HARDIModel shModel(p); // SH input only, same sphere and thresholds
    be::HARDIModel::Workspace ws(dwiModel), wsh(shModel);
    EXPECT_EQ(shModel.numVolumes(), 0);
    EXPECT_EQ(shModel.numCoefficients(), dwiModel.numCoefficients());
    be::VoxelResult a, b, c;
    for (size_t v = 0; v < d.numVoxels(); ++v) {
      dwiModel.fitVoxel(d.signal.data() + v * size_t(d.numVolumes), ws, a);
      dwiModel.fromSH(a.sh.data(), ws, b);
      shModel.fromSH(a.sh.data(), wsh, c);
      ASSERT_TRUE(bitwiseEqual(a, b)) << order << " " << v;
      ASSERT_TRUE(bitwiseEqual(a, c)) << order << " " << v;
    }
  }
}

TEST(HARDIModel, DoubleAndFloatSignalAgree) {
  const auto a = acquisition();
  const be::HARDIModel model(be::HARDIModelParams{}, a.bvalues, a.directions);
  be::HARDIModel::Workspace ws(model);
  const auto s = voxel(a, { unit({ 1, 2, 3 }), unit({ -2, 1, 0.5 }) });
  const std::vector<double> sd(s.begin(), s.end());
  be::VoxelResult rf, rd;
  model.fitVoxel(s.data(), ws, rf);
  model.fitVoxel(sd.data(), ws, rd);
  EXPECT_TRUE(bitwiseEqual(rf, rd));
}

TEST(HARDIModel, BasisIndependentOfFrameConvention) {
  // Rotating the gradient table and the fibres together rotates the peaks: nothing depends on
  // the coordinate axes (the model is in the frame of the directions it is given).
  const auto a = acquisition(64);
  const double c = std::cos(0.7), s = std::sin(0.7);
  auto rot = [&](const V3& v) { return V3{ c * v[0] - s * v[1], s * v[0] + c * v[1], v[2] }; };
  Acquisition b = a;
  for (auto& g : b.directions)
    g = rot(g);
  const V3 f1 = unit({ 0.2, 0.9, 0.4 }), f2 = unit({ 0.8, -0.3, 0.5 });
  const be::HARDIModel ma(be::HARDIModelParams{}, a.bvalues, a.directions);
  const be::HARDIModel mb(be::HARDIModelParams{}, b.bvalues, b.directions);
  be::HARDIModel::Workspace wa(ma), wb(mb);
  be::VoxelResult ra, rb;
  ma.fitVoxel(voxel(a, { f1, f2 }).data(), wa, ra);
  mb.fitVoxel(voxel(b, { rot(f1), rot(f2) }).data(), wb, rb);
  ASSERT_EQ(ra.peakCount, 2);
  ASSERT_EQ(rb.peakCount, 2);
  EXPECT_NEAR(ra.gfa, rb.gfa, 1e-5);
  for (int k = 0; k < 2; ++k) {
    EXPECT_LT(axialAngleDeg(rot(peak(ra, k)), peak(rb, k)), 0.05);
    EXPECT_NEAR(ra.peakValues[size_t(k)], rb.peakValues[size_t(k)], 1e-5);
  }
}

// ---- bad input ------------------------------------------------------------------------------

TEST(HARDIModel, BadGradientTablesThrow) {
  const be::HARDIModelParams p;
  const auto a = acquisition();
  expectInvalid([&] { be::HARDIModel(p, {}, {}); }, "no gradient table");
  expectInvalid([&] { be::HARDIModel(p, a.bvalues, std::vector<V3>(a.directions.begin(), a.directions.end() - 1)); },
    "61 b-values but 60 gradient directions");
  {
    // No b0.
    Acquisition n = a;
    n.bvalues.erase(n.bvalues.begin());
    n.directions.erase(n.directions.begin());
    expectInvalid([&] { be::HARDIModel(p, n.bvalues, n.directions); }, "no b0");
  }
  {
    // Only b0.
    std::vector<double> bv(5, 0.0);
    std::vector<V3> dv(5, V3{ 0, 0, 0 });
    expectInvalid([&] { be::HARDIModel(p, bv, dv); }, "no diffusion-weighted");
  }
  // Fewer directions than the 28 coefficients of order 6.
  const auto few = acquisition(20);
  expectInvalid([&] { be::HARDIModel(p, few.bvalues, few.directions); }, "fewer than the 28 coefficients");
  {
    // 60 volumes but only 20 distinct axes (each repeated, once negated): rank-deficient.
    Acquisition r = acquisition(20);
    for (int i = 1; i <= 20; ++i) {
      const V3 g = r.directions[size_t(i)];
      r.bvalues.push_back(3000);
      r.directions.push_back(g);
      r.bvalues.push_back(3000);
      r.directions.push_back({ -g[0], -g[1], -g[2] });
    }
    expectInvalid([&] { be::HARDIModel(p, r.bvalues, r.directions); }, "do not determine");
  }
  {
    Acquisition n = a;
    n.directions[5] = { 0.5, 0, 0 };
    expectInvalid([&] { be::HARDIModel(p, n.bvalues, n.directions); }, "volume 5");
    n.directions[5] = { std::nan(""), 0, 0 };
    expectInvalid([&] { be::HARDIModel(p, n.bvalues, n.directions); }, "volume 5");
  }
  {
    Acquisition n = a;
    n.bvalues[7] = -1000;
    expectInvalid([&] { be::HARDIModel(p, n.bvalues, n.directions); }, "volume 7");
    n.bvalues[7] = std::numeric_limits<double>::quiet_NaN();
    expectInvalid([&] { be::HARDIModel(p, n.bvalues, n.directions); }, "volume 7");
  }
  // b0 rows may carry any direction (zero, or a scanner's leftover vector).
  {
    Acquisition n = a;
    n.directions[0] = { 0.3, 0.3, 0.3 };
    EXPECT_NO_THROW(be::HARDIModel(p, n.bvalues, n.directions));
  }
  // Random tables: either std::invalid_argument or a model whose outputs are finite.
  std::mt19937 rng(17);
  std::uniform_int_distribution<int> count(0, 90), pick(0, 9), rare(0, 199);
  std::normal_distribution<double> g;
  int built = 0;
  be::HARDIModelParams q;
  q.sphereSubdivisions = 2; // quick to build
  for (int t = 0; t < 300; ++t) {
    const int nvol = count(rng);
    std::vector<double> bv;
    std::vector<V3> dv;
    for (int i = 0; i < nvol; ++i) {
      const int k = pick(rng), defect = rare(rng);
      bv.push_back(defect == 0 ? -5.0 : defect == 1 ? std::nan("") : k == 0 ? 0.0 : k < 4 ? 1000.0 : 3000.0);
      V3 d = unit({ g(rng), g(rng), g(rng) });
      if (defect == 2)
        d = { d[0] * 1.5, d[1], d[2] };
      dv.push_back(d);
    }
    try {
      const be::HARDIModel model(q, bv, dv);
      ++built;
      be::HARDIModel::Workspace ws(model);
      std::vector<float> s(static_cast<size_t>(nvol));
      std::uniform_real_distribution<float> u(-1.0f, 100.0f);
      for (float& v : s)
        v = u(rng);
      be::VoxelResult r;
      model.fitVoxel(s.data(), ws, r);
      expectAllFinite(r);
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("HARDIModel: "), std::string::npos) << e.what();
    }
  }
  EXPECT_GT(built, 30);
  EXPECT_LT(built, 270);
}

TEST(HARDIModel, BadParametersThrow) {
  const auto a = acquisition();
  auto with = [&](void (*mutate)(be::HARDIModelParams&)) {
    return [&a, mutate] {
      be::HARDIModelParams p;
      mutate(p);
      be::HARDIModel(p, a.bvalues, a.directions);
    };
  };
  expectInvalid(with([](be::HARDIModelParams& p) { p.shOrder = 5; }), "shOrder");
  expectInvalid(with([](be::HARDIModelParams& p) { p.shOrder = 0; }), "shOrder");
  expectInvalid(with([](be::HARDIModelParams& p) { p.shOrder = 10; }), "shOrder");
  expectInvalid(with([](be::HARDIModelParams& p) { p.lambda = -1; }), "lambda");
  expectInvalid(with([](be::HARDIModelParams& p) { p.lambda = std::nan(""); }), "lambda");
  expectInvalid(with([](be::HARDIModelParams& p) { p.minSeparationAngle = 95; }), "minSeparationAngle");
  expectInvalid(with([](be::HARDIModelParams& p) { p.relativePeakThreshold = 1.5; }), "relativePeakThreshold");
  expectInvalid(with([](be::HARDIModelParams& p) { p.maxPeaks = 4; }), "maxPeaks");
  expectInvalid(with([](be::HARDIModelParams& p) { p.maxPeaks = 0; }), "maxPeaks");
  expectInvalid(with([](be::HARDIModelParams& p) { p.ismiGFAThreshold = 0; }), "ismiGFAThreshold");
  expectInvalid(with([](be::HARDIModelParams& p) { p.ismiMultipleRatio = 1.5; }), "ismiMultipleRatio");
  expectInvalid(with([](be::HARDIModelParams& p) { p.minSignal = 0; }), "minSignal");
  expectInvalid(with([](be::HARDIModelParams& p) { p.csaClipMax = 1; }), "csaClipMax");
  expectInvalid(with([](be::HARDIModelParams& p) { p.sphereSubdivisions = 9; }), "sphereSubdivisions");
  expectInvalid(with([](be::HARDIModelParams& p) { p.shellBValue = 1000; }), "no shell at b = 1000");
  // Every even order 2..8 works.
  for (int order : { 2, 4, 6, 8 }) {
    be::HARDIModelParams p;
    p.shOrder = order;
    EXPECT_EQ(be::HARDIModel(p, a.bvalues, a.directions).numCoefficients(), be::shCoefficientCount(order));
  }
}

TEST(HARDIModel, BadVoxelsAreMaskedNeverNaN) {
  const auto a = acquisition();
  const be::HARDIModel model(be::HARDIModelParams{}, a.bvalues, a.directions);
  be::HARDIModel::Workspace ws(model);
  be::VoxelResult r;
  const auto good = voxel(a, { { 1, 0, 0 } });

  auto s = good;
  s[10] = std::numeric_limits<float>::quiet_NaN();
  model.fitVoxel(s.data(), ws, r);
  expectMasked(r, be::VoxelStatus::NonFinite);
  s = good;
  s[0] = std::numeric_limits<float>::infinity();
  model.fitVoxel(s.data(), ws, r);
  expectMasked(r, be::VoxelStatus::NonFinite);

  std::vector<float> zero(good.size(), 0.0f);
  model.fitVoxel(zero.data(), ws, r);
  expectMasked(r, be::VoxelStatus::NoB0Signal);
  s = good;
  s[0] = 0; // b0 missing in this voxel
  model.fitVoxel(s.data(), ws, r);
  expectMasked(r, be::VoxelStatus::NoB0Signal);

  s = good;
  s[20] = -3;
  model.fitVoxel(s.data(), ws, r);
  expectMasked(r, be::VoxelStatus::NegativeSignal);
  {
    // DIPY's behaviour on request: negative values clipped to minSignal.
    be::HARDIModelParams p;
    p.maskNegativeSignal = false;
    const be::HARDIModel clip(p, a.bvalues, a.directions);
    be::HARDIModel::Workspace wc(clip);
    clip.fitVoxel(s.data(), wc, r);
    EXPECT_TRUE(r.valid);
    expectAllFinite(r);
    EXPECT_EQ(r.peakCount, 1);
  }

  // Degenerate but legal voxels: valid, finite.
  std::vector<float> flat(good.size(), 0.0f);
  flat[0] = 100; // b0 only, no diffusion-weighted signal
  model.fitVoxel(flat.data(), ws, r);
  EXPECT_TRUE(r.valid);
  expectAllFinite(r);
  EXPECT_EQ(r.ismi, 0);
  std::vector<float> huge(good.size(), 3e38f);
  model.fitVoxel(huge.data(), ws, r);
  EXPECT_TRUE(r.valid);
  expectAllFinite(r);
  std::vector<float> tiny(good);
  for (float& v : tiny)
    v *= 1e-40f; // denormals
  model.fitVoxel(tiny.data(), ws, r);
  expectAllFinite(r);
  s = good;
  s[30] = 1e6f; // E far above 1
  model.fitVoxel(s.data(), ws, r);
  EXPECT_TRUE(r.valid);
  expectAllFinite(r);
  // Random garbage never gives NaN.
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.0f, 200.0f);
  for (int i = 0; i < 200; ++i) {
    for (float& v : s)
      v = u(rng);
    model.fitVoxel(s.data(), ws, r);
    EXPECT_TRUE(r.valid);
    expectAllFinite(r);
  }

  // SH input.
  std::vector<float> c(size_t(model.numCoefficients()), 0.0f);
  model.fromSH(c.data(), ws, r);
  expectMasked(r, be::VoxelStatus::ZeroODF);
  c[3] = std::numeric_limits<float>::quiet_NaN();
  model.fromSH(c.data(), ws, r);
  expectMasked(r, be::VoxelStatus::NonFinite);
  std::fill(c.begin(), c.end(), 3e38f); // ODF values beyond float range
  model.fromSH(c.data(), ws, r);
  expectMasked(r, be::VoxelStatus::NonFinite);
  std::fill(c.begin(), c.end(), 1e20f);
  model.fromSH(c.data(), ws, r);
  EXPECT_TRUE(r.valid);
  expectAllFinite(r);
  std::fill(c.begin(), c.end(), -1.0f); // a negative ODF: no peaks, no NaN
  model.fromSH(c.data(), ws, r);
  expectAllFinite(r);

  // Misuse is an error, not a crash.
  const be::HARDIModel other(be::HARDIModelParams{}, a.bvalues, a.directions);
  be::HARDIModel::Workspace wo(other);
  EXPECT_THROW(model.fitVoxel(good.data(), wo, r), std::invalid_argument);
  const be::HARDIModel shOnly{ be::HARDIModelParams{} };
  be::HARDIModel::Workspace wsh(shOnly);
  EXPECT_THROW(shOnly.fitVoxel(good.data(), wsh, r), std::logic_error);
}

TEST(HARDIModel, ShellSelection) {
  // b0, 60 directions at 1000 and 64 at 3000 (b-values jittered like a scanner's).
  Acquisition a = acquisition(60, 1000, 2);
  for (size_t i = 2; i < a.bvalues.size(); ++i)
    a.bvalues[i] += double(i % 3) * 5 - 5;
  for (const V3& g : be::hemisphereDirections(64)) {
    a.bvalues.push_back(3005);
    a.directions.push_back(g);
  }
  a.bvalues.push_back(20); // b = 20 counts as b0
  a.directions.push_back({ 0, 0, 0 });
  be::HARDIModelParams p;
  const be::HARDIModel automatic(p, a.bvalues, a.directions);
  EXPECT_NEAR(automatic.shellBValue(), 3005, 1e-9); // more directions
  EXPECT_EQ(automatic.shellVolumes().size(), 64u);
  EXPECT_EQ(automatic.b0Volumes().size(), 3u);
  p.shellBValue = 1000;
  const be::HARDIModel chosen(p, a.bvalues, a.directions);
  EXPECT_NEAR(chosen.shellBValue(), 1000, 5);
  EXPECT_EQ(chosen.shellVolumes().size(), 60u);
  // The fit only uses its shell: a NaN in the other one is ignored.
  std::vector<float> s(a.bvalues.size(), 50.0f);
  s[0] = s[1] = s.back() = 100.0f;
  s[70] = std::numeric_limits<float>::quiet_NaN(); // in the b = 3000 shell
  be::HARDIModel::Workspace ws(chosen);
  be::VoxelResult r;
  chosen.fitVoxel(s.data(), ws, r);
  EXPECT_TRUE(r.valid);
}

TEST(HARDIModel, QballVariant) {
  // csa = false: Descoteaux 2007 Q-ball; the same peaks for a crossing, a lower-contrast ODF.
  const auto a = acquisition();
  be::HARDIModelParams p;
  p.csa = false;
  const be::HARDIModel model(p, a.bvalues, a.directions);
  be::HARDIModel::Workspace ws(model);
  be::VoxelResult r;
  model.fitVoxel(voxel(a, { { 1, 0, 0 }, { 0, 1, 0 } }).data(), ws, r);
  ASSERT_TRUE(r.valid);
  ASSERT_EQ(r.peakCount, 2);
  EXPECT_LT(std::min(axialAngleDeg(peak(r, 0), { 1, 0, 0 }), axialAngleDeg(peak(r, 0), { 0, 1, 0 })), 1.0);
}
