// Antipodally symmetric sphere meshes (icosahedron subdivision) folded onto one hemisphere.
#include "be/SphereMesh.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>

namespace be {
namespace {

using V3 = std::array<double, 3>;
constexpr double kHalfPi = 1.57079632679489661923;

double dot(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

V3 normalised(const V3& v) {
  const double n = std::sqrt(dot(v, v));
  return { v[0] / n, v[1] / n, v[2] / n };
}

bool finiteNonZero(const V3& v) {
  const double n = dot(v, v);
  return std::isfinite(n) && n > 0.0;
}

/// True when p is the member of the pair {p, q ~ -p} that is kept: larger z, then y, then x.
bool keepFirst(const V3& p, const V3& q) {
  if (p[2] != q[2])
    return p[2] > q[2];
  if (p[1] != q[1])
    return p[1] > q[1];
  return p[0] > q[0];
}

/// For each vertex, the index of its antipode (within tol), via a uniform grid hash.
std::vector<uint32_t> antipodes(const std::vector<V3>& v, double tol) {
  const double cell = 1e-3;
  auto key = [&](long long i, long long j, long long k) {
    return (i + 2048) * 4096LL * 4096LL + (j + 2048) * 4096LL + (k + 2048);
  };
  std::unordered_map<long long, std::vector<uint32_t>> grid;
  grid.reserve(v.size() * 2);
  for (size_t i = 0; i < v.size(); ++i)
    grid[key(std::llround(v[i][0] / cell), std::llround(v[i][1] / cell), std::llround(v[i][2] / cell))]
      .push_back(uint32_t(i));
  std::vector<uint32_t> out(v.size());
  for (size_t i = 0; i < v.size(); ++i) {
    const V3 q{ -v[i][0], -v[i][1], -v[i][2] };
    const long long ci = std::llround(q[0] / cell), cj = std::llround(q[1] / cell), ck = std::llround(q[2] / cell);
    long long best = -1;
    double bestD = tol * tol;
    for (long long di = -1; di <= 1; ++di)
      for (long long dj = -1; dj <= 1; ++dj)
        for (long long dk = -1; dk <= 1; ++dk) {
          auto it = grid.find(key(ci + di, cj + dj, ck + dk));
          if (it == grid.end())
            continue;
          for (uint32_t j : it->second) {
            const double dx = v[j][0] - q[0], dy = v[j][1] - q[1], dz = v[j][2] - q[2];
            const double d = dx * dx + dy * dy + dz * dz;
            if (d <= bestD) {
              bestD = d;
              best = j;
            }
          }
        }
    if (best < 0)
      throw std::invalid_argument("SphereMesh: vertex " + std::to_string(i) +
        " has no antipodal vertex (the mesh must be antipodally symmetric)");
    out[i] = uint32_t(best);
  }
  return out;
}

template <size_t N>
void sortUnique(std::vector<std::array<uint32_t, N>>& v) {
  for (auto& e : v)
    std::sort(e.begin(), e.end());
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

} // namespace

SphereMesh SphereMesh::icosphere(int subdivisions) {
  if (subdivisions < 0 || subdivisions > 7)
    throw std::invalid_argument("SphereMesh::icosphere: subdivisions must be in [0, 7], got " +
      std::to_string(subdivisions));
  const double phi = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<V3> v;
  for (double a : { -1.0, 1.0 })
    for (double b : { -phi, phi }) {
      v.push_back({ 0.0, a, b });
      v.push_back({ a, b, 0.0 });
      v.push_back({ b, 0.0, a });
    }
  // The 20 faces are the triples of mutually adjacent vertices (edge length 2 before scaling).
  std::vector<std::array<uint32_t, 3>> faces;
  auto adjacent = [&](size_t i, size_t j) {
    const double dx = v[i][0] - v[j][0], dy = v[i][1] - v[j][1], dz = v[i][2] - v[j][2];
    return std::abs(dx * dx + dy * dy + dz * dz - 4.0) < 1e-9;
  };
  for (size_t i = 0; i < v.size(); ++i)
    for (size_t j = i + 1; j < v.size(); ++j)
      for (size_t k = j + 1; k < v.size(); ++k)
        if (adjacent(i, j) && adjacent(j, k) && adjacent(i, k))
          faces.push_back({ uint32_t(i), uint32_t(j), uint32_t(k) });
  for (auto& p : v)
    p = normalised(p);
  // Midpoints of antipodal edges are exact negatives of each other in floating point
  // ((-a) + (-b) == -(a + b)), so the mesh stays exactly antipodally symmetric.
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> mid;
    auto midpoint = [&](uint32_t a, uint32_t b) {
      const auto k = std::make_pair(std::min(a, b), std::max(a, b));
      auto it = mid.find(k);
      if (it != mid.end())
        return it->second;
      const uint32_t idx = uint32_t(v.size());
      v.push_back(normalised({ v[a][0] + v[b][0], v[a][1] + v[b][1], v[a][2] + v[b][2] }));
      mid.emplace(k, idx);
      return idx;
    };
    std::vector<std::array<uint32_t, 3>> next;
    next.reserve(faces.size() * 4);
    for (const auto& f : faces) {
      const uint32_t ab = midpoint(f[0], f[1]), bc = midpoint(f[1], f[2]), ca = midpoint(f[2], f[0]);
      next.push_back({ f[0], ab, ca });
      next.push_back({ f[1], bc, ab });
      next.push_back({ f[2], ca, bc });
      next.push_back({ ab, bc, ca });
    }
    faces.swap(next);
  }
  SphereMesh m = fromSymmetricMesh(v, faces);
  // Renumber the vertices in bands of polar angle, by azimuth within a band (alternating
  // direction), so that neighbours have nearby indices: the local-maximum search then reads
  // memory and takes branches in a coherent order.
  const size_t n = m.vertices.size();
  const double bands = std::max(1.0, std::floor(std::sqrt(double(n))));
  std::vector<std::pair<std::pair<long long, double>, uint32_t>> key(n);
  for (size_t i = 0; i < n; ++i) {
    const V3& p = m.vertices[i];
    const long long band = std::llround(std::floor(std::acos(std::min(1.0, p[2])) / (kHalfPi) * bands * 0.999999));
    const double az = std::atan2(p[1], p[0]);
    key[i] = { { band, band % 2 == 0 ? az : -az }, uint32_t(i) };
  }
  std::sort(key.begin(), key.end());
  std::vector<uint32_t> newIndex(n);
  SphereMesh r;
  r.vertices.resize(n);
  for (size_t k = 0; k < n; ++k) {
    newIndex[key[k].second] = uint32_t(k);
    r.vertices[k] = m.vertices[key[k].second];
  }
  for (const auto& e : m.edges)
    r.edges.push_back({ newIndex[e[0]], newIndex[e[1]] });
  for (const auto& f : m.faces)
    r.faces.push_back({ newIndex[f[0]], newIndex[f[1]], newIndex[f[2]] });
  sortUnique(r.edges);
  sortUnique(r.faces);
  return r;
}

SphereMesh SphereMesh::fromSymmetricMesh(const std::vector<std::array<double, 3>>& vertices,
  const std::vector<std::array<uint32_t, 3>>& faces) {
  if (vertices.size() < 4)
    throw std::invalid_argument("SphereMesh: a symmetric mesh needs at least 4 vertices, got " +
      std::to_string(vertices.size()));
  if (vertices.size() > (size_t(1) << 30))
    throw std::invalid_argument("SphereMesh: too many vertices");
  std::vector<V3> v(vertices.size());
  for (size_t i = 0; i < v.size(); ++i) {
    if (!finiteNonZero(vertices[i]))
      throw std::invalid_argument("SphereMesh: vertex " + std::to_string(i) + " is zero or not finite");
    v[i] = normalised(vertices[i]);
  }
  const std::vector<uint32_t> anti = antipodes(v, 1e-6);
  // Kept vertices get new indices in their original order.
  std::vector<uint32_t> fold(v.size());
  SphereMesh m;
  std::vector<uint32_t> newIndex(v.size(), UINT32_MAX);
  for (size_t i = 0; i < v.size(); ++i) {
    const uint32_t j = anti[i];
    if (j == i)
      throw std::invalid_argument("SphereMesh: vertex " + std::to_string(i) + " is its own antipode");
    if (anti[j] != i)
      throw std::invalid_argument("SphereMesh: vertices " + std::to_string(i) + " and " + std::to_string(anti[j]) +
        " share the antipode " + std::to_string(j) + " (duplicate vertices?)");
    if (keepFirst(v[i], v[j])) {
      newIndex[i] = uint32_t(m.vertices.size());
      m.vertices.push_back(v[i]);
    }
  }
  for (size_t i = 0; i < v.size(); ++i) {
    const uint32_t j = anti[i];
    fold[i] = newIndex[i] != UINT32_MAX ? newIndex[i] : newIndex[j];
    if (fold[i] == UINT32_MAX)
      throw std::invalid_argument("SphereMesh: vertex " + std::to_string(i) + " pairs with " +
        std::to_string(j) + ", whose antipode is another vertex (duplicate vertices?)");
  }
  for (size_t f = 0; f < faces.size(); ++f) {
    const auto& t = faces[f];
    for (uint32_t k : t)
      if (k >= v.size())
        throw std::invalid_argument("SphereMesh: face " + std::to_string(f) + " refers to vertex " +
          std::to_string(k) + " of " + std::to_string(v.size()));
    const uint32_t a = fold[t[0]], b = fold[t[1]], c = fold[t[2]];
    if (a == b || b == c || a == c)
      throw std::invalid_argument("SphereMesh: face " + std::to_string(f) + " is degenerate after folding");
    m.faces.push_back({ a, b, c });
    m.edges.push_back({ a, b });
    m.edges.push_back({ b, c });
    m.edges.push_back({ a, c });
  }
  sortUnique(m.faces);
  sortUnique(m.edges);
  return m;
}

SphereMesh SphereMesh::fromHemisphere(const std::vector<std::array<double, 3>>& vertices,
  const std::vector<std::array<uint32_t, 2>>& edges) {
  if (vertices.size() < 2)
    throw std::invalid_argument("SphereMesh: need at least 2 vertices, got " + std::to_string(vertices.size()));
  if (vertices.size() > (size_t(1) << 30))
    throw std::invalid_argument("SphereMesh: too many vertices");
  SphereMesh m;
  m.vertices.reserve(vertices.size());
  for (size_t i = 0; i < vertices.size(); ++i) {
    if (!finiteNonZero(vertices[i]))
      throw std::invalid_argument("SphereMesh: vertex " + std::to_string(i) + " is zero or not finite");
    m.vertices.push_back(normalised(vertices[i]));
  }
  for (size_t e = 0; e < edges.size(); ++e) {
    const auto& p = edges[e];
    if (p[0] >= vertices.size() || p[1] >= vertices.size())
      throw std::invalid_argument("SphereMesh: edge " + std::to_string(e) + " refers to a vertex out of range");
    if (p[0] == p[1])
      throw std::invalid_argument("SphereMesh: edge " + std::to_string(e) + " joins a vertex to itself");
    m.edges.push_back(p);
  }
  sortUnique(m.edges);
  return m;
}

double SphereMesh::meanEdgeAngle() const {
  if (edges.empty())
    return 0.0;
  double sum = 0.0;
  for (const auto& e : edges)
    sum += std::acos(std::min(1.0, std::abs(dot(vertices[e[0]], vertices[e[1]]))));
  return sum / double(edges.size());
}

} // namespace be
