// Triangle-mesh helpers of the geometry library (no OpenVDB): adjacency, components, volume,
// normals, duplicate-point merging and edge topology checks.
#pragma once
#include "be/GeometryTypes.h"

#include <array>
#include <cstdint>
#include <vector>

namespace be {
namespace detail {

/// Vertex neighbours (over triangle edges) in CSR form.
struct VertexAdjacency {
  std::vector<int64_t> start; ///< numPoints+1
  std::vector<int64_t> nbr;
};
VertexAdjacency vertexAdjacency(size_t numPoints, const std::vector<int64_t>& triangles);

/// Connected components over shared vertices: component id per triangle; returns the count.
int triangleComponents(size_t numPoints, const std::vector<int64_t>& triangles, std::vector<int32_t>& comp);

/// Signed volume enclosed by the triangles (positive for outward orientation), in double.
double signedVolume(const float* points, const int64_t* triangles, size_t numTriangles);

/// Area-weighted unit point normals.
void computePointNormals(TriangleMesh& mesh);

/// Keeps the triangles whose keep[] flag is set and the points they use (renumbered).
TriangleMesh subMesh(const TriangleMesh& mesh, const std::vector<char>& keepTriangle);

/// A copy of the mesh with bit-identical points merged and degenerate (repeated-index)
/// triangles dropped; pointMap[i] is the new index of input point i.
TriangleMesh mergeCoincidentPoints(const MeshView& mesh, std::vector<int64_t>* pointMap = nullptr);

struct EdgeTopology {
  size_t edges = 0;
  size_t boundaryEdges = 0;    ///< used by one triangle
  size_t nonManifoldEdges = 0; ///< used by three or more
  size_t misorientedEdges = 0; ///< two triangles traverse it in the same direction
  bool closedManifold() const { return edges > 0 && boundaryEdges == 0 && nonManifoldEdges == 0; }
};
EdgeTopology edgeTopology(const std::vector<int64_t>& triangles);

/// Flips triangles so that each edge-connected patch is consistently oriented and every
/// closed component encloses positive volume. Returns false when some component cannot be
/// oriented (non-manifold or non-orientable).
bool orientConsistently(TriangleMesh& mesh);

/// True when every point's triangles form a single fan (no two sheets pinched at a point).
bool manifoldVertices(size_t numPoints, const std::vector<int64_t>& triangles);

/// Pairs of triangles that share no point but intersect (separating-axis test, candidates from
/// a hash grid over the triangles' boxes); stops counting at stopAfter.
size_t countSelfIntersections(const TriangleMesh& mesh, size_t stopAfter = 1,
  std::vector<std::pair<int64_t, int64_t>>* pairs = nullptr);

/// Distance along the surface to the zero set of phi (one value per point, linear over each
/// triangle): exact inside the triangles the zero set crosses, then fast marching with
/// virtual-source triangle updates (edge updates where the unfolding fails). Points that no
/// zero set reaches get +infinity.
std::vector<double> geodesicToZeroSet(const TriangleMesh& mesh, const std::vector<float>& phi);

} // namespace detail
} // namespace be
