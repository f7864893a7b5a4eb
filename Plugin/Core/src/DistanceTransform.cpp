// Exact Euclidean distance transform (Felzenszwalb & Huttenlocher, "Distance Transforms of
// Sampled Functions", 2012): the squared distance is separable, so three 1-D passes of the
// lower envelope of parabolas f(p) + (x - p)^2 give the exact 3-D result in O(n) per line.
// Positions are in mm (index * spacing), so anisotropic voxels are exact too.
#include "be/Tracking.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace be {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Line1D {
  std::vector<double> f, out, pos, val, z;

  /// out[q] = min over sites p (finite f[p], plus the virtual sites at -1 and n with value 0
  /// when exterior) of f[p] + (s (q - p))^2.
  void transform(int n, double s, bool exterior) {
    pos.clear();
    val.clear();
    if (exterior) {
      pos.push_back(-s);
      val.push_back(0.0);
    }
    for (int q = 0; q < n; ++q)
      if (f[size_t(q)] < kInf) {
        pos.push_back(s * q);
        val.push_back(f[size_t(q)]);
      }
    if (exterior) {
      pos.push_back(s * n);
      val.push_back(0.0);
    }
    if (pos.empty()) {
      std::fill(out.begin(), out.begin() + n, kInf);
      return;
    }
    // Lower envelope: v holds indices into pos/val, z[k] where parabola v[k] starts to be lowest.
    const size_t m = pos.size();
    std::vector<size_t>& v = envelope;
    v.assign(m, 0);
    z.assign(m + 1, 0.0);
    size_t k = 0;
    v[0] = 0;
    z[0] = -kInf;
    z[1] = kInf;
    for (size_t q = 1; q < m; ++q) {
      // Positions are distinct and increasing and values finite, so sInt is finite and the
      // loop stops at z[0] = -inf at the latest.
      double sInt = 0;
      for (;;) {
        const size_t p = v[k];
        sInt = ((val[q] + pos[q] * pos[q]) - (val[p] + pos[p] * pos[p])) / (2.0 * (pos[q] - pos[p]));
        if (sInt > z[k])
          break;
        --k;
      }
      ++k;
      v[k] = q;
      z[k] = sInt;
      z[k + 1] = kInf;
    }
    k = 0;
    for (int q = 0; q < n; ++q) {
      const double x = s * q;
      while (z[k + 1] < x)
        ++k;
      const double d = x - pos[v[k]];
      out[size_t(q)] = d * d + val[v[k]];
    }
  }
  std::vector<size_t> envelope;
};

} // namespace

std::vector<float> squaredDistanceTransform(const VoxelGrid& grid, const uint8_t* sites, bool exteriorIsSite) {
  grid.validate();
  if (!sites)
    throw std::invalid_argument("squaredDistanceTransform: sites mask is null");
  const size_t nv = grid.numVoxels();
  std::vector<float> d(nv);
  for (size_t v = 0; v < nv; ++v)
    d[v] = sites[v] ? 0.0f : std::numeric_limits<float>::infinity();
  const int n[3] = { grid.dims[0], grid.dims[1], grid.dims[2] };
  const size_t stride[3] = { 1, size_t(n[0]), size_t(n[0]) * size_t(n[1]) };
  Line1D line;
  const int maxN = std::max({ n[0], n[1], n[2] });
  line.f.resize(size_t(maxN));
  line.out.resize(size_t(maxN));
  for (int axis = 0; axis < 3; ++axis) {
    const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
    const double s = grid.spacing[size_t(axis)];
    for (int j2 = 0; j2 < n[a2]; ++j2) {
      for (int j1 = 0; j1 < n[a1]; ++j1) {
        const size_t base = size_t(j1) * stride[a1] + size_t(j2) * stride[a2];
        for (int q = 0; q < n[axis]; ++q)
          line.f[size_t(q)] = double(d[base + size_t(q) * stride[axis]]);
        line.transform(n[axis], s, exteriorIsSite);
        for (int q = 0; q < n[axis]; ++q)
          d[base + size_t(q) * stride[axis]] = float(line.out[size_t(q)]);
      }
    }
  }
  return d;
}

std::vector<float> signedDistanceMap(const VoxelGrid& grid, const uint8_t* mask) {
  grid.validate();
  if (!mask)
    throw std::invalid_argument("signedDistanceMap: mask is null");
  const size_t nv = grid.numVoxels();
  bool any = false;
  for (size_t v = 0; v < nv && !any; ++v)
    any = mask[v] != 0;
  if (!any)
    return std::vector<float>(nv, std::numeric_limits<float>::quiet_NaN());
  std::vector<uint8_t> outside(nv);
  for (size_t v = 0; v < nv; ++v)
    outside[v] = mask[v] ? 0 : 1;
  const std::vector<float> dIn = squaredDistanceTransform(grid, outside.data(), true);
  const std::vector<float> dOut = squaredDistanceTransform(grid, mask, false);
  const double half = 0.5 * std::min({ grid.spacing[0], grid.spacing[1], grid.spacing[2] });
  std::vector<float> sd(nv);
  for (size_t v = 0; v < nv; ++v)
    sd[v] = mask[v] ? float(std::sqrt(double(dIn[v])) - half) : float(half - std::sqrt(double(dOut[v])));
  return sd;
}

} // namespace be
