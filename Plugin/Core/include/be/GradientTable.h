// Diffusion gradient tables: FSL bvals/bvecs parsing and the FSL-to-world convention.
#pragma once
#include <array>
#include <string>
#include <vector>

namespace be {

struct GradientTable {
  std::vector<double> bvalues;                 ///< s/mm^2
  std::vector<std::array<double, 3>> directions; ///< unit vectors (zero for b=0)
};

/// Parses FSL files: bvals (one row, whitespace/comma separated), bvecs (3 rows of N, or N rows
/// of 3). Throws be::FormatError naming the file on NaN/Inf, ragged rows, count mismatch
/// between the two files or non-unit (and non-zero) vectors (tolerance 1e-2; vectors are renormalised).
GradientTable readFSLGradients(const std::string& bvalsPath, const std::string& bvecsPath);
GradientTable parseFSLGradients(const std::string& bvalsText, const std::string& bvecsText,
  const std::string& bvalsName = "<bvals>", const std::string& bvecsName = "<bvecs>");

/// FSL bvecs live in the image's voxel axes, with x flipped when the voxel-to-world matrix has a
/// positive determinant (radiological storage assumed by FSL). Returns world (RAS) directions:
/// g_world = R * F * g_fsl, R = voxelToWorld's 3x3 with columns normalised, F = diag(-1,1,1) if det>0.
/// voxelToWorld is row-major 4x4 (only the 3x3 part is used).
std::vector<std::array<double, 3>> fslToWorld(const std::vector<std::array<double, 3>>& bvecs,
  const std::array<double, 16>& voxelToWorld);
/// Inverse of fslToWorld (for writing bvecs a NIfTI with that affine understands).
std::vector<std::array<double, 3>> worldToFSL(const std::vector<std::array<double, 3>>& dirs,
  const std::array<double, 16>& voxelToWorld);

/// Writes FSL bvals/bvecs text files (bvecs as 3 rows).
void writeFSLGradients(const std::string& bvalsPath, const std::string& bvecsPath, const GradientTable& g);

/// n unit directions spread evenly over a hemisphere (deterministic: Fibonacci lattice refined by
/// electrostatic repulsion of antipodal pairs), as scanners use for HARDI.
std::vector<std::array<double, 3>> hemisphereDirections(int n);

} // namespace be
