// Deterministic peak-following tractography. See be/Tracking.h for the method and contract.
//
// Direction at a point (Trilinear, the default): in each of the 8 voxels around the point the
// candidate peaks are the main peak in a single-fibre voxel (ISMI 1) and all peaks in a
// multiple-fibre voxel; the candidate closest to the incoming direction is sign-aligned with
// it and, if within peakAngle, added with its trilinear weight; the normalised sum is the
// direction. Per-voxel selection before interpolation keeps the two populations of a
// crossing apart (averaging all peaks would blend them), and interpolating makes the field
// continuous, so RK2/RK4 see sub-voxel direction changes and per-voxel noise is averaged over
// the neighbourhood. Measured (Tracking.NearestVsTrilinearOnNoisyPeaks, 60-degree crossing,
// peaks perturbed by sigma 5 / 10 degrees): mean tangent error 3.4 / 8.2 degrees trilinear
// against 5.6 / 13.9 nearest; at sigma 10 nearest also jumps bundles (10%), trilinear does not.
//
// peakAngle = 15 degrees: on CSD peaks (MRtrix dwi2fod + sh2peaks) of the 45-degree crossing
// at SNR 25, where crossing voxels carry biased and spurious lobes, the bundle-jump rate is
// 0% at 15, 1.3% at 20, 2.2% at 25, 5.5% at 30 and 19% at 45 degrees (SD_STREAM: 13%); on
// be::HARDIModel's CSA peaks (order 6) of the same data 1.8-2.6% at 15 against 55-72% at 30. The
// price is less averaging in tightly curved, noisy bundles (Tracking.TightlyCurvedTorusBundle);
// the fallback to maxAngle keeps sharp bends trackable.
//
// Determinism: trackSeed is a pure function of (seed, field, params) and uses no global
// state; trackAll splits seeds into fixed chunks and concatenates in chunk order.
#include "be/Tracking.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace be {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr float kNaNf = std::numeric_limits<float>::quiet_NaN();

inline double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline Vec3 add(const Vec3& a, const Vec3& b, double s) { return { a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2] }; }
inline bool finite3(const Vec3& a) { return std::isfinite(a[0]) && std::isfinite(a[1]) && std::isfinite(a[2]); }

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", v);
  return buf;
}

void require(bool ok, const std::string& what) {
  if (!ok)
    throw std::invalid_argument(what);
}

bool invert3(const std::array<double, 9>& m, std::array<double, 9>& inv) {
  const double c00 = m[4] * m[8] - m[5] * m[7];
  const double c01 = m[5] * m[6] - m[3] * m[8];
  const double c02 = m[3] * m[7] - m[4] * m[6];
  const double det = m[0] * c00 + m[1] * c01 + m[2] * c02;
  if (!std::isfinite(det) || std::abs(det) < 1e-12)
    return false;
  const double id = 1.0 / det;
  inv = { c00 * id, (m[2] * m[7] - m[1] * m[8]) * id, (m[1] * m[5] - m[2] * m[4]) * id,
    c01 * id, (m[0] * m[8] - m[2] * m[6]) * id, (m[2] * m[3] - m[0] * m[5]) * id,
    c02 * id, (m[1] * m[6] - m[0] * m[7]) * id, (m[0] * m[4] - m[1] * m[3]) * id };
  return true;
}

/// D * diag(spacing), row-major.
std::array<double, 9> indexToWorldMatrix(const VoxelGrid& g) {
  std::array<double, 9> m{};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      m[size_t(3 * r + c)] = g.direction[size_t(3 * r + c)] * g.spacing[size_t(c)];
  return m;
}

inline Vec3 mulM(const std::array<double, 9>& m, const Vec3& v) {
  return { m[0] * v[0] + m[1] * v[1] + m[2] * v[2], m[3] * v[0] + m[4] * v[1] + m[5] * v[2],
    m[6] * v[0] + m[7] * v[1] + m[8] * v[2] };
}

