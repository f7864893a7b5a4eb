// Constrained spherical deconvolution (be::HARDIModel with csd) and the single-fibre response
// (be::estimateResponse): noise-free multi-tensor voxels and phantoms with known truth, bad
// input. The comparison with MRtrix3 and DIPY is Testing/Python/check_csd_peers.py
// (test csd_matches_peers).
#include "be/GradientTable.h"
#include "be/HARDIModel.h"
#include "be/Phantom.h"
#include "be/SingleFiberResponse.h"
#include "be/SphereMesh.h"
#include "be/SphericalHarmonics.h"

#include "DiffusionFixtures.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using namespace dfix;
std::vector<float> voxel(const Acquisition& a, const std::vector<V3>& fibres) {
  std::vector<double> f(fibres.size(), fibres.empty() ? 0.0 : 1.0 / double(fibres.size()));
  std::vector<float> s;
  for (size_t i = 0; i < a.bvalues.size(); ++i)
    s.push_back(float(be::multiTensorSignal(100, a.bvalues[i], a.directions[i], fibres, f, kEvals,
      fibres.empty() ? 1.0 : 0.0, 0.8e-3)));
  return s;
}
be::HARDIModelParams csdParams(double b = 3000) {
  be::HARDIModelParams p;
  p.shOrder = 8;
  p.csd = true;
  p.csdResponse = be::tensorResponse(b, kEvals[0], kEvals[1], 8);
  return p;
}
template <typename E, typename F>
void expectThrowMentioning(F&& f, const std::string& fragment) {
  try {
    f();
    ADD_FAILURE() << "no exception (expected one mentioning '" << fragment << "')";
  } catch (const E& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

} // namespace

TEST(CSDResponse, TensorResponseReproducesTheSignal) {
  be::SingleFiberResponse r;
  r.coefficients = be::tensorResponse(3000, kEvals[0], kEvals[1], 8);
  ASSERT_EQ(r.coefficients.size(), 5u);
  double worst = 0;
  for (int i = 0; i <= 90; ++i) {
    const double t = i * kPi / 180;
    const double c = std::cos(t);
    const double e = std::exp(-3000 * (kEvals[0] * c * c + kEvals[1] * (1 - c * c)));
    worst = std::max(worst, std::abs(r.value(t) - e));
  }
  // Order-8 truncation of a smooth function of peak value 0.41 (e^-0.9).
  EXPECT_LT(worst, 5e-3);
  // l = 0: the mean over the sphere times sqrt(4 pi), by a brute-force sum.
  double mean = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double c = -1 + (i + 0.5) * 2.0 / n;
    mean += std::exp(-3000 * (kEvals[0] * c * c + kEvals[1] * (1 - c * c))) / n;
  }
  EXPECT_NEAR(r.coefficients[0], mean * std::sqrt(4 * kPi), 1e-7);
}

TEST(CSDResponse, EstimatedFromTheNoiseFreePhantomIsTheFibreTensor) {
  be::PhantomParams pp;
  pp.crossingAngle = 60;
  pp.snr = 0;
  const be::PhantomData d = be::makePhantom(pp);
  be::HARDIModelParams mp;
  mp.shOrder = 8;
  const be::HARDIModel model(mp, d.bvalues, d.directions);
  const be::SingleFiberResponse r = be::estimateResponse(model, d.signal.data(), d.numVoxels(), nullptr, {});
  const std::vector<double> truth = be::tensorResponse(3000, kEvals[0], kEvals[1], 8);
  EXPECT_EQ(r.voxels, 300u);
  EXPECT_GT(r.candidates, 300u);
  EXPECT_NEAR(r.meanFA, 0.8, 0.01);
  EXPECT_NEAR(r.meanS0, 100, 1e-3);
  EXPECT_NEAR(r.eigenvalues[0], kEvals[0], 1e-6);
  EXPECT_NEAR(r.eigenvalues[1], kEvals[1], 1e-6);
  for (size_t l = 0; l < truth.size(); ++l)
    EXPECT_NEAR(r.coefficients[l], truth[l], 2e-3 * std::abs(truth[0])) << "l = " << 2 * l;
  // A mask that leaves out every bundle leaves no anisotropic voxel.
  std::vector<uint8_t> mask(d.numVoxels());
  for (size_t v = 0; v < mask.size(); ++v)
    mask[v] = d.fiberCount[v] == 0;
  expectThrowMentioning<std::runtime_error>(
    [&] { be::estimateResponse(model, d.signal.data(), d.numVoxels(), mask.data(), {}); }, "give the response");
}

