// Distance from points to a triangle surface: a 4-wide bounding-volume hierarchy over the
// triangles (oriented boxes along each patch's mean normal), exact point-triangle closest
// points, and the sign from the angle-weighted pseudonormal of the closest feature (Baerentzen
// & Aanaes 2005), which is correct for any closed, consistently oriented surface. The search
// stops once no unvisited triangle can be more than 0.02 mm closer, so every distance is the
// exact distance to some triangle and at most 0.02 mm above the true minimum. No grid is
// involved: far from the surface it is as accurate as near it.
#pragma once
#include "be/GeometryTypes.h"

#include <memory>
#include <string>

namespace be {

class SurfaceDistance {
public:
  /// Builds the search structure over a copy of the surface. Bit-identical points are merged
  /// (sources such as a ParaView Sphere duplicate seam points) and triangles with a repeated
  /// point dropped. A closed manifold surface whose triangles disagree in orientation is
  /// reoriented, and one that encloses negative volume (inward normals) flipped. Anything
  /// else (open, non-manifold) gives unsigned distances; unsignedReason() says why. Throws
  /// GeometryError when no usable triangle is left.
  explicit SurfaceDistance(const MeshView& surface);
  ~SurfaceDistance();
  SurfaceDistance(const SurfaceDistance&) = delete;
  SurfaceDistance& operator=(const SurfaceDistance&) = delete;

  /// True when distances are signed (negative inside).
  bool isSigned() const;
  /// Why distances are unsigned (empty when signed).
  const std::string& unsignedReason() const;
  /// Set when the surface was reoriented (a note for the user).
  const std::string& orientationNote() const;
  size_t numTriangles() const;

  /// Distance (mm) of one point; negative inside when isSigned().
  double distance(const double p[3]) const;
  /// Distances of n points (xyz floats) into out, in parallel. Points in polyline order run
  /// fastest (each query starts from the previous point's closest triangle). Non-finite
  /// points get NaN. Throws Aborted when progress returns false.
  void distances(const float* points, size_t n, float* out, const ProgressCallback& progress = {}) const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

} // namespace be