inline uint64_t mix64(uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/// Jitter in [-0.5, 0.5)^3 index units for sample s of voxel v: a hash, not a stream, so
/// it does not depend on which other voxels are seeded or in what order.
Vec3 jitter(uint64_t seed, size_t v, int s) {
  const uint64_t h = mix64(mix64(seed + 0x9E3779B97F4A7C15ull) ^ (uint64_t(v) * 0xD1B54A32D192ED03ull + uint64_t(s)));
  Vec3 j{};
  for (int c = 0; c < 3; ++c)
    j[size_t(c)] = double(mix64(h + uint64_t(c + 1) * 0x9E3779B97F4A7C15ull) >> 11) * 0x1.0p-53 - 0.5;
  return j;
}

void checkSeeding(const VoxelGrid& grid, int seedsPerVoxel, const char* fn) {
  grid.validate();
  require(seedsPerVoxel >= 1 && seedsPerVoxel <= 1000000,
    std::string(fn) + ": seedsPerVoxel must be in [1, 1000000], got " + std::to_string(seedsPerVoxel));
}

/// Seeds in voxels of the index box [lo, hi] (clamped) whose jittered world position passes keep.
template <class Keep>
std::vector<Vec3> seedsInIndexBox(const VoxelGrid& grid, Vec3 lo, Vec3 hi, int spv, uint64_t seed, Keep keep) {
  std::vector<Vec3> out;
  int a[3], b[3];
  for (int c = 0; c < 3; ++c) {
    // A voxel's box is [i-0.5, i+0.5]; the index box may hold points of any voxel it touches.
    const double l = std::max(std::ceil(lo[size_t(c)] - 0.5), 0.0);
    const double h = std::min(std::floor(hi[size_t(c)] + 0.5), double(grid.dims[size_t(c)] - 1));
    if (!(l <= h))
      return out;
    a[c] = int(l);
    b[c] = int(h);
  }
  for (int k = a[2]; k <= b[2]; ++k)
    for (int j = a[1]; j <= b[1]; ++j)
      for (int i = a[0]; i <= b[0]; ++i) {
        const size_t v = grid.linearIndex(i, j, k);
        for (int s = 0; s < spv; ++s) {
          const Vec3 jt = jitter(seed, v, s);
          const Vec3 w = grid.indexToWorld({ i + jt[0], j + jt[1], k + jt[2] });
          if (keep(w))
            out.push_back(w);
        }
      }
  return out;
}

} // namespace

// ---- VoxelGrid ----------------------------------------------------------------------------

Vec3 VoxelGrid::indexToWorld(const Vec3& ijk) const {
  return add(origin, mulM(indexToWorldMatrix(*this), ijk), 1.0);
}

Vec3 VoxelGrid::worldToIndex(const Vec3& world) const {
  std::array<double, 9> inv{};
  if (!invert3(indexToWorldMatrix(*this), inv))
    throw std::invalid_argument("VoxelGrid: singular index-to-world matrix");
  return mulM(inv, { world[0] - origin[0], world[1] - origin[1], world[2] - origin[2] });
}

bool VoxelGrid::containsIndex(const Vec3& ijk) const {
  for (int a = 0; a < 3; ++a)
    if (!(ijk[size_t(a)] >= -0.5 && ijk[size_t(a)] <= dims[size_t(a)] - 0.5))
      return false;
  return true;
}

void VoxelGrid::validate() const {
  for (int a = 0; a < 3; ++a) {
    require(dims[size_t(a)] >= 1, "VoxelGrid.dims[" + std::to_string(a) + "] must be >= 1, got " + std::to_string(dims[size_t(a)]));
    require(std::isfinite(spacing[size_t(a)]) && spacing[size_t(a)] > 0,
      "VoxelGrid.spacing[" + std::to_string(a) + "] must be positive, got " + num(spacing[size_t(a)]));
    require(std::isfinite(origin[size_t(a)]), "VoxelGrid.origin[" + std::to_string(a) + "] is not finite");
  }
  require(double(dims[0]) * dims[1] * dims[2] < 9.0e15, "VoxelGrid.dims: too many voxels");
  std::array<double, 9> inv{};
  require(invert3(direction, inv), "VoxelGrid.direction is singular or not finite");
}

std::array<double, 16> VoxelGrid::voxelToWorld() const {
  const auto m = indexToWorldMatrix(*this);
  return { m[0], m[1], m[2], origin[0], m[3], m[4], m[5], origin[1], m[6], m[7], m[8], origin[2], 0, 0, 0, 1 };
}

// ---- parameters ---------------------------------------------------------------------------

const char* stopReasonName(StopReason r) {
  switch (r) {
  case StopReason::LeftVolume: return "LeftVolume";
  case StopReason::OutsideMask: return "OutsideMask";
  case StopReason::LowAnisotropy: return "LowAnisotropy";
  case StopReason::Isotropic: return "Isotropic";
  case StopReason::MaxAngle: return "MaxAngle";
  case StopReason::MaxLength: return "MaxLength";
  case StopReason::NoDirection: return "NoDirection";
  case StopReason::SeedPoint: return "SeedPoint";
  }
  return "Unknown";
}

void TrackingParams::validate() const {
  require(std::isfinite(stepSize) && stepSize > 0,
    "TrackingParams.stepSize must be a positive length in mm, got " + num(stepSize));
  require(integrator == RK2 || integrator == RK4, "TrackingParams.integrator: unknown value " + std::to_string(int(integrator)));
  require(interpolation == Trilinear || interpolation == Nearest,
    "TrackingParams.interpolation: unknown value " + std::to_string(int(interpolation)));
  require(std::isfinite(maxAngle) && maxAngle > 0 && maxAngle <= 180,
    "TrackingParams.maxAngle must be in (0, 180] degrees, got " + num(maxAngle));
  require(std::isfinite(peakAngle) && peakAngle > 0 && peakAngle <= 90,
    "TrackingParams.peakAngle must be in (0, 90] degrees, got " + num(peakAngle));
  require(std::isfinite(minLength) && minLength >= 0,
    "TrackingParams.minLength must be a finite length >= 0 mm, got " + num(minLength));
  require(std::isfinite(maxLength) && maxLength > 0,
    "TrackingParams.maxLength must be a finite positive length in mm (it caps every fiber), got " + num(maxLength));
  require(maxLength >= minLength,
    "TrackingParams.maxLength (" + num(maxLength) + ") must not be below minLength (" + num(minLength) + ")");
  require(maxLength / stepSize <= 1e8,
    "TrackingParams: maxLength / stepSize = " + num(maxLength / stepSize) + " steps per fiber is too many (at most 1e8)");
  require(std::isfinite(gfaThreshold), "TrackingParams.gfaThreshold must be finite, got " + num(gfaThreshold));
  require(!std::isnan(referenceLength) && referenceLength <= maxLength && referenceLength < 1e30,
    "TrackingParams.referenceLength must be negative (one voxel), 0 (the last step) or a length in mm up to "
    "maxLength, got " + num(referenceLength));
}

