// Overlap-corrected FOD peaks (be/PeakFit.h, HARDIModel step 4'): synthetic FODs made of two
// kernels at known directions, with and without noise, and noisy two-tensor voxels through the
// whole CSD pipeline; the fitted directions against the plain (Newton-refined) maxima.
#include "be/GradientTable.h"
#include "be/HARDIModel.h"
#include "be/PeakFit.h"
#include "be/Phantom.h"
#include "be/SingleFiberResponse.h"
#include "be/SphericalHarmonics.h"

#include "DiffusionFixtures.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <vector>

namespace {

using namespace dfix;
be::HARDIModelParams csdParams(bool fit) {
  be::HARDIModelParams p;
  p.shOrder = 8;
  p.csd = true;
  p.csdResponse = be::tensorResponse(3000, kEvals[0], kEvals[1], 8);
  p.peakOverlapFit = fit;
  return p;
}

/// Mean error of the two peaks matched to the two truths (the better of the two pairings);
/// -1 when fewer than 2 peaks.
double pairError(const be::VoxelResult& r, const V3& t1, const V3& t2) {
  if (r.peakCount < 2)
    return -1;
  const double a = axialAngleDeg(peak(r, 0), t1) + axialAngleDeg(peak(r, 1), t2);
  const double b = axialAngleDeg(peak(r, 0), t2) + axialAngleDeg(peak(r, 1), t1);
  return 0.5 * std::min(a, b);
}

/// FOD coefficients of sum_i w_i K(u . d_i): f_lm = sum_i w_i a_l Y_lm(d_i).
std::vector<float> kernelMixture(const be::KernelPeakFit& fit, const std::vector<V3>& d, const std::vector<double>& w) {
  const int L = fit.lmax(), c = be::shCoefficientCount(L);
  std::vector<double> y(size_t(c), 0.0), f(size_t(c), 0.0);
  for (size_t i = 0; i < d.size(); ++i) {
    const double u[3] = { d[i][0], d[i][1], d[i][2] };
    be::shEvaluateMRtrix(L, u, y.data());
    for (int l = 0; l <= L; l += 2)
      for (int m = -l; m <= l; ++m) {
        const size_t j = size_t(l * (l + 1) / 2 + m);
        f[j] += w[i] * fit.kernel()[size_t(l / 2)] * y[j];
      }
  }
  return std::vector<float>(f.begin(), f.end());
}

TEST(PeakFit, BasisMatchesTheLibrary) {
  std::mt19937 rng(1);
  std::normal_distribution<double> g;
  std::vector<double> ref, ours(45);
  for (int i = 0; i < 50; ++i) {
    const V3 u = unit({ g(rng), g(rng), g(rng) });
    for (int L : { 2, 4, 6, 8 }) {
      be::shEvaluateDirection(be::SHBasis::MRtrix, L, u[0], u[1], u[2], ref);
      be::shEvaluateMRtrix(L, u.data(), ours.data());
      for (size_t j = 0; j < ref.size(); ++j)
        ASSERT_NEAR(ours[j], ref[j], 1e-12) << L << " " << j;
    }
  }
  const double pole[3] = { 0, 0, 1 };
  be::shEvaluateMRtrix(8, pole, ours.data());
  be::shEvaluateDirection(be::SHBasis::MRtrix, 8, 0, 0, 1, ref);
  for (size_t j = 0; j < ref.size(); ++j)
    ASSERT_NEAR(ours[j], ref[j], 1e-12);
}

TEST(PeakFit, TheKernelIsTheModelsSingleFibreFOD) {
  const auto a = acquisition();
  const be::HARDIModel model(csdParams(true), a.bvalues, a.directions);
  ASSERT_FALSE(model.peakFit().empty());
  const be::KernelPeakFit& k = model.peakFit();
  // A sharp lobe: largest on the axis, falls to a small fraction at 45 degrees.
  EXPECT_GT(k.kernelValue(1.0), 0);
  EXPECT_LT(std::abs(k.kernelValue(std::cos(kPi / 4))), 0.2 * k.kernelValue(1.0));
  // Noise-free single fibre through the model: its FOD is the kernel at the fibre's axis.
  be::HARDIModel::Workspace ws(model);
  be::VoxelResult r;
  const V3 f = unit({ 0.3, -0.5, 0.8 });
  std::vector<float> s;
  for (size_t i = 0; i < a.bvalues.size(); ++i)
    s.push_back(float(be::multiTensorSignal(1, a.bvalues[i], a.directions[i], { f }, { 1.0 }, kEvals, 0.0, 0.8e-3)));
  model.fitVoxel(s.data(), ws, r);
  const std::vector<float> mix = kernelMixture(k, { f }, { 1.0 });
  double num = 0, den = 0;
  for (int j = 0; j < model.numCoefficients(); ++j) {
    num += (double(r.sh[size_t(j)]) - mix[size_t(j)]) * (double(r.sh[size_t(j)]) - mix[size_t(j)]);
    den += double(mix[size_t(j)]) * mix[size_t(j)];
  }
  EXPECT_LT(std::sqrt(num / den), 0.02);
  // Not offered without CSD or when switched off.
  EXPECT_TRUE(be::HARDIModel(csdParams(false), a.bvalues, a.directions).peakFit().empty());
  be::HARDIModelParams csa;
  csa.shOrder = 8;
  EXPECT_TRUE(be::HARDIModel(csa, a.bvalues, a.directions).peakFit().empty());
}

/// The same CSD model without and with the peak fit, on the default acquisition, with a
/// workspace and a result each.
struct PlainAndFitted {
  const Acquisition a = acquisition();
  const be::HARDIModel plain{ csdParams(false), a.bvalues, a.directions };
  const be::HARDIModel fitted{ csdParams(true), a.bvalues, a.directions };
  be::HARDIModel::Workspace wp{ plain }, wf{ fitted };
  be::VoxelResult rp, rf;
};

TEST(PeakFit, TwoKernelsAtKnownDirectionsNoiseFree) {
  // FODs made of two kernels, 30-90 degrees apart, weights 1:1 and 1:0.6: the fit recovers the
  // directions to rounding, the maxima are pulled towards each other.
  PlainAndFitted pf;
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  for (double angle : { 30.0, 40.0, 45.0, 50.0, 60.0, 75.0, 90.0 }) {
    for (double w2 : { 1.0, 0.6 }) {
      double worstPlain = 0, worstFit = 0;
      int both = 0;
      for (int i = 0; i < 10; ++i) {
        const V3 d1 = unit({ g(rng), g(rng), g(rng) });
        const V3 d2 = rotateTowards(d1, unit({ g(rng), g(rng), g(rng) }), angle);
        const std::vector<float> f = kernelMixture(pf.fitted.peakFit(), { d1, d2 }, { 1.0, w2 });
        pf.plain.fromSH(f.data(), pf.wp, pf.rp);
        pf.fitted.fromSH(f.data(), pf.wf, pf.rf);
        if (pf.rp.peakCount < 2) {
          EXPECT_EQ(pf.rf.peakCount, pf.rp.peakCount); // merged lobes are left as they are
          continue;
        }
        ++both;
        ASSERT_EQ(pf.rf.peakCount, 2);
        worstPlain = std::max(worstPlain, pairError(pf.rp, d1, d2));
        worstFit = std::max(worstFit, pairError(pf.rf, d1, d2));
      }
      std::printf("  %2.0f deg, w2 %.1f: %d of 10 with 2 maxima; worst pair error maxima %.3f, fit %.5f deg\n",
        angle, w2, both, worstPlain, worstFit);
      if (angle >= 45)
        EXPECT_EQ(both, 10) << angle;
      if (both > 0) {
        EXPECT_LT(worstFit, 0.01) << angle;
        if (angle <= 60)
          EXPECT_GT(worstPlain, 10 * worstFit + 0.1) << angle; // the maxima are measurably biased
      }
    }
  }
}

TEST(PeakFit, TwoKernelsWithNoiseAreCloserThanTheMaxima) {
  // The same mixtures plus noise as an unconstrained deconvolution leaves it: white in the
  // signal's coefficients, divided by the response's k_l, so band l has sd sigma k_0 / k_l
  // (sigma: 0.1% of the kernel's l = 0 coefficient; the maxima are then ~3 degrees off). The
  // fit's band weights (omega_l = k_l / k_0) discount the noisy high bands, the maxima cannot:
  // over many draws the fitted directions are much closer to the truth at every angle.
  PlainAndFitted pf;
  std::mt19937 rng(11);
  std::normal_distribution<double> g;
  const std::vector<double> resp = csdParams(true).csdResponse;
  const double kSigma = 1e-3;
  std::vector<double> sd;
  for (int l = 0; l <= 8; l += 2)
    for (int m = -l; m <= l; ++m)
      sd.push_back(kSigma * pf.fitted.peakFit().kernel()[0] * std::abs(resp[0] / resp[size_t(l / 2)]) *
        std::sqrt((2.0 * l + 1.0)));
  for (double angle : { 45.0, 60.0, 90.0 }) {
    double sumPlain = 0, sumFit = 0;
    int n = 0;
    for (int i = 0; i < 300; ++i) {
      const V3 d1 = unit({ g(rng), g(rng), g(rng) });
      const V3 d2 = rotateTowards(d1, unit({ g(rng), g(rng), g(rng) }), angle);
      std::vector<float> f = kernelMixture(pf.fitted.peakFit(), { d1, d2 }, { 1.0, 0.8 });
      for (size_t j = 0; j < f.size(); ++j)
        f[j] += float(sd[j] * g(rng));
      pf.plain.fromSH(f.data(), pf.wp, pf.rp);
      pf.fitted.fromSH(f.data(), pf.wf, pf.rf);
      const double ep = pairError(pf.rp, d1, d2), ef = pairError(pf.rf, d1, d2);
      if (ep < 0 || ef < 0)
        continue;
      ++n;
      sumPlain += ep;
      sumFit += ef;
    }
    std::printf("  %2.0f deg, coefficient noise: mean pair error maxima %.3f, fit %.3f deg (%d voxels)\n", angle,
      sumPlain / n, sumFit / n, n);
    ASSERT_GT(n, 200);
    EXPECT_LT(sumFit, 0.5 * sumPlain) << angle;
  }
}

struct CrossingScores {
  double plain = 0, fit = 0; ///< mean pair error, degrees
  int n = 0;
};

CrossingScores noisyCrossings(double angle, double snr, int voxels, unsigned seed) {
  PlainAndFitted pf;
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  CrossingScores s;
  std::vector<float> sig(pf.a.bvalues.size());
  for (int i = 0; i < voxels; ++i) {
    const V3 d1 = unit({ g(rng), g(rng), g(rng) });
    const V3 d2 = rotateTowards(d1, unit({ g(rng), g(rng), g(rng) }), angle);
    for (size_t k = 0; k < sig.size(); ++k) {
      const double clean = be::multiTensorSignal(100, pf.a.bvalues[k], pf.a.directions[k], { d1, d2 }, { 0.5, 0.5 }, kEvals,
        0.0, 0.8e-3);
      const double sd = 100.0 / snr;
      sig[k] = float(std::hypot(clean + sd * g(rng), sd * g(rng)));
    }
    pf.plain.fitVoxel(sig.data(), pf.wp, pf.rp);
    pf.fitted.fitVoxel(sig.data(), pf.wf, pf.rf);
    const double ep = pairError(pf.rp, d1, d2), ef = pairError(pf.rf, d1, d2);
    if (ep < 0 || ef < 0)
      continue;
    ++s.n;
    s.plain += ep;
    s.fit += ef;
  }
  s.plain /= std::max(1, s.n);
  s.fit /= std::max(1, s.n);
  return s;
}

TEST(PeakFit, NoisyTwoTensorCrossingsThroughCSD) {
  // Two equal tensors (1.7/0.3 um^2/ms, b = 3000, 60 directions), Rician noise: the whole CSD
  // pipeline with and without the fit, on the same signals.
  for (double snr : { 20.0, 30.0 })
    for (double angle : { 45.0, 60.0, 90.0 }) {
      const CrossingScores s = noisyCrossings(angle, snr, 300, 3);
      std::printf("  %2.0f deg, SNR %2.0f: mean pair error maxima %.3f, fit %.3f deg (%d voxels with 2 peaks)\n",
        angle, snr, s.plain, s.fit, s.n);
      ASSERT_GT(s.n, 100);
      if (angle <= 60)
        EXPECT_LT(s.fit, s.plain) << angle << " " << snr;
      else
        EXPECT_LT(s.fit, 1.05 * s.plain) << angle << " " << snr;
    }
}

TEST(PeakFit, SingleFibresDoNotChange) {
  // Single-fibre voxels at SNR 20: the fit only runs with two or more peaks, so voxels with one
  // are identical, and the rare spurious second lobe changes the main direction little.
  PlainAndFitted pf;
  std::mt19937 rng(13);
  std::normal_distribution<double> g;
  std::vector<float> sig(pf.a.bvalues.size());
  double sumPlain = 0, sumFit = 0;
  int multi = 0;
  const int n = 400;
  for (int i = 0; i < n; ++i) {
    const V3 d = unit({ g(rng), g(rng), g(rng) });
    for (size_t k = 0; k < sig.size(); ++k) {
      const double clean = be::multiTensorSignal(100, pf.a.bvalues[k], pf.a.directions[k], { d }, { 1.0 }, kEvals, 0.0, 0.8e-3);
      sig[k] = float(std::hypot(clean + 5 * g(rng), 5 * g(rng)));
    }
    pf.plain.fitVoxel(sig.data(), pf.wp, pf.rp);
    pf.fitted.fitVoxel(sig.data(), pf.wf, pf.rf);
    ASSERT_EQ(pf.rp.peakCount, pf.rf.peakCount);
    if (pf.rp.peakCount == 1) {
      EXPECT_EQ(peak(pf.rp, 0), peak(pf.rf, 0));
      EXPECT_EQ(pf.rp.peakValues[0], pf.rf.peakValues[0]);
    } else {
      ++multi;
    }
    sumPlain += axialAngleDeg(peak(pf.rp, 0), d);
    sumFit += axialAngleDeg(peak(pf.rf, 0), d);
  }
  std::printf("  single fibres, SNR 20: mean error maxima %.3f, fit %.3f deg; %d of %d with > 1 peak\n",
    sumPlain / n, sumFit / n, multi, n);
  EXPECT_LT(std::abs(sumFit - sumPlain) / n, 0.1);
}

TEST(PeakFit, RefusesFitsThatAreNotSeparatePopulations) {
  const auto a = acquisition();
  const be::HARDIModel model(csdParams(true), a.bvalues, a.directions);
  const be::KernelPeakFit& k = model.peakFit();
  // One kernel, started as two directions 30 degrees apart: the second weight vanishes or the
  // two directions meet: refused, directions untouched.
  const V3 d = unit({ 0.2, 0.4, 0.9 });
  const std::vector<float> f1 = kernelMixture(k, { d }, { 1.0 });
  std::vector<double> c(f1.begin(), f1.end());
  const V3 e = rotateTowards(d, { 1, 0, 0 }, 30);
  double dirs[2][3] = { { d[0], d[1], d[2] }, { e[0], e[1], e[2] } };
  EXPECT_FALSE(k.fit(c.data(), 2, dirs));
  EXPECT_EQ(dirs[1][0], e[0]);
  // Zero and non-finite coefficients.
  std::vector<double> zero(c.size(), 0.0);
  EXPECT_FALSE(k.fit(zero.data(), 2, dirs));
  std::vector<double> bad = c;
  bad[3] = std::nan("");
  EXPECT_FALSE(k.fit(bad.data(), 2, dirs));
  EXPECT_FALSE(k.fit(c.data(), 4, dirs));
  // One kernel fitted with one: the exact axis, the weight 1.
  double one[1][3] = { { e[0], e[1], e[2] } };
  double w = 0;
  const V3 start = rotateTowards(d, { 1, 0, 0 }, 5);
  one[0][0] = start[0];
  one[0][1] = start[1];
  one[0][2] = start[2];
  ASSERT_TRUE(k.fit(c.data(), 1, one, &w));
  EXPECT_LT(axialAngleDeg({ one[0][0], one[0][1], one[0][2] }, d), 1e-4);
  EXPECT_NEAR(w, 1.0, 1e-4);
  // Bad construction.
  EXPECT_THROW(be::KernelPeakFit(7, k.kernel()), std::invalid_argument);
  EXPECT_THROW(be::KernelPeakFit(8, { 1.0, 1.0 }), std::invalid_argument);
  EXPECT_THROW(be::KernelPeakFit(8, { 1.0, 0, 0, 0, 0 }), std::invalid_argument);
}

} // namespace