TEST(CSDResponse, TooFewAnisotropicVoxelsIsAClearError) {
  const auto a = acquisition();
  be::HARDIModelParams mp;
  const be::HARDIModel model(mp, a.bvalues, a.directions);
  std::vector<float> signal;
  for (int v = 0; v < 50; ++v) {
    const auto s = voxel(a, v < 5 ? std::vector<V3>{ { 1, 0, 0 } } : std::vector<V3>{});
    signal.insert(signal.end(), s.begin(), s.end());
  }
  signal[10 * a.bvalues.size() + 3] = std::numeric_limits<float>::quiet_NaN(); // skipped, no crash
  expectThrowMentioning<std::runtime_error>(
    [&] { be::estimateResponse(model, signal.data(), 50, nullptr, {}); }, "only 5 voxel(s) with tensor FA >= 0.7");
  be::ResponseParams rp;
  rp.minVoxels = 5;
  const auto r = be::estimateResponse(model, signal.data(), 50, nullptr, rp);
  EXPECT_EQ(r.voxels, 5u);
  rp.faThreshold = 1.5;
  expectThrowMentioning<std::invalid_argument>([&] { be::estimateResponse(model, signal.data(), 50, nullptr, rp); },
    "faThreshold");
}

TEST(CSD, SingleFibresAndCrossingsOnNoiseFreeVoxels) {
  const auto a = acquisition();
  const be::HARDIModel model(csdParams(), a.bvalues, a.directions);
  be::HARDIModel::Workspace ws(model);
  be::VoxelResult r;
  std::mt19937 rng(5);
  std::normal_distribution<double> g;
  double worstSingle = 0;
  for (int i = 0; i < 20; ++i) {
    const V3 f = unit({ g(rng), g(rng), g(rng) });
    model.fitVoxel(voxel(a, { f }).data(), ws, r);
    ASSERT_TRUE(r.valid);
    EXPECT_EQ(r.peakCount, 1);
    EXPECT_EQ(r.ismi, 1);
    worstSingle = std::max(worstSingle, axialAngleDeg(peak(r, 0), f));
  }
  EXPECT_LT(worstSingle, 0.1);
  for (double angle : { 90.0, 60.0, 45.0 }) {
    double worst = 0;
    for (int i = 0; i < 20; ++i) {
      const V3 f1 = unit({ g(rng), g(rng), g(rng) });
      const V3 f2 = rotateTowards(f1, unit({ g(rng), g(rng), g(rng) }), angle);
      model.fitVoxel(voxel(a, { f1, f2 }).data(), ws, r);
      ASSERT_TRUE(r.valid);
      ASSERT_EQ(r.peakCount, 2) << angle;
      EXPECT_EQ(r.ismi, 2) << angle;
      const double e1 = std::max(axialAngleDeg(peak(r, 0), f1), axialAngleDeg(peak(r, 1), f2));
      const double e2 = std::max(axialAngleDeg(peak(r, 0), f2), axialAngleDeg(peak(r, 1), f1));
      worst = std::max(worst, std::min(e1, e2));
    }
    // The order-8 FOD of a 45-degree crossing still pulls its lobes slightly together.
    EXPECT_LT(worst, angle == 45 ? 2.5 : 1.0) << angle;
  }
  // Isotropic voxel: no direction, isotropic class.
  model.fitVoxel(voxel(a, {}).data(), ws, r);
  EXPECT_TRUE(r.valid);
  EXPECT_EQ(r.ismi, 0);
  EXPECT_LT(r.gfa, 0.01f);
}

