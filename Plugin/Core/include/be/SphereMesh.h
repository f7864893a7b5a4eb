// Antipodally symmetric sphere meshes for sampling ODFs and finding their local maxima.
//
// An ODF is an even function (f(u) == f(-u)), so a mesh keeps one vertex of each antipodal pair
// (the "hemisphere", as DIPY's HemiSphere) and the edges of the full sphere folded onto those
// vertices: a vertex on the rim is then a neighbour of vertices "across" the rim, and local
// maxima there are found like anywhere else. Kept vertices have z > 0, or z == 0 and y > 0, or
// z == y == 0 and x > 0 (DIPY flips to z >= 0 too, but keeps whichever rim vertex comes first).
#pragma once
#include <array>
#include <cstdint>
#include <vector>

namespace be {

struct SphereMesh {
  std::vector<std::array<double, 3>> vertices; ///< unit vectors, one per antipodal pair
  std::vector<std::array<uint32_t, 2>> edges;  ///< folded neighbour pairs, a < b, unique, sorted
  std::vector<std::array<uint32_t, 3>> faces;  ///< folded faces (may be empty); for export/DIPY

  /// Icosahedron with every face split into 4, `subdivisions` times, projected on the sphere:
  /// 10*4^s + 2 vertices on the full sphere, half of them kept. Mean edge angle: s = 3, 321
  /// vertices, 8.6 degrees (DIPY's default_sphere: 362 vertices, 8.1); s = 4, 1281, 4.3;
  /// s = 5, 5121, 2.2. Throws std::invalid_argument unless 0 <= s <= 7. Deterministic.
  static SphereMesh icosphere(int subdivisions);

  /// Folds a full, antipodally symmetric triangle mesh (every vertex's antipode is a vertex,
  /// within 1e-6). Throws std::invalid_argument (with the reason) on non-finite or zero
  /// vertices, out-of-range or degenerate faces, or a vertex without its antipode.
  static SphereMesh fromSymmetricMesh(const std::vector<std::array<double, 3>>& vertices,
    const std::vector<std::array<uint32_t, 3>>& faces);

  /// Takes hemisphere vertices and already folded edges as they are (e.g. DIPY's
  /// `HemiSphere.vertices` / `.edges`); vertices are normalised. Throws std::invalid_argument on
  /// fewer than 2 vertices, non-finite or zero vertices, edges out of range or joining a vertex
  /// to itself. Edges are deduplicated and sorted; faces are left empty.
  static SphereMesh fromHemisphere(const std::vector<std::array<double, 3>>& vertices,
    const std::vector<std::array<uint32_t, 2>>& edges);

  /// Mean angle (radians) between the ends of an edge, through the nearer of the two antipodes.
  double meanEdgeAngle() const;
};

} // namespace be