void FiberResult::clear() {
  points.clear();
  tangents.clear();
  gfa.clear();
  ismi.clear();
  wmDistance.clear();
  length = 0;
  seedId = -1;
  seedIndex = 0;
  stopBackward = stopForward = StopReason::NoDirection;
  seedOutsideVolume = false;
}

// ---- Tracker ------------------------------------------------------------------------------

Tracker::Tracker(const PeakField& field, const TrackingParams& params) : field_(field), params_(params) {
  field_.grid.validate();
  params_.validate();
  require(field_.peaks != nullptr,
    "Tracking: no peak direction array (Peaks, 9 floats per voxel) on the input; compute the HARDI "
    "model's peaks first");
  std::array<double, 9> inv{};
  invert3(indexToWorldMatrix(field_.grid), inv);
  toIndex_ = inv;
  cosMaxAngle_ = std::cos(params_.maxAngle * kPi / 180.0);
  cosPeakAngle_ = std::cos(std::min(params_.peakAngle, params_.maxAngle) * kPi / 180.0);
  maxSteps_ = size_t(std::floor(params_.maxLength / params_.stepSize + 1e-9));
  {
    const auto& sp = field_.grid.spacing;
    const double ref = params_.referenceLength < 0 ? std::min(sp[0], std::min(sp[1], sp[2])) : params_.referenceLength;
    referenceSteps_ = size_t(std::lround(ref / params_.stepSize));
  }

  const size_t nv = field_.grid.numVoxels();
  size_t nanVoxels = 0, peakVoxels = 0;
  wmMask_.assign(nv, 0);
  const float* cand[3];
  for (size_t v = 0; v < nv; ++v) {
    const float* p = field_.peaks + 9 * v;
    bool bad = false;
    for (int c = 0; c < 9; ++c)
      bad = bad || !std::isfinite(p[c]);
    nanVoxels += bad ? 1 : 0;
    // Count peaks without the ISMI filter: the mask below uses ISMI itself.
    bool hasPeak = false;
    const int np = field_.peakCount ? std::min<int>(field_.peakCount[v], 3) : 3;
    for (int q = 0; q < np && !hasPeak; ++q) {
      const float* d = p + 3 * q;
      const double n2 = double(d[0]) * d[0] + double(d[1]) * d[1] + double(d[2]) * d[2];
      hasPeak = std::isfinite(n2) && n2 > 1e-12;
    }
    peakVoxels += hasPeak ? 1 : 0;
    bool wm;
    if (field_.mask) {
      wm = field_.mask[v] != 0;
    } else {
      wm = true;
      if (field_.gfa)
        wm = field_.gfa[v] >= params_.gfaThreshold;
      if (field_.ismi && params_.useIsmi)
        wm = wm && field_.ismi[v] != 0;
      if (!field_.gfa && !(field_.ismi && params_.useIsmi))
        wm = candidates(v, cand) > 0;
    }
    wmMask_[v] = wm ? 1 : 0;
  }
  if (nanVoxels)
    warnings_.push_back("Tracking: " + std::to_string(nanVoxels) +
      " voxels have NaN or infinite peak directions; those peaks are ignored");
  if (peakVoxels == 0)
    warnings_.push_back("Tracking: no voxel has a usable peak direction; no fibers can be tracked");
  double minSpacing = std::min({ field_.grid.spacing[0], field_.grid.spacing[1], field_.grid.spacing[2] });
  if (params_.stepSize > minSpacing)
    warnings_.push_back("Tracking: stepSize " + num(params_.stepSize) + " mm is larger than the voxel size " +
      num(minSpacing) + " mm; fibers may cut corners");
  wmDistance_ = signedDistanceMap(field_.grid, wmMask_.data());
  if (!wmDistance_.empty() && std::isnan(wmDistance_[0]))
    warnings_.push_back("Tracking: the white-matter mask is empty; WMDistance is NaN");
}

