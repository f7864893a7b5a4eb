// Deterministic HARDI fiber tracking along per-voxel peak directions (VTK-free).
//
// Method (after distance-based HARDI deterministic tractography): streamlines follow the ODF
// maxima ("peaks") of a HARDI model; the anisotropy index (ISMI: 0 isotropic, 1 single fibre,
// 2 multiple fibres) tells single- from multiple-fibre voxels: in a single-fibre voxel the
// main peak is followed, in a multiple-fibre voxel the peak closest to the incoming
// direction. The distance of every point to the white-matter boundary is computed during
// tracking from an exact Euclidean distance transform of the white-matter mask.
//
// Everything here is deterministic: a fiber depends only on its seed point, the field and the
// parameters, never on the thread or rank that tracked it, and seed jitter is a hash of the
// voxel index, so seed lists do not depend on how they are split either.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "be/Tractogram.h"

namespace be {

using Vec3 = std::array<double, 3>;

/// Image geometry, VTK/ITK style: world = origin + D * (spacing .* ijk), D row-major, voxel
/// (i,j,k) at linear index i + nx*(j + ny*k). Continuous index ijk = (0,0,0) is the centre of
/// the first voxel; the volume covers [-0.5, n-0.5] along each axis.
struct VoxelGrid {
  std::array<int, 3> dims{ 1, 1, 1 };
  std::array<double, 3> origin{ 0, 0, 0 };
  std::array<double, 3> spacing{ 1, 1, 1 };
  std::array<double, 9> direction{ 1, 0, 0, 0, 1, 0, 0, 0, 1 };

  size_t numVoxels() const { return size_t(dims[0]) * size_t(dims[1]) * size_t(dims[2]); }
  size_t linearIndex(int i, int j, int k) const {
    return size_t(i) + size_t(dims[0]) * (size_t(j) + size_t(dims[1]) * size_t(k));
  }
  Vec3 indexToWorld(const Vec3& ijk) const;
  /// Inverse of indexToWorld (uses the inverse of D; D need not be orthonormal).
  Vec3 worldToIndex(const Vec3& world) const;
  /// True when the continuous index lies in the volume, [-0.5, n-0.5] on each axis (NaN: false).
  bool containsIndex(const Vec3& ijk) const;
  /// Throws std::invalid_argument naming the bad field (dims < 1, spacing <= 0 or not finite,
  /// singular or non-finite direction).
  void validate() const;
  /// 4x4 row-major voxel-to-world matrix, as VolumeReference::voxelToRAS.
  std::array<double, 16> voxelToWorld() const;
};

/// Per-voxel peak field, the HARDI model's output arrays. Pointers are not owned and must
/// outlive every Tracker built on them. Directions are in the world frame.
struct PeakField {
  VoxelGrid grid;
  const float* peaks = nullptr;       ///< 9 floats/voxel: up to 3 directions, zero vector if absent (required)
  const uint8_t* peakCount = nullptr; ///< peaks used per voxel (nullable: the non-zero vectors count)
  const float* peakValues = nullptr;  ///< 3 floats/voxel; the largest is the main peak (nullable: peak 0 is main)
  const float* gfa = nullptr;         ///< nullable: no anisotropy stop, GFA point array is NaN
  const uint8_t* ismi = nullptr;      ///< 0 isotropic / 1 single / 2 multiple (nullable: from the peak count)
  const uint8_t* mask = nullptr;      ///< tracking mask, nonzero = inside (nullable: none)
};

/// Why one end of a fiber stopped. Values are stable (written to the StopReason array).
enum class StopReason : uint8_t {
  LeftVolume = 0,    ///< the next point (or an integrator stage) is outside the volume, or the seed is
  OutsideMask = 1,   ///< the next point's voxel is outside the tracking mask
  LowAnisotropy = 2, ///< the interpolated GFA at the next point is below gfaThreshold
  Isotropic = 3,     ///< the next point's voxel has ISMI == 0
  MaxAngle = 4,      ///< the step would turn more than maxAngle, or no peak lies within the angle limits
  MaxLength = 5,     ///< the fiber reached maxLength
  NoDirection = 6,   ///< no usable (non-zero, finite) peak around the point
  SeedPoint = 7,     ///< the end is the seed itself (bidirectional off)
};
constexpr int kNumStopReasons = 8;
/// "LeftVolume", "OutsideMask", ... ("Unknown" for out-of-range values).
const char* stopReasonName(StopReason r);

struct TrackingParams {
  enum Integrator : int { RK2 = 0, RK4 = 1 };
  /// Direction at a point: Trilinear interpolates, with trilinear weights, the peak closest to
  /// the incoming direction in each of the 8 surrounding voxels (sign-aligned, peaks farther
  /// than peakAngle ignored); Nearest takes that peak in the nearest voxel only.
  enum Interpolation : int { Trilinear = 0, Nearest = 1 };

