// In-memory tractogram: streamlines as one flat point buffer plus offsets (like nibabel's
// ArraySequence), with named per-point and per-streamline arrays. Points are world RAS mm.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace be {

struct NamedArray {
  std::string name;
  int components = 1;
  std::vector<float> values; ///< tuples * components, tuple-major
};

/// Spatial reference a .trk needs (and .trx stores). Identity/zero when unknown.
struct VolumeReference {
  std::array<double, 16> voxelToRAS{ 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1 }; ///< row-major 4x4
  std::array<int, 3> dimensions{ 1, 1, 1 };
  std::array<float, 3> voxelSize{ 1.f, 1.f, 1.f };
  bool valid = false; ///< true when read from a file header or set by the user
};

struct Tractogram {
  std::vector<float> points;    ///< x,y,z per point, RAS mm
  std::vector<int64_t> offsets; ///< size numStreamlines()+1, offsets[0]==0, offsets.back()==numPoints()
  std::vector<NamedArray> pointData;
  std::vector<NamedArray> cellData;
  VolumeReference reference;

  Tractogram() : offsets{ 0 } {}
  size_t numPoints() const { return points.size() / 3; }
  size_t numStreamlines() const { return offsets.empty() ? 0 : offsets.size() - 1; }
  /// Checks internal consistency (offsets monotone, array sizes); throws std::logic_error.
  void validate() const;
};

} // namespace be