int Tracker::candidates(size_t v, const float* out[3]) const {
  int kind = 2; // all peaks
  if (params_.useIsmi && field_.ismi) {
    const uint8_t s = field_.ismi[v];
    if (s == 0)
      return 0;
    if (s == 1)
      kind = 1;
  }
  const int np = field_.peakCount ? std::min<int>(field_.peakCount[v], 3) : 3;
  const float* p = field_.peaks + 9 * v;
  int n = 0, main = -1;
  float best = -std::numeric_limits<float>::infinity();
  for (int q = 0; q < np; ++q) {
    const float* d = p + 3 * q;
    const double n2 = double(d[0]) * d[0] + double(d[1]) * d[1] + double(d[2]) * d[2];
    if (!(std::isfinite(n2) && n2 > 1e-12))
      continue;
    const float val = field_.peakValues ? field_.peakValues[3 * v + size_t(q)] : float(-q);
    if (main < 0 || val > best) {
      best = val;
      main = n;
    }
    out[n++] = d;
  }
  if (n == 0)
    return 0;
  // Main peak first; in a single-fibre voxel it is the only candidate.
  std::swap(out[0], out[main]);
  return kind == 1 ? 1 : n;
}

bool Tracker::nearestVoxel(const Vec3& ijk, size_t& v) const {
  if (!field_.grid.containsIndex(ijk))
    return false;
  int idx[3];
  for (int a = 0; a < 3; ++a)
    idx[a] = std::min(std::max(int(std::floor(ijk[size_t(a)] + 0.5)), 0), field_.grid.dims[size_t(a)] - 1);
  v = field_.grid.linearIndex(idx[0], idx[1], idx[2]);
  return true;
}

namespace {
struct Corners {
  size_t v[8];
  double w[8];
};

/// Trilinear corners of continuous index c (inside the volume), clamped at the faces.
inline void corners(const VoxelGrid& g, const Vec3& c, Corners& out) {
  int lo[3], hi[3];
  double t[3];
  for (int a = 0; a < 3; ++a) {
    const int n = g.dims[size_t(a)];
    double f = std::floor(c[size_t(a)]);
    int l = int(f);
    double fr = c[size_t(a)] - f;
    if (l < 0) {
      l = 0;
      fr = 0;
    } else if (l >= n - 1) {
      l = n - 1;
      fr = 0;
    }
    lo[a] = l;
    hi[a] = std::min(l + 1, n - 1);
    t[a] = fr;
  }
  int m = 0;
  for (int dz = 0; dz < 2; ++dz)
    for (int dy = 0; dy < 2; ++dy)
      for (int dx = 0; dx < 2; ++dx, ++m) {
        out.v[m] = g.linearIndex(dx ? hi[0] : lo[0], dy ? hi[1] : lo[1], dz ? hi[2] : lo[2]);
        out.w[m] = (dx ? t[0] : 1 - t[0]) * (dy ? t[1] : 1 - t[1]) * (dz ? t[2] : 1 - t[2]);
      }
}
} // namespace

double Tracker::trilinear(const float* data, const Vec3& ijk) const {
  Corners c;
  corners(field_.grid, ijk, c);
  double s = 0;
  for (int m = 0; m < 8; ++m)
    if (c.w[m] > 0) {
      const double x = data[c.v[m]];
      // NaN counts as 0 (GFA) so it stops tracking rather than poisoning the sum.
      s += c.w[m] * (std::isfinite(x) ? x : 0.0);
    }
  return s;
}

Tracker::Dir Tracker::direction(const Vec3& x, const Vec3& incoming, Vec3& out, bool twoPass) const {
  const Vec3 ijk = mulM(toIndex_, { x[0] - field_.grid.origin[0], x[1] - field_.grid.origin[1], x[2] - field_.grid.origin[2] });
  if (!field_.grid.containsIndex(ijk))
    return Dir::Outside;
  // Picks the candidate (of n) closest to ref; returns |cos| and the aligned unit vector.
  auto closest = [](const float* const* cand, int n, const Vec3& ref, Vec3& d) -> double {
    double best = -1;
    for (int q = 0; q < n; ++q) {
      const Vec3 p{ cand[q][0], cand[q][1], cand[q][2] };
      const double len = std::sqrt(dot(p, p));
      const double c = dot(p, ref) / len;
      if (std::abs(c) > best) {
        best = std::abs(c);
        const double s = (c < 0 ? -1.0 : 1.0) / len;
        d = { s * p[0], s * p[1], s * p[2] };
      }
    }
    return best; // -1: no candidate
  };
  // Peaks within peakAngle of the reference are preferred; only where none is (sharp bends,
  // strong noise) the cone widens to maxAngle. With twoPass the choice is made again with the
  // first result as the reference, on the same voxels' candidates.
  const double cosWide = params_.peakAngleFallback ? cosMaxAngle_ : cosPeakAngle_;
  if (params_.interpolation == TrackingParams::Nearest) {
    size_t v = 0;
    nearestVoxel(ijk, v);
    const float* cand[3];
    const int n = candidates(v, cand);
    Vec3 ref = incoming;
    for (int pass = 0; pass < (twoPass ? 2 : 1); ++pass) {
      Vec3 d{};
      const double c = closest(cand, n, ref, d);
      if (c < 0)
        return Dir::None;
      if (c < cosPeakAngle_ && c < cosWide)
        return Dir::Angle;
      ref = d;
    }
    out = ref;
    return Dir::Ok;
  }
  Corners cn;
  corners(field_.grid, ijk, cn);
  const float* cand[8][3];
  int ncand[8];
  for (int m = 0; m < 8; ++m)
    ncand[m] = cn.w[m] > 0 ? candidates(cn.v[m], cand[m]) : -1;
  Vec3 ref = incoming;
  for (int round = 0; round < (twoPass ? 2 : 1); ++round) {
    Vec3 dirs[8];
    double cosines[8];
    for (int m = 0; m < 8; ++m)
      cosines[m] = ncand[m] >= 0 ? closest(cand[m], ncand[m], ref, dirs[m]) : -1.0;
    Vec3 sum{ 0, 0, 0 };
    double wsum = 0;
    bool rejected = false;
    for (int pass = 0; pass < 2 && wsum == 0; ++pass) {
      const double limit = pass == 0 ? cosPeakAngle_ : cosWide;
      if (pass == 1 && !(limit < cosPeakAngle_))
        break;
      for (int m = 0; m < 8; ++m) {
        if (cosines[m] < 0)
          continue;
        if (cosines[m] < limit) {
          rejected = true;
          continue;
        }
        sum = add(sum, dirs[m], cn.w[m]);
        wsum += cn.w[m];
      }
    }
    if (wsum == 0)
      return rejected ? Dir::Angle : Dir::None;
    const double len = std::sqrt(dot(sum, sum));
    if (!(len > 1e-12) || !std::isfinite(len))
      return Dir::None;
    ref = { sum[0] / len, sum[1] / len, sum[2] / len };
  }
  out = ref;
  return Dir::Ok;
}

