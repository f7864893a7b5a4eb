// Multi-tensor HARDI phantom with ground truth.
//
// Layouts (world mm, centre of the volume = origin, half-widths h = voxelSize*(dims-1)/2, r =
// bundleRadius; a voxel is in a bundle when its centre is within r of the centreline):
//   Crossing          bundle 0 along x, bundle 1 along (cos a, sin a, 0), both through the
//                     origin and across the whole volume.
//   ThreeWayCrossing  as Crossing, plus bundle 2 along z through the origin.
//   Kissing           two circular arcs in z=0, radius R = h_x / sin(a/2), bending apart (+y for
//                     bundle 0, -y for bundle 1); their centrelines pass 0.75 r from the origin,
//                     parallel to x there, and leave the x faces a degrees apart. a = 0 gives two
//                     parallel straight bundles 1.5 r apart.
//   Fanning           bundle 0 is a cone around the x axis with its apex at x = -(1.2 h_x +
//                     voxelSize), just outside the volume, radius r at the origin; direction =
//                     from the apex. Bundle 1 as in Crossing.
// Fibres present in a voxel share it equally (fractions 1, 1/2, 1/3), without an isotropic
// part; voxels outside all bundles are one isotropic tensor (backgroundDiffusivity).
//
// Reproducibility is a feature here: a phantom is identified by its parameters and seed, and
// regression baselines (images, tractograms) are built from it. So every number is computed
// with IEEE-exact operations only (+ - * / sqrt floor ldexp frexp) and hand-written series for
// exp, log, sin and cos, and the noise comes from a hand-written xoshiro256**: libm's
// transcendental functions and <random>'s distributions differ between C libraries. Verified:
// GCC 12 and Clang 14 at -O0/-O2/-O3 -march=native give the same bytes (Phantom.GoldenChecksum).
#include "be/Phantom.h"
#include "be/Tractogram.h"
#include "be/GradientTable.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

// Keep a*b+c as two roundings even where the target has FMA: fused results differ in the
// last bit, and this file promises the same numbers on every platform.
#if defined(__clang__)
#pragma STDC FP_CONTRACT OFF
#elif defined(__GNUC__)
#pragma GCC optimize("fp-contract=off")
#endif

