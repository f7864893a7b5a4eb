// Intersection marking (paper §4.2.1): a hull and a second bundle (its fibers or its hull)
// are rasterized on one sparse grid; their overlap is the intersection of the two solids.
#pragma once
#include "be/FiberHull.h"
#include "be/GeometryTypes.h"

#include <array>
#include <string>
#include <vector>

namespace be {

struct BundleIntersectionParams {
  /// Voxel edge (mm) of the common grid. <= 0: automatic from the hull's extent (longest side
  /// of its bounding box / 100, at least 0.05 mm).
  double voxelSize = 0;
  /// How a second bundle given as fibers becomes a solid: its hull volume (rasterization,
  /// closing, dilation; no surface is extracted). Its voxelSize is ignored.
  FiberHullParams fiberHull;
};

/// A dense mask on an axis-aligned grid: voxel (i,j,k) is centred at origin + spacing*(i,j,k)
/// and stored at i + dims[0]*(j + dims[1]*k).
struct OverlapImage {
  std::array<int, 3> dims{ 0, 0, 0 };
  std::array<double, 3> origin{ 0, 0, 0 };
  double spacing = 1;
  std::vector<uint8_t> mask; ///< 1 inside both bundles, 0 elsewhere
};

struct BundleIntersectionResult {
  /// Per hull point: the distance (mm) along the hull surface to the boundary of the overlap
  /// region on it, negative inside the other bundle; a shader can draw Overlap < 0 transparent
  /// and |Overlap| < w as the outline. Hull parts with no boundary at all get -/+ the hull's
  /// bounding-box diagonal (entirely inside / outside the other bundle).
  std::vector<float> overlap;
  double overlapVolume = 0; ///< mm^3, volume of the intersection of the two solids
  double hullVolume = 0;    ///< mm^3, of the rasterized hull (for ratios)
  OverlapImage image;       ///< over the hull's bounding box plus one voxel
  double voxelSize = 0;
  std::vector<std::string> warnings;
};

/// The overlap of hull (a closed surface) with the other bundle, given either as fibers
/// (otherFibers) or as a closed surface (otherSurface); exactly one of them must be set.
/// Throws GeometryError on unusable input and Aborted when progress returns false.
BundleIntersectionResult intersectBundles(const MeshView& hull, const FiberView* otherFibers,
  const MeshView* otherSurface, const BundleIntersectionParams& params = {},
  const ProgressCallback& progress = {});

} // namespace be