bool Tracker::pointStop(const Vec3& x, StopReason& why) const {
  const Vec3 ijk = mulM(toIndex_, { x[0] - field_.grid.origin[0], x[1] - field_.grid.origin[1], x[2] - field_.grid.origin[2] });
  size_t v = 0;
  if (!finite3(x) || !nearestVoxel(ijk, v)) {
    why = StopReason::LeftVolume;
    return true;
  }
  if (field_.mask && !field_.mask[v]) {
    why = StopReason::OutsideMask;
    return true;
  }
  if (field_.gfa && !(trilinear(field_.gfa, ijk) >= params_.gfaThreshold)) {
    why = StopReason::LowAnisotropy;
    return true;
  }
  if (params_.useIsmi && field_.ismi && field_.ismi[v] == 0) {
    why = StopReason::Isotropic;
    return true;
  }
  return false;
}

void Tracker::trackHalf(Vec3 x, Vec3 dir, size_t maxSteps, std::vector<Vec3>& pts, StopReason& why) const {
  pts.clear();
  const double h = params_.stepSize;
  Vec3 prev = dir;
  auto fail = [&](Dir d) {
    why = d == Dir::Outside ? StopReason::LeftVolume : d == Dir::Angle ? StopReason::MaxAngle : StopReason::NoDirection;
  };
  const size_t nRef = referenceSteps_;
  const Vec3 start = x;
  for (size_t step = 0; step < maxSteps; ++step) {
    Vec3 k1{}, k2{}, next{};
    // Reference for the peak choice: the chord over the last nRef steps (all stages), or the
    // last step / previous stage (nRef == 0, or the fiber still shorter than that).
    Vec3 ref = prev;
    if (nRef > 0 && pts.size() >= nRef) {
      const Vec3& b = pts.size() == nRef ? start : pts[pts.size() - nRef - 1];
      const Vec3 c{ x[0] - b[0], x[1] - b[1], x[2] - b[2] };
      const double l = std::sqrt(dot(c, c));
      if (l > 1e-12 && std::isfinite(l))
        ref = { c[0] / l, c[1] / l, c[2] / l };
    }
    const bool fixedRef = nRef > 0;
    // With the chord as reference each stage takes two passes: the chord decides which
    // population the fiber is in (not moved by single noisy voxels), then the peaks are chosen
    // and tested again around that first estimate, so that the cone is centred on the local
    // field direction and follows real bends (the chord lags the tangent by half the turn
    // over referenceLength).
    auto stage = [&](const Vec3& at, const Vec3& r, Vec3& out) { return direction(at, r, out, fixedRef); };
    Dir d = stage(x, ref, k1);
    if (d != Dir::Ok)
      return fail(d);
    d = stage(add(x, k1, 0.5 * h), fixedRef ? ref : k1, k2);
    if (d != Dir::Ok)
      return fail(d);
    if (params_.integrator == TrackingParams::RK2) {
      next = k2;
    } else {
      Vec3 k3{}, k4{};
      d = stage(add(x, k2, 0.5 * h), fixedRef ? ref : k2, k3);
      if (d != Dir::Ok)
        return fail(d);
      d = stage(add(x, k3, h), fixedRef ? ref : k3, k4);
      if (d != Dir::Ok)
        return fail(d);
      Vec3 s{};
      for (int c = 0; c < 3; ++c)
        s[size_t(c)] = k1[size_t(c)] + 2.0 * k2[size_t(c)] + 2.0 * k3[size_t(c)] + k4[size_t(c)];
      const double len = std::sqrt(dot(s, s));
      if (!(len > 1e-12))
        return fail(Dir::None);
      next = { s[0] / len, s[1] / len, s[2] / len };
    }
    if (dot(next, prev) < cosMaxAngle_) {
      why = StopReason::MaxAngle;
      return;
    }
    const Vec3 xn = add(x, next, h);
    if (pointStop(xn, why))
      return;
    pts.push_back(xn);
    x = xn;
    prev = next;
  }
  why = StopReason::MaxLength;
}

