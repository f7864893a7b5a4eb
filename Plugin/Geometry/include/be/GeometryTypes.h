// Plain types shared by the OpenVDB-based geometry library (beGeometry): views onto fiber and
// mesh buffers owned by the caller (the VTK wrappers hand their arrays over without copying),
// an owning triangle mesh, progress/abort callbacks and the library's exceptions.
// Coordinates are world millimetres throughout.
#pragma once
#include <cstddef>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace be {

/// Polylines as flat buffers. Fiber f has vertices offsets[f] .. offsets[f+1]-1; vertex v is
/// point indices[v] (or point v when indices is null). Nothing is owned.
struct FiberView {
  const float* points = nullptr;    ///< xyz per point
  size_t numPoints = 0;
  const int64_t* offsets = nullptr; ///< numFibers+1 entries, offsets[0] == 0
  size_t numFibers = 0;
  const int64_t* indices = nullptr; ///< offsets[numFibers] entries, or null (identity)

  size_t numVertices() const { return numFibers ? size_t(offsets[numFibers]) : 0; }
  int64_t pointOf(size_t vertex) const { return indices ? indices[vertex] : int64_t(vertex); }
  const float* vertex(size_t v) const { return points + 3 * pointOf(v); }
};

/// Triangles as flat buffers (3 point indices per triangle). Nothing is owned.
struct MeshView {
  const float* points = nullptr; ///< xyz per point
  size_t numPoints = 0;
  const int64_t* triangles = nullptr;
  size_t numTriangles = 0;
};

/// An owning triangle mesh, e.g. a fiber hull.
struct TriangleMesh {
  std::vector<float> points;      ///< xyz per point
  std::vector<int64_t> triangles; ///< 3 point indices per triangle, counter-clockwise seen from outside
  std::vector<float> normals;     ///< xyz per point (unit, outward), or empty

  size_t numPoints() const { return points.size() / 3; }
  size_t numTriangles() const { return triangles.size() / 3; }
  MeshView view() const { return { points.data(), numPoints(), triangles.data(), numTriangles() }; }
};

/// Reports progress in [0,1]; returning false asks the computation to stop (it then throws
/// be::Aborted). Called only from the thread that started the computation.
using ProgressCallback = std::function<bool(double)>;

/// Bad input or parameters; the message says what is wrong and is meant for the user.
class GeometryError : public std::runtime_error {
public:
  explicit GeometryError(const std::string& what) : std::runtime_error(what) {}
};

/// The progress callback asked to stop.
class Aborted : public std::runtime_error {
public:
  Aborted() : std::runtime_error("aborted") {}
};

} // namespace be
