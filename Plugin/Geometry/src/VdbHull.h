// Internal: the sparse-volume stages of the hull, shared by FiberHull, FiberDistance and
// BundleIntersection. Index space of every grid: voxel centres at integer multiples of the
// voxel size h (world = index * h), so grids of one run line up.
#pragma once
#include "be/FiberHull.h"
#include "Progress.h"

#include <openvdb/openvdb.h>

#include <array>
#include <limits>
#include <string>
#include <vector>

namespace be {
namespace detail {

/// Fibers rasterized and closed. fiberSdf: distance to the fiber polylines minus the radius
/// (mm; negative inside the tubes), exact up to the closest-segment propagation, in a band
/// reaching `band` mm outside the tubes. hullSdf: signed distance of the closed (and dilated)
/// fiber volume united with the tubes, in a band (with narrowClosing, active only up to c+3
/// voxels inside and 3 outside the dilated boundary; deeper inside inactive at -band, as
/// every inactive value carries the side). Both background +band.
struct FiberVolume {
  openvdb::FloatGrid::Ptr fiberSdf;
  openvdb::FloatGrid::Ptr hullSdf;
  double voxelSize = 0;
  double radius = 0;
  double fiberVolume = 0; ///< mm^3: voxels with fiberSdf < 0
  size_t activeVoxels = 0;
  /// Bytes held by the sparse grids (OpenVDB memUsage) at their largest, summed over the
  /// grids alive at the same time (the packed band, which becomes the distance grid leaf by
  /// leaf; the distance grid with the closed one).
  size_t peakGridBytes = 0;
};

/// The box of the finite fiber points (any() false when there is none).
struct FiniteBox {
  std::array<double, 3> lo{ { std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
    std::numeric_limits<double>::infinity() } };
  std::array<double, 3> hi{ { -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
    -std::numeric_limits<double>::infinity() } };
  bool any() const { return lo[0] <= hi[0]; }
};
FiniteBox finiteBox(const FiberView& fibers);

/// Validated, resolved parameters (voxel size and radius filled in). Throws GeometryError.
FiberHullParams resolveHullParams(const FiberView& fibers, const FiberHullParams& p,
  std::vector<std::string>& warnings);

/// Rasterizes the given fibers (all when fiberIds is empty) and builds both volumes. Progress
/// fills prog's current range. Returns empty grids (null) when no fiber has a finite point.
/// narrowClosing: the closing's sweeps run only near the dilated boundary, so hullSdf's
/// values are those of the whole-band sweep within 2 voxels of its surface (enough for the
/// mesh), and only its signs beyond; false sweeps the whole band (values to +-band).
FiberVolume rasterizeFibers(const FiberView& fibers, const std::vector<int64_t>& fiberIds,
  const FiberHullParams& resolved, Progress& prog, std::vector<std::string>& warnings,
  bool narrowClosing = true);

/// Marching tetrahedra (Kuhn's six-tetrahedron split of every cube, which conforms across
/// cubes) on the zero level set of sdf: a closed, manifold, non-self-intersecting surface,
/// oriented toward positive values. Vertices never sit closer than 1% of an edge to a grid
/// point, which keeps triangles non-degenerate.
void marchingTetrahedra(const openvdb::FloatGrid& sdf, TriangleMesh& mesh, Progress* prog = nullptr);

/// The zero level set of sdf as a closed, manifold, outward-oriented triangle surface: OpenVDB's
/// dual mesher (volumeToMesh; about a third of the triangles of marching tetrahedra), checked
/// for closed manifold edges and points and for self-intersections, with marching
/// tetrahedra as the fallback that holds these properties by construction.
/// Sets *fellBack when the fallback was used.
void extractSurface(const openvdb::FloatGrid& sdf, TriangleMesh& mesh, Progress* prog = nullptr, bool* fellBack = nullptr);

/// Trilinear sample of a level set at a world position (mm).
float sampleWorld(const openvdb::FloatGrid::ConstAccessor& acc, double invH, const float* p);

/// Replaces +-inf/huge values by +-bg and sets the background to bg (level-set style).
void clampLevelSet(openvdb::FloatGrid& grid, float bg);

} // namespace detail
} // namespace be