  double stepSize = 0.5;        ///< mm, > 0
  Integrator integrator = RK2;
  Interpolation interpolation = Trilinear;
  double maxAngle = 45.0;       ///< degrees, largest direction change per step, (0, 180]
  /// degrees, (0, 90]: in each voxel around the point, the peak closest to the incoming
  /// direction is used only if it lies within peakAngle of it (min with maxAngle). This keeps
  /// spurious and biased peaks of crossing voxels, and a crossing bundle's single-fibre
  /// voxels at bundle edges, out of the interpolation. Where no surrounding voxel has such a
  /// peak (sharp bends, strong noise) and peakAngleFallback is set, the cone widens to
  /// maxAngle for that point.
  double peakAngle = 15.0;
  bool peakAngleFallback = true;
  /// mm. The reference direction against which each voxel's peak is chosen (closest) and the
  /// peakAngle / maxAngle cones are tested: the fiber's own direction over the last
  /// referenceLength of its path (the chord from the point that far back to the current
  /// point), for every integrator stage. Each stage then takes a second pass with its first
  /// result as the reference: the chord decides which population the fiber is in, the second
  /// pass centres the cone on the local field direction so that it follows real bends (the
  /// chord lags the tangent by half the turn over referenceLength). Negative (default): one
  /// voxel, the smallest spacing, the scale the data resolve. 0 (or shorter than half a
  /// step): one pass against the last step's direction for the first stage and the previous
  /// stage's for the later ones (the behaviour before this option). Why: with the last step
  /// as reference the cone moves with the fiber, so in a crossing a few noise-merged or
  /// biased voxel peaks lying between the two populations can turn it by up to peakAngle per
  /// step and hand it over to the other bundle within a few steps (measured with CSD at 45
  /// degrees, SNR 20: a 3 -> 13 -> 18 -> 34 -> 41 degree turn over 3 mm); a chord over one
  /// voxel is not moved by sub-voxel noise. Until the fiber is referenceLength long the last
  /// step is the reference. The per-step maxAngle stop still compares consecutive steps.
  double referenceLength = -1.0;
  double minLength = 10.0;      ///< mm; trackAll drops shorter fibers
  double maxLength = 300.0;     ///< mm, finite, both halves together
  double gfaThreshold = 0.1;    ///< stop where interpolated GFA < this (when GFA is given)
  bool useIsmi = true;          ///< stop on ISMI 0, main peak only in ISMI 1 voxels (when ISMI is given)
  bool bidirectional = true;    ///< track both ways from each seed

  /// Throws std::invalid_argument with a message naming the parameter.
  void validate() const;
};

/// One tracked fiber. Points run from the backward end through the seed to the forward end.
struct FiberResult {
  std::vector<Vec3> points;
  std::vector<std::array<float, 3>> tangents; ///< unit, central differences
  std::vector<float> gfa;                     ///< interpolated GFA (NaN without GFA)
  std::vector<uint8_t> ismi;                  ///< nearest voxel's ISMI (or 0/1/2 from the peak count)
  std::vector<float> wmDistance;              ///< mm, signed: > 0 inside white matter
  double length = 0;                          ///< mm, (points - 1) * stepSize
  int64_t seedId = -1;
  size_t seedIndex = 0;                       ///< index of the seed in points
  StopReason stopBackward = StopReason::NoDirection; ///< at points.front()
  StopReason stopForward = StopReason::NoDirection;  ///< at points.back()
  bool seedOutsideVolume = false;
  void clear();
};

/// Per-thread scratch space for Tracker::trackSeed.
struct TrackingWorkspace {
  std::vector<Vec3> backward, forward;
};

class Tracker {
public:
  /// Validates the field and the parameters (std::invalid_argument, message naming what is
  /// wrong) and computes the white-matter distance map. Non-fatal problems (NaN peaks, no
  /// white matter, step larger than a voxel) are collected in warnings().
  Tracker(const PeakField& field, const TrackingParams& params);

  /// Tracks one seed (world mm). Thread-safe: const, all scratch memory is in ws and out.
  /// A seed outside the volume (or NaN) gives no points and StopReason::LeftVolume; a seed
  /// failing the stopping criteria gives no points and that reason.
  void trackSeed(const Vec3& seed, int64_t seedId, TrackingWorkspace& ws, FiberResult& out) const;

  const PeakField& field() const { return field_; }
  const TrackingParams& params() const { return params_; }
  const std::vector<std::string>& warnings() const { return warnings_; }
  /// The signed white-matter distance map (mm, > 0 inside), one float per voxel.
  const std::vector<float>& wmDistanceMap() const { return wmDistance_; }
  /// The white-matter mask the distance map was computed from (1 = white matter).
  const std::vector<uint8_t>& wmMask() const { return wmMask_; }

