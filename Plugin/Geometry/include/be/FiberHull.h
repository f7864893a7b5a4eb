// Fiber hull (paper §3.3, after Merhof et al. 2009): volume rasterization of the fibers (exact
// distance to the polylines in a sparse band), volume filtering (closing and dilation as
// offsets of signed distances, OpenVDB fast sweeping), surface extraction (OpenVDB's dual
// mesher, verified closed, manifold and free of self-intersections, with marching tetrahedra,
// which guarantee all three, as the fallback) and surface smoothing (Taubin or Laplacian) that
// may not enter the rasterized fiber volume. Sparse OpenVDB grids throughout.
#pragma once
#include "be/GeometryTypes.h"

#include <string>
#include <vector>

namespace be {

struct FiberHullParams {
  /// Voxel edge (mm). <= 0: automatic, the longest side of the fibers' bounding box / 100
  /// (at least 0.05 mm), or 1 mm when the box is degenerate.
  double voxelSize = 0;
  /// Fibers are rasterized as tubes of this radius (mm). <= 0: one voxel.
  double fiberRadius = 0;
  /// Morphological closing of the fiber volume by a ball of this radius (voxels): fills the
  /// gaps between fibers.
  int closingSteps = 2;
  /// Extra dilation by a ball of this radius (voxels) after the closing.
  int dilationSteps = 0;
  /// Surface smoothing passes (0: none).
  int smoothingIterations = 20;
  /// Step of each pass, in (0, 1]: the fraction of the way to the neighbours' centroid.
  double smoothingStrength = 0.5;
  enum class Smoothing { Taubin = 0, Laplacian = 1 };
  /// Taubin (lambda|mu, no shrinkage) or plain Laplacian (shrinks).
  Smoothing smoothing = Smoothing::Taubin;
  /// No vertex may move into the rasterized fiber volume while the surface is smoothed.
  bool keepOutsideFibers = true;
  /// Surfaces of voids inside the hull are dropped, so every hull is a solid.
  bool fillCavities = true;
  enum class Extraction { Automatic = 0, MarchingTetrahedra = 1 };
  /// Automatic: OpenVDB's dual mesher when its surface passes the checks, else marching
  /// tetrahedra; MarchingTetrahedra: always (about three times the triangles).
  Extraction extraction = Extraction::Automatic;
};

struct FiberHullResult {
  /// All hulls: one closed, manifold, outward-oriented surface per bundle and connected
  /// component, with point normals.
  TriangleMesh mesh;
  std::vector<int32_t> triangleBundle;    ///< bundle label per triangle (0 without labels)
  std::vector<int32_t> triangleComponent; ///< hull number per triangle, 0.. in output order
  int numComponents = 0;
  double voxelSize = 0;   ///< mm, as used
  double fiberRadius = 0; ///< mm, as used
  /// Volume of the rasterized fibers (voxels whose centre lies within fiberRadius of a fiber)
  /// and of the hulls (mm^3).
  double fiberVolume = 0;
  double hullVolume = 0;
  size_t activeVoxels = 0; ///< largest active voxel count of the sparse grids (memory indicator)
  /// Bytes the sparse grids held at their largest (OpenVDB's own count of its tree memory;
  /// the surface and the fibers' buffers come on top).
  size_t peakGridBytes = 0;
  std::vector<std::string> warnings;
};

/// The automatic voxel size for these fibers (see FiberHullParams::voxelSize).
double automaticVoxelSize(const FiberView& fibers);

/// Computes the hulls. fiberLabels (optional, numFibers entries) groups fibers into bundles:
/// each bundle gets its own hulls. Fibers with a single point are rasterized as balls;
/// non-finite points are skipped (both produce warnings). Throws GeometryError on unusable
/// input (no finite points, bad parameters, a grid that would be too large) and Aborted when
/// progress returns false.
FiberHullResult computeFiberHull(const FiberView& fibers, const FiberHullParams& params,
  const int32_t* fiberLabels = nullptr, const ProgressCallback& progress = {});

} // namespace be