float Tracker::sampleGfa(const Vec3& world) const {
  if (!field_.gfa)
    return kNaNf;
  const Vec3 ijk = field_.grid.worldToIndex(world);
  if (!field_.grid.containsIndex(ijk))
    return kNaNf;
  return float(trilinear(field_.gfa, ijk));
}

float Tracker::sampleWMDistance(const Vec3& world) const {
  const Vec3 ijk = field_.grid.worldToIndex(world);
  if (!field_.grid.containsIndex(ijk))
    return kNaNf;
  Corners c;
  corners(field_.grid, ijk, c);
  double s = 0;
  for (int m = 0; m < 8; ++m)
    if (c.w[m] > 0)
      s += c.w[m] * wmDistance_[c.v[m]];
  return float(s);
}

uint8_t Tracker::sampleIsmi(const Vec3& world) const {
  size_t v = 0;
  if (!nearestVoxel(field_.grid.worldToIndex(world), v))
    return 0;
  if (field_.ismi)
    return field_.ismi[v];
  const float* cand[3];
  // Without ISMI: 0/1/2 from the usable peak count (candidates() sees no ISMI here).
  return uint8_t(std::min(candidates(v, cand), 2));
}

void Tracker::trackSeed(const Vec3& seed, int64_t seedId, TrackingWorkspace& ws, FiberResult& out) const {
  out.clear();
  out.seedId = seedId;
  const Vec3 ijk = mulM(toIndex_, { seed[0] - field_.grid.origin[0], seed[1] - field_.grid.origin[1], seed[2] - field_.grid.origin[2] });
  size_t v = 0;
  if (!finite3(seed) || !nearestVoxel(ijk, v)) {
    out.seedOutsideVolume = true;
    out.stopBackward = out.stopForward = StopReason::LeftVolume;
    return;
  }
  StopReason why{};
  if (pointStop(seed, why)) {
    out.stopBackward = out.stopForward = why;
    return;
  }
  const float* cand[3];
  if (candidates(v, cand) == 0) {
    out.stopBackward = out.stopForward = StopReason::NoDirection;
    return;
  }
  // Start along the seed voxel's main peak, refined by the first integrator stage.
  Vec3 d0{ cand[0][0], cand[0][1], cand[0][2] };
  const double l0 = std::sqrt(dot(d0, d0));
  d0 = { d0[0] / l0, d0[1] / l0, d0[2] / l0 };

  trackHalf(seed, d0, maxSteps_, ws.forward, out.stopForward);
  if (params_.bidirectional)
    trackHalf(seed, { -d0[0], -d0[1], -d0[2] }, maxSteps_ - ws.forward.size(), ws.backward, out.stopBackward);
  else {
    ws.backward.clear();
    out.stopBackward = StopReason::SeedPoint;
  }

  auto& P = out.points;
  P.reserve(ws.backward.size() + 1 + ws.forward.size());
  P.assign(ws.backward.rbegin(), ws.backward.rend());
  out.seedIndex = P.size();
  P.push_back(seed);
  P.insert(P.end(), ws.forward.begin(), ws.forward.end());
  const size_t n = P.size();
  out.length = double(n - 1) * params_.stepSize;

  out.tangents.resize(n);
  out.gfa.resize(n);
  out.ismi.resize(n);
  out.wmDistance.resize(n);
  for (size_t i = 0; i < n; ++i) {
    Vec3 t;
    if (n == 1) {
      t = d0;
    } else {
      const Vec3& a = P[i == 0 ? 0 : i - 1];
      const Vec3& b = P[i + 1 == n ? n - 1 : i + 1];
      t = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
      const double l = std::sqrt(dot(t, t));
      t = { t[0] / l, t[1] / l, t[2] / l };
    }
    out.tangents[i] = { float(t[0]), float(t[1]), float(t[2]) };
    const Vec3 q = mulM(toIndex_, { P[i][0] - field_.grid.origin[0], P[i][1] - field_.grid.origin[1], P[i][2] - field_.grid.origin[2] });
    size_t vi = 0;
    nearestVoxel(q, vi); // every point passed pointStop, so it is inside
    out.gfa[i] = field_.gfa ? float(trilinear(field_.gfa, q)) : kNaNf;
    if (field_.ismi)
      out.ismi[i] = field_.ismi[vi];
    else
      out.ismi[i] = uint8_t(std::min(candidates(vi, cand), 2));
    Corners c;
    corners(field_.grid, q, c);
    double s = 0;
    for (int m = 0; m < 8; ++m)
      if (c.w[m] > 0)
        s += c.w[m] * wmDistance_[c.v[m]];
    out.wmDistance[i] = float(s);
  }
}