  // Sampling helpers (public for tests and for the VTK filter's probes).
  float sampleGfa(const Vec3& world) const;
  float sampleWMDistance(const Vec3& world) const;
  uint8_t sampleIsmi(const Vec3& world) const;

private:
  enum class Dir { Ok, None, Angle, Outside };
  /// twoPass: choose again with the first result as the reference (same voxels, same candidates).
  Dir direction(const Vec3& x, const Vec3& incoming, Vec3& out, bool twoPass = false) const;
  int candidates(size_t v, const float* out[3]) const;
  bool pointStop(const Vec3& x, StopReason& why) const;
  void trackHalf(Vec3 x, Vec3 dir, size_t maxSteps, std::vector<Vec3>& pts, StopReason& why) const;
  double trilinear(const float* data, const Vec3& ijk) const;
  bool nearestVoxel(const Vec3& ijk, size_t& v) const;

  PeakField field_;
  TrackingParams params_;
  std::array<double, 9> toIndex_{}; ///< inverse of D*diag(spacing)
  double cosMaxAngle_ = 0, cosPeakAngle_ = 0;
  size_t maxSteps_ = 0;
  size_t referenceSteps_ = 0; ///< referenceLength in steps (0: the last step is the reference)
  std::vector<float> wmDistance_;
  std::vector<uint8_t> wmMask_;
  std::vector<std::string> warnings_;
};

struct TrackingStats {
  size_t seeds = 0;              ///< seeds given
  size_t seedsOutsideVolume = 0; ///< of which outside the volume (or not finite)
  size_t fibers = 0;             ///< fibers kept (length >= minLength, at least 2 points)
  size_t tooShort = 0;           ///< fibers dropped for minLength (or fewer than 2 points)
  std::array<size_t, kNumStopReasons> stops{}; ///< kept fibers' ends, by reason
  std::vector<std::string> warnings;           ///< the Tracker's plus seeding problems
};

/// Tracks seeds[i] with seed id seedIdOffset + i on `threads` std::threads (<= 0: hardware
/// concurrency) and returns the fibers in seed order, fibers shorter than minLength dropped.
/// Point arrays: Tangent (3), GFA, ISMI, WMDistance; cell arrays: Length (mm), SeedId,
/// StopReason (2 components: backward end = first point, forward end = last point; values
/// of StopReason). Identical bytes for every thread count; tracking a partition of the seeds
/// (with matching seedIdOffset) and concatenating equals tracking them all at once. SeedId is
/// stored as float (exact below 2^24).
Tractogram trackAll(const Tracker& tracker, const std::vector<Vec3>& seeds, int threads = 0,
  int64_t seedIdOffset = 0, TrackingStats* stats = nullptr);

/// Seeds jittered uniformly inside voxels, seedsPerVoxel per voxel (>= 1), the jitter a hash
/// of (seed, voxel index, sample): the same points whatever the order or partition of the
/// work. Ordered by voxel linear index, then sample. Throw std::invalid_argument on bad input.
/// Points inside the sphere (world centre, radius mm > 0).
std::vector<Vec3> seedsInSphere(const VoxelGrid& grid, const Vec3& center, double radius,
  int seedsPerVoxel, uint64_t seed = 0);
/// Points inside the axis-aligned world box [boxMin, boxMax].
std::vector<Vec3> seedsInBox(const VoxelGrid& grid, const Vec3& boxMin, const Vec3& boxMax,
  int seedsPerVoxel, uint64_t seed = 0);
/// Points in the voxels where mask (one byte per voxel) is nonzero.
std::vector<Vec3> seedsFromMask(const VoxelGrid& grid, const uint8_t* mask, int seedsPerVoxel,
  uint64_t seed = 0);

/// The [begin, end) slice of numSeeds seeds that rank `rank` of numRanks tracks: contiguous,
/// in order, sizes differing by at most one. Concatenating ranks 0..numRanks-1 gives all.
std::pair<size_t, size_t> seedRangeForRank(size_t numSeeds, int rank, int numRanks);

/// Exact squared Euclidean distance (mm^2) from every voxel centre to the nearest voxel
/// centre where `sites` is nonzero (Felzenszwalb-Huttenlocher, separable, anisotropic
/// spacing; the direction matrix is assumed orthonormal). With exteriorIsSite, everything
/// outside the volume counts as a site. Infinity where no site exists.
std::vector<float> squaredDistanceTransform(const VoxelGrid& grid, const uint8_t* sites, bool exteriorIsSite);

/// Signed distance (mm) to the boundary of the mask (nonzero = inside), > 0 inside, < 0
/// outside, the boundary half-way between an inside and an outside voxel centre (distance
/// to the nearest opposite voxel centre minus half the smallest spacing). Outside the
/// volume counts as outside the mask. NaN everywhere when the mask is empty.
std::vector<float> signedDistanceMap(const VoxelGrid& grid, const uint8_t* mask);

} // namespace be
