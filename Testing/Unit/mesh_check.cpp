// Command-line front end of MeshChecks.h (the tests' independent mesh checker) for the pvpython
// tests: reads a triangle mesh as raw little-endian binary (int64 point count, int64 triangle
// count, float64 xyz per point, int64 three indices per triangle) and prints one JSON line
// with the edge report, non-manifold vertices, self-intersecting triangle pairs and the
// signed volume. With a second file (int64 count, float64 xyz per point) and a tolerance, it
// also counts the points neither inside the mesh (ray parity) nor within the tolerance of it
// (brute-force point-triangle distance) and lists them as "outside".
// Exit 0 when it could read the files, 2 otherwise.
#include "MeshChecks.h"

#include <cstdio>
#include <cstdlib>
#include <string>
#include <fstream>

int main(int argc, char** argv)
{
  if (argc != 2 && argc != 4) {
    std::fprintf(stderr, "usage: mesh_check MESH.bin [POINTS.bin TOLERANCE]\n");
    return 2;
  }
  std::ifstream in(argv[1], std::ios::binary);
  int64_t np = 0, nt = 0;
  if (!in.read(reinterpret_cast<char*>(&np), 8) || !in.read(reinterpret_cast<char*>(&nt), 8) || np < 0 || nt < 0 ||
    np > (int64_t(1) << 32) || nt > (int64_t(1) << 32)) {
    std::fprintf(stderr, "mesh_check: %s: bad header\n", argv[1]);
    return 2;
  }
  meshcheck::Mesh m;
  m.p.resize(size_t(np));
  m.t.resize(size_t(nt));
  if (!in.read(reinterpret_cast<char*>(m.p.data()), np * 24) || !in.read(reinterpret_cast<char*>(m.t.data()), nt * 24)) {
    std::fprintf(stderr, "mesh_check: %s: truncated\n", argv[1]);
    return 2;
  }
  for (const auto& t : m.t) {
    for (int64_t v : t) {
      if (v < 0 || v >= np) {
        std::fprintf(stderr, "mesh_check: %s: index %lld out of range\n", argv[1], static_cast<long long>(v));
        return 2;
      }
    }
  }
  std::string outside = "[]";
  if (argc == 4) {
    std::ifstream pin(argv[2], std::ios::binary);
    int64_t n = 0;
    if (!pin.read(reinterpret_cast<char*>(&n), 8) || n < 0 || n > (int64_t(1) << 32)) {
      std::fprintf(stderr, "mesh_check: %s: bad header\n", argv[2]);
      return 2;
    }
    std::vector<meshcheck::V3> q(static_cast<size_t>(n));
    if (!pin.read(reinterpret_cast<char*>(q.data()), n * 24)) {
      std::fprintf(stderr, "mesh_check: %s: truncated\n", argv[2]);
      return 2;
    }
    const double tol = std::atof(argv[3]);
    const meshcheck::InsideTester inside(m);
    outside = "[";
    for (size_t i = 0; i < q.size(); ++i) {
      if (!inside.inside(q[i]) && !(tol > 0 && meshcheck::bruteDistance(m, q[i]) <= tol)) {
        outside += (outside.size() > 1 ? ", " : "") + std::to_string(i);
      }
    }
    outside += "]";
  }
  const meshcheck::EdgeReport e = meshcheck::edges(m);
  std::printf("{\"edges\": %zu, \"not_two\": %zu, \"same_direction\": %zu, \"nonmanifold_vertices\": %zu, "
              "\"self_intersections\": %zu, \"volume\": %.17g, \"outside\": %s}\n",
    e.edges, e.notTwo, e.sameDirection, meshcheck::nonManifoldVertices(m), meshcheck::selfIntersections(m, 1000),
    meshcheck::signedVolume(m), outside.c_str());
  return 0;
}