// ---- batch tracking -----------------------------------------------------------------------

namespace {
struct Chunk {
  std::vector<float> points, tangents, gfa, ismi, wmd, length, seedId, stop;
  std::vector<int64_t> counts;
  size_t outside = 0, tooShort = 0;
  std::array<size_t, kNumStopReasons> stops{};
};
} // namespace

Tractogram trackAll(const Tracker& tracker, const std::vector<Vec3>& seeds, int threads, int64_t seedIdOffset,
  TrackingStats* stats) {
  constexpr size_t kChunk = 32;
  const size_t numChunks = (seeds.size() + kChunk - 1) / kChunk;
  std::vector<Chunk> chunks(numChunks);
  if (threads <= 0)
    threads = int(std::max(1u, std::thread::hardware_concurrency()));
  threads = int(std::min<size_t>(size_t(threads), std::max<size_t>(numChunks, 1)));
  const double minLength = tracker.params().minLength;

  std::atomic<size_t> next{ 0 };
  std::exception_ptr error;
  std::mutex errorMutex;
  auto worker = [&]() {
    try {
      TrackingWorkspace ws;
      FiberResult f;
      for (size_t c = next++; c < numChunks; c = next++) {
        Chunk& ch = chunks[c];
        const size_t end = std::min(seeds.size(), (c + 1) * kChunk);
        for (size_t i = c * kChunk; i < end; ++i) {
          tracker.trackSeed(seeds[i], seedIdOffset + int64_t(i), ws, f);
          if (f.seedOutsideVolume)
            ++ch.outside;
          if (f.points.size() < 2 || f.length < minLength) {
            ++ch.tooShort;
            continue;
          }
          for (size_t p = 0; p < f.points.size(); ++p) {
            for (int k = 0; k < 3; ++k) {
              ch.points.push_back(float(f.points[p][size_t(k)]));
              ch.tangents.push_back(f.tangents[p][size_t(k)]);
            }
            ch.gfa.push_back(f.gfa[p]);
            ch.ismi.push_back(float(f.ismi[p]));
            ch.wmd.push_back(f.wmDistance[p]);
          }
          ch.counts.push_back(int64_t(f.points.size()));
          ch.length.push_back(float(f.length));
          ch.seedId.push_back(float(f.seedId));
          ch.stop.push_back(float(uint8_t(f.stopBackward)));
          ch.stop.push_back(float(uint8_t(f.stopForward)));
          ++ch.stops[uint8_t(f.stopBackward)];
          ++ch.stops[uint8_t(f.stopForward)];
        }
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(errorMutex);
      if (!error)
        error = std::current_exception();
      next = numChunks; // the others stop at their next chunk
    }
  };
  if (threads <= 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t)
      pool.emplace_back(worker);
    for (auto& t : pool)
      t.join();
  }
  if (error)
    std::rethrow_exception(error);

  Tractogram out;
  const PeakField& field = tracker.field();
  out.reference.voxelToRAS = field.grid.voxelToWorld();
  out.reference.dimensions = field.grid.dims;
  out.reference.voxelSize = { float(field.grid.spacing[0]), float(field.grid.spacing[1]), float(field.grid.spacing[2]) };
  out.reference.valid = true;
  NamedArray tangent{ "Tangent", 3, {} }, gfa{ "GFA", 1, {} }, ismi{ "ISMI", 1, {} }, wmd{ "WMDistance", 1, {} };
  NamedArray length{ "Length", 1, {} }, seedId{ "SeedId", 1, {} }, stop{ "StopReason", 2, {} };
  size_t np = 0, nf = 0;
  for (const Chunk& c : chunks) {
    np += c.gfa.size();
    nf += c.counts.size();
  }
  out.points.reserve(3 * np);
  out.offsets.reserve(nf + 1);
  tangent.values.reserve(3 * np);
  TrackingStats st;
  st.seeds = seeds.size();
  for (const Chunk& c : chunks) {
    out.points.insert(out.points.end(), c.points.begin(), c.points.end());
    for (int64_t n : c.counts)
      out.offsets.push_back(out.offsets.back() + n);
    tangent.values.insert(tangent.values.end(), c.tangents.begin(), c.tangents.end());
    gfa.values.insert(gfa.values.end(), c.gfa.begin(), c.gfa.end());
    ismi.values.insert(ismi.values.end(), c.ismi.begin(), c.ismi.end());
    wmd.values.insert(wmd.values.end(), c.wmd.begin(), c.wmd.end());
    length.values.insert(length.values.end(), c.length.begin(), c.length.end());
    seedId.values.insert(seedId.values.end(), c.seedId.begin(), c.seedId.end());
    stop.values.insert(stop.values.end(), c.stop.begin(), c.stop.end());
    st.seedsOutsideVolume += c.outside;
    st.tooShort += c.tooShort;
    for (int r = 0; r < kNumStopReasons; ++r)
      st.stops[size_t(r)] += c.stops[size_t(r)];
  }
  st.fibers = nf;
  out.pointData = { std::move(tangent), std::move(gfa), std::move(ismi), std::move(wmd) };
  out.cellData = { std::move(length), std::move(seedId), std::move(stop) };
  st.warnings = tracker.warnings();
  if (st.seedsOutsideVolume > 0)
    st.warnings.push_back("Tracking: " + std::to_string(st.seedsOutsideVolume) + " of " + std::to_string(st.seeds) +
      " seeds lie outside the volume (or are not finite) and give no fibers");
  if (seeds.empty())
    st.warnings.push_back("Tracking: no seed points");
  if (stats)
    *stats = std::move(st);
  return out;
}