TEST(CSD, TheConstraintKeepsTheFODNonNegative) {
  // Noisy crossings: the plain least-squares deconvolution has large negative lobes; CSD's
  // FOD, checked on a sphere 8x denser than its constraint set, stays near zero or above.
  const auto a = acquisition();
  const be::HARDIModel model(csdParams(), a.bvalues, a.directions);
  be::HARDIModel::Workspace ws(model);
  be::VoxelResult r;
  const be::SphereMesh dense = be::SphereMesh::icosphere(5);
  std::mt19937 rng(9);
  std::normal_distribution<double> g;
  double worstConstrained = 0, worstPlain = 0;
  const std::vector<double> fit = be::shFitMatrix(be::SHBasis::MRtrix, 8,
    std::vector<std::array<double, 3>>(a.directions.begin() + 1, a.directions.end()));
  const std::vector<double>& resp = model.params().csdResponse;
  for (int i = 0; i < 20; ++i) {
    const V3 f1 = unit({ g(rng), g(rng), g(rng) });
    std::vector<float> s = voxel(a, { f1, rotateTowards(f1, unit({ g(rng), g(rng), g(rng) }), 60) });
    for (size_t k = 1; k < s.size(); ++k) // Rician noise, sigma = 100 / 30
      s[k] = float(std::hypot(s[k] + 100.0 / 30 * g(rng), 100.0 / 30 * g(rng)));
    model.fitVoxel(s.data(), ws, r);
    ASSERT_TRUE(r.valid);
    const std::vector<double> fod = be::shToSphere(be::SHBasis::MRtrix, 8, r.sh.data(), dense.vertices);
    const double mx = *std::max_element(fod.begin(), fod.end());
    worstConstrained = std::min(worstConstrained, *std::min_element(fod.begin(), fod.end()) / mx);
    // Plain least-squares deconvolution of the same signal.
    std::vector<float> plain(45, 0.f);
    for (int l = 0, j = 0; l <= 8; l += 2)
      for (int m = -l; m <= l; ++m, ++j) {
        double c = 0;
        for (size_t k = 1; k < s.size(); ++k)
          c += fit[size_t(j) * (s.size() - 1) + k - 1] * s[k] / s[0];
        plain[size_t(j)] = float(c / (std::sqrt(4 * kPi / (2 * l + 1)) * resp[size_t(l / 2)]));
      }
    const std::vector<double> pf = be::shToSphere(be::SHBasis::MRtrix, 8, plain.data(), dense.vertices);
    worstPlain = std::min(worstPlain, *std::min_element(pf.begin(), pf.end()) / *std::max_element(pf.begin(), pf.end()));
  }
  std::printf("  most negative FOD / max: CSD %.3f, plain deconvolution %.3f\n", worstConstrained, worstPlain);
  // The constraint is a weighted penalty (MRtrix's weight), not a hard bound: small negative
  // values remain, an order of magnitude below the unconstrained ones.
  EXPECT_GT(worstConstrained, -0.25);
  EXPECT_LT(worstPlain, -0.5);
  EXPECT_LT(worstPlain, 4 * worstConstrained);
}

TEST(CSD, BadInputIsRejectedOrMasked) {
  const auto a = acquisition();
  be::HARDIModelParams p = csdParams();
  p.csdResponse.clear();
  expectThrowMentioning<std::invalid_argument>([&] { be::HARDIModel(p, a.bvalues, a.directions); }, "estimateResponse");
  p = csdParams();
  p.csdResponse.resize(3);
  expectThrowMentioning<std::invalid_argument>([&] { be::HARDIModel(p, a.bvalues, a.directions); }, "up to order 8");
  p = csdParams();
  p.csdResponse = { 1.0, 0.2, 0.05, 0, 0 }; // largest along the fibre: not a fibre response
  expectThrowMentioning<std::invalid_argument>([&] { be::HARDIModel(p, a.bvalues, a.directions); },
    "not a single-fibre response");
  p = csdParams();
  p.csdResponse[2] = std::numeric_limits<double>::quiet_NaN();
  expectThrowMentioning<std::invalid_argument>([&] { be::HARDIModel(p, a.bvalues, a.directions); }, "non-finite");
  p = csdParams();
  p.csdLambda = 0;
  expectThrowMentioning<std::invalid_argument>([&] { be::HARDIModel(p, a.bvalues, a.directions); }, "csdLambda");
  // 30 directions cannot carry order 8 (45 coefficients).
  const auto few = acquisition(30);
  expectThrowMentioning<std::invalid_argument>([&] { be::HARDIModel(csdParams(), few.bvalues, few.directions); },
    "use a lower order");
  // Multi-shell data: the shell with the most directions is deconvolved, others ignored.
  Acquisition multi = acquisition(60, 3000);
  for (const V3& gdir : be::hemisphereDirections(20)) {
    multi.bvalues.push_back(1000);
    multi.directions.push_back(gdir);
  }
  const be::HARDIModel mm(csdParams(), multi.bvalues, multi.directions);
  EXPECT_EQ(mm.shellBValue(), 3000);
  EXPECT_EQ(mm.shellVolumes().size(), 60u);

  const be::HARDIModel model(csdParams(), a.bvalues, a.directions);
  be::HARDIModel::Workspace ws(model);
  be::VoxelResult r;
  std::vector<float> s = voxel(a, { { 1, 0, 0 } });
  s[7] = std::numeric_limits<float>::quiet_NaN();
  model.fitVoxel(s.data(), ws, r);
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.status, be::VoxelStatus::NonFinite);
  s[7] = std::numeric_limits<float>::infinity();
  model.fitVoxel(s.data(), ws, r);
  EXPECT_EQ(r.status, be::VoxelStatus::NonFinite);
  for (float v : r.sh)
    EXPECT_EQ(v, 0.f);
  std::vector<float> zero(s.size(), 0.f);
  model.fitVoxel(zero.data(), ws, r);
  EXPECT_EQ(r.status, be::VoxelStatus::NoB0Signal);
  // Huge but finite values give finite outputs.
  std::vector<float> huge = voxel(a, { { 0, 1, 0 } });
  for (float& v : huge)
    v *= 1e30f;
  model.fitVoxel(huge.data(), ws, r);
  for (float v : r.sh)
    EXPECT_TRUE(std::isfinite(v));
  EXPECT_TRUE(std::isfinite(r.gfa));
  if (r.valid)
    EXPECT_LT(axialAngleDeg(peak(r, 0), { 0, 1, 0 }), 0.5);
}

