// Readers and writers for TrackVis .trk, MRtrix .tck and TRX .trx. All readers validate every
// header field against the real file/buffer size before allocating and throw be::FormatError
// (message names the file and the problem) on bad input.
#pragma once
#include "be/Tractogram.h"

#include <cstddef>
#include <cstdint>
#include <string>

namespace be {

struct TractogramReadOptions {
  /// Streamlines with fewer points are dropped (counted in ReadReport). Zero-length
  /// streamlines are always dropped.
  int minPoints = 1;
  /// Streamlines containing NaN/Inf coordinates are dropped (counted) instead of failing.
  bool dropNonFinite = true;
};

/// What a reader skipped or repaired; wrappers turn non-empty reports into warnings.
struct ReadReport {
  size_t droppedEmpty = 0;
  size_t droppedShort = 0;
  size_t droppedNonFinite = 0;
  std::string notes; ///< human-readable extra warnings, may be empty
};

// --- MRtrix .tck (Float32/Float64, LE/BE) ---
Tractogram readTck(const std::string& path, const TractogramReadOptions& opt = {}, ReadReport* report = nullptr);
Tractogram readTckBuffer(const uint8_t* data, size_t size, const std::string& name = "<memory>",
  const TractogramReadOptions& opt = {}, ReadReport* report = nullptr);
/// Writes Float32LE; per-point/per-streamline arrays are not stored (tck has none).
void writeTck(const std::string& path, const Tractogram& t);

// --- TrackVis .trk (v1, v2; little or big endian) ---
Tractogram readTrk(const std::string& path, const TractogramReadOptions& opt = {}, ReadReport* report = nullptr);
Tractogram readTrkBuffer(const uint8_t* data, size_t size, const std::string& name = "<memory>",
  const TractogramReadOptions& opt = {}, ReadReport* report = nullptr);
/// Writes v2, little-endian, with t.reference; if it is invalid, a 1 mm identity grid whose dims
/// cover the points (its origin moves to floor(min) on axes with negative coordinates).
/// pointData/cellData become scalars/properties (max 10 names each; more than one component
/// is stored with nibabel's "name\0N" encoding). Throws FormatError when they do not fit.
void writeTrk(const std::string& path, const Tractogram& t);

// --- TRX (.trx zip, or an unzipped .trx directory) ---
Tractogram readTrx(const std::string& path, const TractogramReadOptions& opt = {}, ReadReport* report = nullptr);
Tractogram readTrxBuffer(const uint8_t* data, size_t size, const std::string& name = "<memory>",
  const TractogramReadOptions& opt = {}, ReadReport* report = nullptr);
/// Writes a stored (uncompressed) zip: header.json from t.reference, positions.3.float32,
/// offsets.uint64 (NB_STREAMLINES+1 entries, with the NB_VERTICES sentinel of the current spec),
/// dpv/<name>.<ncomp>.float32 and dps/<name>.<ncomp>.float32.
void writeTrx(const std::string& path, const Tractogram& t);

/// Dispatch on extension (.tck, .trk, .trx; case-insensitive).
Tractogram readTractogram(const std::string& path, const TractogramReadOptions& opt = {}, ReadReport* report = nullptr);

} // namespace be
