// Distance coloring (paper §3.4): per fiber point, the signed distance to a surface, by
// default the fibers' own hull.
#pragma once
#include "be/FiberHull.h"
#include "be/GeometryTypes.h"

#include <string>
#include <vector>

namespace be {

struct FiberDistanceResult {
  /// Per point of fibers.points (all numPoints, whether or not a polyline uses them): mm,
  /// negative inside the surface (unsigned when isSigned is false); NaN for non-finite points.
  std::vector<float> distance;
  bool isSigned = true;
  /// The hull the distances refer to when no surface was given (empty otherwise), and the
  /// bundle label of each of its triangles.
  TriangleMesh hull;
  std::vector<int32_t> hullTriangleBundle;
  std::vector<std::string> warnings;
};

/// Distances of the fiber points to surface, or, when surface is null, to the hull of the
/// fibers computed with hullParams (fiberLabels as for computeFiberHull: each bundle's
/// hull; the distance is then to the union of the hulls). A surface that is not closed
/// gives unsigned distances and a warning. Throws GeometryError on unusable input (no
/// points, no usable surface) and Aborted when progress returns false.
FiberDistanceResult computeFiberDistance(const FiberView& fibers, const MeshView* surface,
  const FiberHullParams& hullParams = {}, const int32_t* fiberLabels = nullptr,
  const ProgressCallback& progress = {});

} // namespace be