namespace be {
namespace {

using V3 = std::array<double, 3>;

inline double dot(const V3& a, const V3& b) { return (a[0] * b[0] + a[1] * b[1]) + a[2] * b[2]; }

// ---- deterministic elementary functions ----------------------------------------------------

// exp(x) to ~1 ulp: x = k ln2 + r with |r| <= ln2/2 (Cody-Waite split of ln2 so k*ln2Hi is
// exact), Taylor polynomial of degree 13 (truncation < 1e-17 on that interval).
double detExp(double x) {
  if (std::isnan(x))
    return x;
  if (x < -745.2)
    return 0.0;
  if (x > 709.7)
    return std::numeric_limits<double>::infinity();
  constexpr double kInvLn2 = 1.4426950408889634074;
  constexpr double kLn2Hi = 6.93147180369123816490e-01;
  constexpr double kLn2Lo = 1.90821492927058770002e-10;
  const double kd = std::floor(x * kInvLn2 + 0.5);
  const double r = (x - kd * kLn2Hi) - kd * kLn2Lo;
  double p = 1.0 / 6227020800.0; // 1/13!
  p = p * r + 1.0 / 479001600.0;
  p = p * r + 1.0 / 39916800.0;
  p = p * r + 1.0 / 3628800.0;
  p = p * r + 1.0 / 362880.0;
  p = p * r + 1.0 / 40320.0;
  p = p * r + 1.0 / 5040.0;
  p = p * r + 1.0 / 720.0;
  p = p * r + 1.0 / 120.0;
  p = p * r + 1.0 / 24.0;
  p = p * r + 1.0 / 6.0;
  p = p * r + 0.5;
  p = p * r + 1.0;
  p = p * r + 1.0;
  return std::ldexp(p, int(kd));
}

// log(x) for finite x > 0: x = 2^e m with m in [sqrt(1/2), sqrt(2)), then the atanh series
// log m = 2 (s + s^3/3 + ...), s = (m-1)/(m+1), |s| <= 0.172 (truncation < 1e-19).
double detLog(double x) {
  constexpr double kLn2Hi = 6.93147180369123816490e-01;
  constexpr double kLn2Lo = 1.90821492927058770002e-10;
  int e = 0;
  double m = std::frexp(x, &e);
  if (m < 0.70710678118654752440) {
    m *= 2.0;
    --e;
  }
  const double s = (m - 1.0) / (m + 1.0);
  const double s2 = s * s;
  double p = 1.0 / 23.0;
  p = p * s2 + 1.0 / 21.0;
  p = p * s2 + 1.0 / 19.0;
  p = p * s2 + 1.0 / 17.0;
  p = p * s2 + 1.0 / 15.0;
  p = p * s2 + 1.0 / 13.0;
  p = p * s2 + 1.0 / 11.0;
  p = p * s2 + 1.0 / 9.0;
  p = p * s2 + 1.0 / 7.0;
  p = p * s2 + 1.0 / 5.0;
  p = p * s2 + 1.0 / 3.0;
  p = p * s2 + 1.0;
  return double(e) * kLn2Hi + (2.0 * s * p + double(e) * kLn2Lo);
}

// sin and cos of deg in [0, 90]: reduce to [0, 45] by symmetry (90-deg is exact there), Taylor
// to x^18 (|x| <= pi/4, truncation < 1e-17). Exact at 0 and 90 degrees.
void detSinCosDeg(double deg, double& sinOut, double& cosOut) {
  const bool swap = deg > 45.0;
  const double a = swap ? 90.0 - deg : deg;
  const double x = a * 0.017453292519943295769;
  const double x2 = x * x;
  double sp = -1.0 / 355687428096000.0; // -1/17!  (series in x^2, times x)
  sp = sp * x2 + 1.0 / 1307674368000.0;
  sp = sp * x2 - 1.0 / 6227020800.0;
  sp = sp * x2 + 1.0 / 39916800.0;
  sp = sp * x2 - 1.0 / 362880.0;
  sp = sp * x2 + 1.0 / 5040.0;
  sp = sp * x2 - 1.0 / 120.0;
  sp = sp * x2 + 1.0 / 6.0;
  const double s = x - x * x2 * sp;
  double cp = 1.0 / 6402373705728000.0; // 1/18!
  cp = cp * x2 - 1.0 / 20922789888000.0;
  cp = cp * x2 + 1.0 / 87178291200.0;
  cp = cp * x2 - 1.0 / 479001600.0;
  cp = cp * x2 + 1.0 / 3628800.0;
  cp = cp * x2 - 1.0 / 40320.0;
  cp = cp * x2 + 1.0 / 720.0;
  cp = cp * x2 - 1.0 / 24.0;
  cp = cp * x2 + 0.5;
  const double c = 1.0 - x2 * cp;
  sinOut = swap ? c : s;
  cosOut = swap ? s : c;
}

// ---- noise ----------------------------------------------------------------------------------

inline uint64_t splitmix64(uint64_t& state) {
  uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

class Xoshiro256 {
public:
  explicit Xoshiro256(uint64_t seed) {
    // splitmix64 expansion is the seeding recommended by the xoshiro authors: it never yields
    // the all-zero state and decorrelates nearby seeds.
    for (auto& w : s_)
      w = splitmix64(seed);
  }
  uint64_t next() {
    const uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  /// Uniform in [-1, 1) with 53 random bits.
  double symmetric() { return double(next() >> 11) * 0x1.0p-52 - 1.0; }
  /// Two independent N(0,1) samples (Marsaglia's polar method: needs only log and sqrt,
  /// unlike Box-Muller's cos/sin, and both outputs are used).
  void normalPair(double& a, double& b) {
    double u, v, s;
    do {
      u = symmetric();
      v = symmetric();
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double f = std::sqrt(-2.0 * detLog(s) / s);
    a = u * f;
    b = v * f;
  }

private:
  static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  uint64_t s_[4];
};

// ---- tensor model ---------------------------------------------------------------------------

// A tensor's axes. For unequal perpendicular eigenvalues the perpendicular frame follows
// dipy.sims.voxel.all_tensor_evecs (the minimal rotation taking x onto e), so the DIPY check
// can reproduce the signal in that case too.
struct Tensor {
  V3 e{}, e1{}, e2{};
};

Tensor makeTensor(const V3& e) {
  Tensor t;
  t.e = e;
  const double ex = e[0], ey = e[1], ez = e[2];
  const double s2 = ey * ey + ez * ez; // = (1-ex)(1+ex)
  if (s2 == 0.0) {
    // e = +-x: dipy returns +-identity; either sign spans the same axes.
    t.e1 = { 0.0, 1.0, 0.0 };
    t.e2 = { 0.0, 0.0, 1.0 };
    return t;
  }
  // Rodrigues with k = x cross e, written so that nothing cancels when e is near -x:
  // ey^2/(1+ex) = (1-ex) ey^2 / s2.
  const double q = ex >= 0 ? 1.0 / (1.0 + ex) : (1.0 - ex) / s2;
  t.e1 = { -ey, 1.0 - ey * ey * q, -ey * ez * q };
  t.e2 = { -ez, -ey * ez * q, 1.0 - ez * ez * q };
  return t;
}

/// g^T D g for D = l1 e e^T + l2 e1 e1^T + l3 e2 e2^T.
inline double quadratic(const Tensor& t, const V3& g, const V3& ev, bool cylindrical) {
  const double c = dot(g, t.e);
  if (cylindrical) {
    // g is used as given: |g|^2 scales the effective b like a non-unit bvec does.
    const double gg = dot(g, g);
    return ev[0] * c * c + ev[1] * (gg - c * c);
  }
  const double c1 = dot(g, t.e1), c2 = dot(g, t.e2);
  return (ev[0] * c * c + ev[1] * c1 * c1) + ev[2] * c2 * c2;
}

/// The signal model shared by the phantom and multiTensorSignal, so both give the same bits.
inline double signalKernel(double S0, double b, const V3& g, const Tensor* t, const double* f, int n,
  const V3& ev, bool cylindrical, double isoFraction, double isoAttenuation) {
  double sum = 0.0;
  for (int i = 0; i < n; ++i)
    sum += f[i] * detExp(-b * quadratic(t[i], g, ev, cylindrical));
  if (isoFraction != 0.0)
    sum += isoFraction * isoAttenuation;
  return S0 * sum;
}

// ---- geometry ---------------------------------------------------------------------------

struct Hit {
  bool inside = false;
  V3 dir{};
};

// World-space bundle layout derived from the parameters; all bundles pass through or touch the
// volume centre (= world origin).
struct Geometry {
  PhantomConfiguration config{};
  double r2 = 0;           // radius^2
  V3 line[3]{};            // straight bundles' unit directions
  bool straightKissing = false;
  double kissR = 0;        // kissing arcs' radius of curvature
  double kissGap = 0;      // closest approach of each arc's centreline to the centre
  double fanApex = 0;      // apex at (-fanApex, 0, 0)
  double fanSlope = 0;     // fan radius per mm along x from the apex
  int numBundles = 0;

  static Hit lineHit(const V3& p, const V3& d, double r2) {
    const double t = dot(p, d);
    const V3 perp{ p[0] - t * d[0], p[1] - t * d[1], p[2] - t * d[2] };
    Hit h;
    h.inside = dot(perp, perp) <= r2;
    h.dir = d;
    return h;
  }

  // Arc of the circle in z=0 with radius kissR and centre (0, cy), cy = +-(kissR + kissGap),
  // on the side facing the origin. Directions are oriented to +x at the touching point.
  Hit arcHit(const V3& p, double cy) const {
    const double qx = p[0], qy = p[1] - cy;
    const double rho = std::sqrt(qx * qx + qy * qy);
    const bool facing = cy > 0 ? qy <= 0 : qy >= 0;
    Hit h;
    if (facing && rho > 0) {
      // rho - R without cancellation (R can be huge for small angles): (rho^2 - R^2)/(rho + R)
      // with rho^2 - R^2 = x^2 + y^2 - 2 y cy + (cy^2 - R^2), cy^2 - R^2 = gap (2R + gap).
      const double radial =
        (p[0] * p[0] + p[1] * p[1] - 2.0 * p[1] * cy + kissGap * (2.0 * kissR + kissGap)) / (rho + kissR);
      h.inside = radial * radial + p[2] * p[2] <= r2;
      const double ux = qx / rho, uy = qy / rho;
      h.dir = cy > 0 ? V3{ -uy, ux, 0.0 } : V3{ uy, -ux, 0.0 };
    } else {
      // Beyond the semicircle the nearest centreline point is an end, where the arc runs
      // along y.
      const double dx = std::abs(p[0]) - kissR, dy = p[1] - cy;
      h.inside = dx * dx + dy * dy + p[2] * p[2] <= r2;
      h.dir = { 0.0, 1.0, 0.0 };
    }
    return h;
  }

  int hits(const V3& p, Hit out[3]) const {
    switch (config) {
    case PhantomConfiguration::Crossing:
      out[0] = lineHit(p, line[0], r2);
      out[1] = lineHit(p, line[1], r2);
      break;
    case PhantomConfiguration::ThreeWayCrossing:
      out[0] = lineHit(p, line[0], r2);
      out[1] = lineHit(p, line[1], r2);
      out[2] = lineHit(p, line[2], r2);
      break;
    case PhantomConfiguration::Kissing:
      if (straightKissing) {
        out[0] = lineHit({ p[0], p[1] - kissGap, p[2] }, line[0], r2);
        out[1] = lineHit({ p[0], p[1] + kissGap, p[2] }, line[0], r2);
      } else {
        out[0] = arcHit(p, kissR + kissGap);
        out[1] = arcHit(p, -(kissR + kissGap));
      }
      break;
    case PhantomConfiguration::Fanning: {
      const V3 q{ p[0] + fanApex, p[1], p[2] };
      const double rad = fanSlope * q[0];
      Hit h;
      h.inside = q[0] > 0 && p[1] * p[1] + p[2] * p[2] <= rad * rad;
      const double len = std::sqrt(dot(q, q));
      h.dir = { q[0] / len, q[1] / len, q[2] / len };
      out[0] = h;
      out[1] = lineHit(p, line[1], r2);
      break;
    }
    }
    int n = 0;
    for (int b = 0; b < numBundles; ++b)
      n += out[b].inside ? 1 : 0;
    return n;
  }
};

Geometry makeGeometry(const PhantomParams& p, const V3& half) {
  Geometry geo;
  geo.config = p.configuration;
  geo.r2 = p.bundleRadius * p.bundleRadius;
  geo.numBundles = p.configuration == PhantomConfiguration::ThreeWayCrossing ? 3 : 2;
  double sa = 0, ca = 1;
  detSinCosDeg(p.crossingAngle, sa, ca);
  geo.line[0] = { 1.0, 0.0, 0.0 };
  geo.line[1] = { ca, sa, 0.0 };
  geo.line[2] = { 0.0, 0.0, 1.0 };
  if (p.configuration == PhantomConfiguration::Kissing) {
    // crossingAngle is the angle between the two bundles where they leave the volume at
    // x = +-half-width: each arc then turns by crossingAngle/2 from the centre to the edge.
    // The centrelines pass 0.75 radius from the centre, so the tubes touch there with an
    // overlap band half a radius thick that closes as the arcs bend apart: voxels with two
    // nearly parallel populations, the case that a crossing model must not mistake for one.
    geo.kissGap = 0.75 * p.bundleRadius;
    double sh = 0, ch = 1;
    detSinCosDeg(p.crossingAngle / 2.0, sh, ch);
    geo.straightKissing = sh == 0.0;
    geo.kissR = geo.straightKissing ? 0.0 : half[0] / sh;
  }
  if (p.configuration == PhantomConfiguration::Fanning) {
    // The apex sits just outside the -x face, so the fan enters the volume narrow (about a
    // fifth of bundleRadius) and reaches bundleRadius at the centre and ~1.8x at the +x face.
    geo.fanApex = 1.2 * half[0] + p.voxelSize;
    geo.fanSlope = p.bundleRadius / geo.fanApex;
  }
  return geo;
}

void require(bool ok, const std::string& what) {
  if (!ok)
    throw std::invalid_argument("PhantomParams." + what);
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", v);
  return buf;
}

void validate(const PhantomParams& p) {
  const int c = int(p.configuration);
  require(c >= 0 && c <= 3, "configuration: unknown value " + std::to_string(c));
  for (int a = 0; a < 3; ++a)
    require(p.dimensions[size_t(a)] >= 2 && p.dimensions[size_t(a)] <= 512,
      "dimensions[" + std::to_string(a) + "] must be in [2, 512], got " + std::to_string(p.dimensions[size_t(a)]));
  require(p.numDirections >= 6 && p.numDirections <= 512,
    "numDirections must be in [6, 512], got " + std::to_string(p.numDirections));
  require(p.numB0 >= 0 && p.numB0 <= 64, "numB0 must be in [0, 64], got " + std::to_string(p.numB0));
  const double total = double(p.dimensions[0]) * p.dimensions[1] * p.dimensions[2] * (p.numB0 + p.numDirections);
  require(total < 2147483648.0, "dimensions: voxels x volumes must be below 2^31, got " + num(total));
  require(std::isfinite(p.voxelSize) && p.voxelSize > 0, "voxelSize must be positive, got " + num(p.voxelSize));
  require(std::isfinite(p.crossingAngle) && p.crossingAngle >= 0 && p.crossingAngle <= 90,
    "crossingAngle must be in [0, 90] degrees, got " + num(p.crossingAngle));
  require(std::isfinite(p.bundleRadius) && p.bundleRadius > 0, "bundleRadius must be positive, got " + num(p.bundleRadius));
  require(std::isfinite(p.bValue) && p.bValue > 0, "bValue must be positive, got " + num(p.bValue));
  require(std::isfinite(p.S0) && p.S0 > 0, "S0 must be positive, got " + num(p.S0));
  for (int a = 0; a < 3; ++a)
    require(std::isfinite(p.fiberEigenvalues[size_t(a)]) && p.fiberEigenvalues[size_t(a)] > 0,
      "fiberEigenvalues[" + std::to_string(a) + "] must be positive, got " + num(p.fiberEigenvalues[size_t(a)]));
  require(std::isfinite(p.backgroundDiffusivity) && p.backgroundDiffusivity > 0,
    "backgroundDiffusivity must be positive, got " + num(p.backgroundDiffusivity));
}

} // namespace

double multiTensorSignal(double S0, double b, const std::array<double, 3>& g,
  const std::vector<std::array<double, 3>>& axes, const std::vector<double>& fractions,
  const std::array<double, 3>& eigenvalues, double isoFraction, double isoDiffusivity) {
  if (axes.size() != fractions.size())
    throw std::invalid_argument("multiTensorSignal: " + std::to_string(axes.size()) + " axes but " +
      std::to_string(fractions.size()) + " fractions");
  std::vector<Tensor> t;
  t.reserve(axes.size());
  for (const auto& a : axes) {
    const double len = std::sqrt(dot(a, a));
    if (!(len > 0) || !std::isfinite(len))
      throw std::invalid_argument("multiTensorSignal: zero or non-finite axis");
    t.push_back(makeTensor({ a[0] / len, a[1] / len, a[2] / len }));
  }
  const bool cylindrical = eigenvalues[1] == eigenvalues[2];
  const double isoAtt = isoFraction != 0.0 ? detExp(-b * isoDiffusivity * dot(g, g)) : 0.0;
  return signalKernel(S0, b, g, t.data(), fractions.data(), int(t.size()), eigenvalues, cylindrical,
    isoFraction, isoAtt);
}

PhantomData makePhantom(const PhantomParams& p) {
  validate(p);

  PhantomData d;
  d.dimensions = p.dimensions;
  d.voxelSize = p.voxelSize;
  V3 half{};
  for (size_t a = 0; a < 3; ++a) {
    half[a] = p.voxelSize * (p.dimensions[a] - 1) / 2.0;
    d.origin[a] = -half[a];
  }
  d.numVolumes = p.numB0 + p.numDirections;
  d.bvalues.assign(size_t(p.numB0), 0.0);
  d.directions.assign(size_t(p.numB0), V3{ 0.0, 0.0, 0.0 });
  for (const V3& g : hemisphereDirections(p.numDirections)) {
    d.bvalues.push_back(p.bValue);
    d.directions.push_back(g);
  }

  const Geometry geo = makeGeometry(p, half);
  d.numBundles = geo.numBundles;

  const size_t nv = d.numVoxels();
  const size_t nt = size_t(d.numVolumes);
  d.signal.resize(nv * nt);
  d.bundleMask.assign(nv, 0);
  d.trueDirections.assign(nv * 9, 0.0f);
  d.fiberCount.assign(nv, 0);
  d.fractions.assign(nv * 3, 0.0f);

  const V3& ev = p.fiberEigenvalues;
  const bool cylindrical = ev[1] == ev[2];
  // Every voxel outside the bundles has the same noise-free signal.
  std::vector<double> background(nt), clean(nt);
  for (size_t t = 0; t < nt; ++t) {
    const V3& g = d.directions[t];
    background[t] = signalKernel(p.S0, d.bvalues[t], g, nullptr, nullptr, 0, ev, cylindrical, 1.0,
      detExp(-d.bvalues[t] * p.backgroundDiffusivity * dot(g, g)));
  }

  const bool noisy = std::isfinite(p.snr) && p.snr > 0;
  const double sigma = noisy ? p.S0 / p.snr : 0.0;
  Xoshiro256 rng(p.seed);

  const int nx = p.dimensions[0], ny = p.dimensions[1], nz = p.dimensions[2];
  size_t v = 0;
  for (int k = 0; k < nz; ++k) {
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i, ++v) {
        const V3 pos{ d.origin[0] + p.voxelSize * i, d.origin[1] + p.voxelSize * j,
          d.origin[2] + p.voxelSize * k };
        Hit h[3];
        const int n = geo.hits(pos, h);
        Tensor tensors[3];
        double f[3];
        int m = 0;
        uint8_t mask = 0;
        // Present fibres share the voxel equally; there is no isotropic partial volume inside
        // bundles, so fractions are exactly 1, 1/2 or 1/3.
        const double share = n > 0 ? 1.0 / n : 0.0;
        for (int b = 0; b < geo.numBundles; ++b) {
          if (!h[b].inside)
            continue;
          mask = uint8_t(mask | (1u << b));
          for (int c = 0; c < 3; ++c)
            d.trueDirections[v * 9 + size_t(3 * b + c)] = float(h[b].dir[size_t(c)]);
          d.fractions[v * 3 + size_t(b)] = float(share);
          tensors[m] = makeTensor(h[b].dir);
          f[m] = share;
          ++m;
        }
        d.bundleMask[v] = mask;
        d.fiberCount[v] = uint8_t(n);

        if (n == 0) {
          clean = background;
        } else {
          for (size_t t = 0; t < nt; ++t)
            clean[t] = signalKernel(p.S0, d.bvalues[t], d.directions[t], tensors, f, m, ev, cylindrical, 0.0, 0.0);
        }
        float* out = d.signal.data() + v * nt;
        if (noisy) {
          for (size_t t = 0; t < nt; ++t) {
            double n1, n2;
            rng.normalPair(n1, n2);
            const double re = clean[t] + sigma * n1, im = sigma * n2;
            out[t] = float(std::sqrt(re * re + im * im));
          }
        } else {
          for (size_t t = 0; t < nt; ++t)
            out[t] = float(clean[t]);
        }
      }
    }
  }
  return d;
}

// ---- ground-truth streamlines -----------------------------------------------------------

Tractogram makePhantomStreamlines(const PhantomParams& p, int perBundle, double step) {
  validate(p);
  require(perBundle >= 1 && perBundle <= 100000, "perBundle must be in [1, 100000]");
  if (!(step > 0))
    step = 0.5 * p.voxelSize;
  V3 half{};
  for (size_t a = 0; a < 3; ++a)
    half[a] = p.voxelSize * (p.dimensions[a] - 1) / 2.0;
  const Geometry geo = makeGeometry(p, half);
  const double r = p.bundleRadius;
  // Where each bundle's centreline passes closest to the volume centre.
  V3 centre[3] = { { 0.0, 0.0, 0.0 }, { 0.0, 0.0, 0.0 }, { 0.0, 0.0, 0.0 } };
  if (p.configuration == PhantomConfiguration::Kissing) {
    centre[0] = { 0.0, geo.kissGap, 0.0 };
    centre[1] = { 0.0, -geo.kissGap, 0.0 };
  }
  auto inVolume = [&](const V3& x) {
    for (size_t a = 0; a < 3; ++a)
      if (std::abs(x[a]) > half[a] + 1e-9)
        return false;
    return true;
  };
  auto field = [&](int b, const V3& x, const V3& prev, V3& dir) {
    Hit h[3];
    geo.hits(x, h);
    if (!h[b].inside || !inVolume(x))
      return false;
    dir = h[b].dir;
    if (dot(dir, prev) < 0)
      dir = { -dir[0], -dir[1], -dir[2] };
    return true;
  };
  const size_t maxSteps = size_t(4.0 * (half[0] + half[1] + half[2]) / step) + 8;

  Tractogram t;
  NamedArray bundle;
  bundle.name = "Bundle";
  std::vector<V3> back, fwd;
  for (int b = 0; b < geo.numBundles; ++b) {
    Hit h0[3];
    geo.hits(centre[b], h0);
    const V3 d0 = h0[b].dir;
    // Two unit vectors spanning the cross-section at the centre.
    const V3 helper = std::abs(d0[2]) < 0.9 ? V3{ 0.0, 0.0, 1.0 } : V3{ 1.0, 0.0, 0.0 };
    V3 u{ helper[1] * d0[2] - helper[2] * d0[1], helper[2] * d0[0] - helper[0] * d0[2],
      helper[0] * d0[1] - helper[1] * d0[0] };
    const double un = std::sqrt(dot(u, u));
    u = { u[0] / un, u[1] / un, u[2] / un };
    const V3 v{ d0[1] * u[2] - d0[2] * u[1], d0[2] * u[0] - d0[0] * u[2], d0[0] * u[1] - d0[1] * u[0] };
    for (int k = 0; k < perBundle; ++k) {
      // Sunflower pattern over 85% of the cross-section: even coverage, no randomness.
      const double rho = 0.85 * r * std::sqrt((k + 0.5) / perBundle);
      double st = 0, ct = 1;
      detSinCosDeg(std::fmod(k * 137.50776405003785, 360.0), st, ct);
      const V3 seed{ centre[b][0] + rho * (ct * u[0] + st * v[0]), centre[b][1] + rho * (ct * u[1] + st * v[1]),
        centre[b][2] + rho * (ct * u[2] + st * v[2]) };
      if (!inVolume(seed))
        continue;
      for (int side = 0; side < 2; ++side) {
        std::vector<V3>& pts = side == 0 ? fwd : back;
        pts.clear();
        V3 x = seed;
        V3 prev = side == 0 ? d0 : V3{ -d0[0], -d0[1], -d0[2] };
        for (size_t s = 0; s < maxSteps; ++s) {
          V3 k1, k2;
          if (!field(b, x, prev, k1))
            break;
          const V3 mid{ x[0] + 0.5 * step * k1[0], x[1] + 0.5 * step * k1[1], x[2] + 0.5 * step * k1[2] };
          if (!field(b, mid, k1, k2))
            break;
          const V3 next{ x[0] + step * k2[0], x[1] + step * k2[1], x[2] + step * k2[2] };
          V3 k3;
          if (!field(b, next, k2, k3))
            break;
          pts.push_back(next);
          x = next;
          prev = k2;
        }
      }
      if (back.size() + fwd.size() + 1 < 2)
        continue;
      for (auto it = back.rbegin(); it != back.rend(); ++it)
        for (double c : *it)
          t.points.push_back(float(c));
      for (double c : seed)
        t.points.push_back(float(c));
      for (const V3& q : fwd)
        for (double c : q)
          t.points.push_back(float(c));
      t.offsets.push_back(int64_t(t.points.size() / 3));
      bundle.values.push_back(float(b));
    }
  }
  t.cellData.push_back(std::move(bundle));
  return t;
}

} // namespace be