TEST(CSD, PhantomCrossingsAt45DegreesWithTheEstimatedResponse) {
  // The built-in phantom at SNR 60: the full pipeline (estimated response, CSD, peaks).
  be::PhantomParams pp;
  pp.crossingAngle = 45;
  pp.snr = 60;
  pp.dimensions = { 40, 40, 6 };
  const be::PhantomData d = be::makePhantom(pp);
  be::HARDIModelParams mp;
  mp.shOrder = 8;
  const be::HARDIModel base(mp, d.bvalues, d.directions);
  mp.csd = true;
  mp.csdResponse = be::estimateResponse(base, d.signal.data(), d.numVoxels(), nullptr, {}).coefficients;
  const be::HARDIModel model(mp, d.bvalues, d.directions);
  be::HARDIModel::Workspace ws(model);
  be::VoxelResult r;
  size_t n = 0, good = 0;
  const size_t nt = size_t(d.numVolumes);
  for (size_t v = 0; v < d.numVoxels(); ++v) {
    if (!(d.fractions[3 * v] >= 0.3 && d.fractions[3 * v + 1] >= 0.3))
      continue;
    model.fitVoxel(d.signal.data() + v * nt, ws, r);
    ++n;
    bool ok = r.peakCount >= 2;
    for (int b = 0; b < 2 && ok; ++b) {
      const V3 t{ d.trueDirections[9 * v + size_t(3 * b)], d.trueDirections[9 * v + size_t(3 * b + 1)],
        d.trueDirections[9 * v + size_t(3 * b + 2)] };
      double best = 90;
      for (int q = 0; q < r.peakCount; ++q)
        best = std::min(best, axialAngleDeg(peak(r, q), t));
      ok = best <= 5.0;
    }
    good += ok;
  }
  ASSERT_GT(n, 100u);
  std::printf("  45-degree crossings at SNR 60: two peaks within 5 degrees in %zu of %zu voxels\n", good, n);
  EXPECT_GE(double(good) / double(n), 0.9);
}

TEST(CSD, ISMIWithTheCSAThresholdsOnThePhantom) {
  // The same ISMI thresholds as the CSA model (GFA 0.35, ratio 0.6) against the phantom's truth
  // (0 outside the bundles, 1 one bundle, 2 two), 45-degree crossing at b = 3000.
  for (double snr : { 30.0, 20.0 }) {
    be::PhantomParams pp;
    pp.crossingAngle = 45;
    pp.snr = snr;
    pp.dimensions = { 40, 40, 4 };
    const be::PhantomData d = be::makePhantom(pp);
    be::HARDIModelParams mp;
    mp.shOrder = 8;
    const be::HARDIModel base(mp, d.bvalues, d.directions);
    mp.csd = true;
    mp.csdResponse = be::estimateResponse(base, d.signal.data(), d.numVoxels(), nullptr, {}).coefficients;
    const be::HARDIModel model(mp, d.bvalues, d.directions);
    be::HARDIModel::Workspace ws(model);
    be::VoxelResult r;
    size_t right[3] = { 0, 0, 0 }, total[3] = { 0, 0, 0 };
    for (size_t v = 0; v < d.numVoxels(); ++v) {
      model.fitVoxel(d.signal.data() + v * size_t(d.numVolumes), ws, r);
      const int truth = std::min<int>(d.fiberCount[v], 2);
      ++total[truth];
      right[truth] += r.ismi == truth;
    }
    const double all = double(right[0] + right[1] + right[2]) / double(d.numVoxels());
    std::printf("  CSD ISMI, 45 degrees, SNR %g: %.4f (isotropic %.3f, single %.3f, multiple %.3f)\n", snr, all,
      double(right[0]) / total[0], double(right[1]) / total[1], double(right[2]) / total[2]);
    EXPECT_GE(all, snr >= 30 ? 0.98 : 0.93) << snr;
  }
}
