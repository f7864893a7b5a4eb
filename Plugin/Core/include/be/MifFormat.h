// MRtrix image format (.mif, .mif.gz): header parsing and voxel reading, VTK-free.
// Format: https://mrtrix.readthedocs.io/en/latest/getting_started/image_data.html
// (text header "mrtrix image", key: value lines up to "END", then the data at "file: . OFFSET"
// or in a separate file).
#pragma once
#include <array>
#include <string>
#include <vector>

namespace be {

struct MifHeader {
  std::vector<long long> dim;    ///< size along each axis (at least 3)
  std::vector<double> vox;       ///< voxel size per axis (mm for the spatial ones)
  /// layout: per axis, the stride rank (0 = fastest in the file) and whether the axis is
  /// stored reversed ("-" in the header)
  std::vector<int> rank;
  std::vector<bool> reversed;
  std::string datatype;          ///< e.g. "Float32LE"
  std::array<double, 12> transform{ 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0 }; ///< 3x4 rows, scanner mm
  double scaleOffset = 0, scaleMultiplier = 1;
  std::string dataFile;          ///< the file holding the voxels (the header's own file for ".")
  long long dataOffset = 0;
  std::vector<std::array<double, 4>> dwScheme; ///< dw_scheme rows (gx gy gz b, scanner frame)
};

/// Reads and checks the header of PATH (.mif or .mif.gz). Throws be::FormatError.
MifHeader readMifHeader(const std::string& path);

/// Voxel-to-scanner (RAS mm) affine of the first three axes, row-major 4x4: MRtrix's
/// transform times diag(vox), so index (i,j,k) along the header's axes maps to world.
std::array<double, 16> mifVoxelToRAS(const MifHeader& h);

/// All voxels as float, scaled (offset + multiplier * value), ordered with axis 0 fastest,
/// then 1, 2, and the 4th axis (volumes) interleaved per voxel: out[(i + nx*(j + ny*k)) * nv + v].
/// Dimensions beyond the 4th must be 1. Throws be::FormatError (truncated data, bad type).
std::vector<float> readMifData(const std::string& path, const MifHeader& h);

} // namespace be