// ---- seeding ------------------------------------------------------------------------------

std::vector<Vec3> seedsInSphere(const VoxelGrid& grid, const Vec3& center, double radius, int seedsPerVoxel, uint64_t seed) {
  checkSeeding(grid, seedsPerVoxel, "seedsInSphere");
  require(finite3(center), "seedsInSphere: the centre is not finite");
  require(std::isfinite(radius) && radius > 0, "seedsInSphere: radius must be positive (mm), got " + num(radius));
  std::array<double, 9> inv{};
  invert3(indexToWorldMatrix(grid), inv);
  const Vec3 c = grid.worldToIndex(center);
  Vec3 lo{}, hi{};
  for (int a = 0; a < 3; ++a) {
    // Extent of a sphere along index axis a: radius * |row a of the inverse|.
    const double e = radius * std::sqrt(inv[size_t(3 * a)] * inv[size_t(3 * a)] +
      inv[size_t(3 * a + 1)] * inv[size_t(3 * a + 1)] + inv[size_t(3 * a + 2)] * inv[size_t(3 * a + 2)]);
    lo[size_t(a)] = c[size_t(a)] - e;
    hi[size_t(a)] = c[size_t(a)] + e;
  }
  const double r2 = radius * radius;
  return seedsInIndexBox(grid, lo, hi, seedsPerVoxel, seed, [&](const Vec3& w) {
    const Vec3 d{ w[0] - center[0], w[1] - center[1], w[2] - center[2] };
    return dot(d, d) <= r2;
  });
}

std::vector<Vec3> seedsInBox(const VoxelGrid& grid, const Vec3& boxMin, const Vec3& boxMax, int seedsPerVoxel, uint64_t seed) {
  checkSeeding(grid, seedsPerVoxel, "seedsInBox");
  require(finite3(boxMin) && finite3(boxMax), "seedsInBox: box corners are not finite");
  for (int a = 0; a < 3; ++a)
    require(boxMin[size_t(a)] <= boxMax[size_t(a)],
      "seedsInBox: boxMin[" + std::to_string(a) + "] > boxMax[" + std::to_string(a) + "]");
  Vec3 lo{ 1e300, 1e300, 1e300 }, hi{ -1e300, -1e300, -1e300 };
  for (int corner = 0; corner < 8; ++corner) {
    const Vec3 w{ corner & 1 ? boxMax[0] : boxMin[0], corner & 2 ? boxMax[1] : boxMin[1], corner & 4 ? boxMax[2] : boxMin[2] };
    const Vec3 c = grid.worldToIndex(w);
    for (int a = 0; a < 3; ++a) {
      lo[size_t(a)] = std::min(lo[size_t(a)], c[size_t(a)]);
      hi[size_t(a)] = std::max(hi[size_t(a)], c[size_t(a)]);
    }
  }
  return seedsInIndexBox(grid, lo, hi, seedsPerVoxel, seed, [&](const Vec3& w) {
    for (int a = 0; a < 3; ++a)
      if (w[size_t(a)] < boxMin[size_t(a)] || w[size_t(a)] > boxMax[size_t(a)])
        return false;
    return true;
  });
}

std::vector<Vec3> seedsFromMask(const VoxelGrid& grid, const uint8_t* mask, int seedsPerVoxel, uint64_t seed) {
  checkSeeding(grid, seedsPerVoxel, "seedsFromMask");
  require(mask != nullptr, "seedsFromMask: the seed mask is null");
  std::vector<Vec3> out;
  for (int k = 0; k < grid.dims[2]; ++k)
    for (int j = 0; j < grid.dims[1]; ++j)
      for (int i = 0; i < grid.dims[0]; ++i) {
        const size_t v = grid.linearIndex(i, j, k);
        if (!mask[v])
          continue;
        for (int s = 0; s < seedsPerVoxel; ++s) {
          const Vec3 jt = jitter(seed, v, s);
          out.push_back(grid.indexToWorld({ i + jt[0], j + jt[1], k + jt[2] }));
        }
      }
  return out;
}

std::pair<size_t, size_t> seedRangeForRank(size_t numSeeds, int rank, int numRanks) {
  require(numRanks >= 1 && rank >= 0 && rank < numRanks,
    "seedRangeForRank: rank " + std::to_string(rank) + " of " + std::to_string(numRanks) + " is out of range");
  const size_t q = numSeeds / size_t(numRanks), r = numSeeds % size_t(numRanks);
  const size_t R = size_t(rank);
  const size_t begin = R * q + std::min(R, r);
  return { begin, begin + q + (R < r ? 1 : 0) };
}

} // namespace be
