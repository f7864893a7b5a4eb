#include "be/FiberDistance.h"

#include "be/SurfaceDistance.h"

#include "Progress.h"

#include <climits>
#include <cmath>
#include <map>
#include <memory>

namespace be {

namespace {

void noteWarnings(const SurfaceDistance& sd, FiberDistanceResult& res)
{
  if (!sd.isSigned()) {
    res.isSigned = false;
    res.warnings.push_back(sd.unsignedReason());
  }
  if (!sd.orientationNote().empty()) {
    res.warnings.push_back(sd.orientationNote());
  }
}

} // namespace

FiberDistanceResult computeFiberDistance(const FiberView& fibers, const MeshView* surface,
  const FiberHullParams& hullParams, const int32_t* labels, const ProgressCallback& cb)
{
  FiberDistanceResult res;
  if (!fibers.points || fibers.numPoints == 0) {
    throw GeometryError("the input has no points");
  }
  auto sub = [&](double lo, double hi) -> ProgressCallback {
    if (!cb) {
      return {};
    }
    return [&cb, lo, hi](double f) { return cb(lo + (hi - lo) * f); };
  };
  res.distance.assign(fibers.numPoints, std::numeric_limits<float>::quiet_NaN());
  detail::Progress timer(cb); // only its stage() timing (BE_GEOMETRY_TIMING)
  if (surface) {
    SurfaceDistance sd(*surface);
    timer.stage("surface search structure");
    noteWarnings(sd, res);
    sd.distances(fibers.points, fibers.numPoints, res.distance.data(), sub(0.0, 1.0));
    timer.stage("distances");
  } else {
    FiberHullResult h = computeFiberHull(fibers, hullParams, labels, sub(0.0, 0.7));
    res.warnings = h.warnings;
    if (h.mesh.numTriangles() == 0) {
      throw GeometryError("the fibers' hull is empty, so there is nothing to measure the distance to");
    }
    res.hull = std::move(h.mesh);
    res.hullTriangleBundle = h.triangleBundle;
    // Each point measures to its own bundle's hull (hulls of crossing bundles overlap, and
    // the distance to their union has no meaningful sign); points no fiber uses take the union.
    std::vector<int32_t> pointLabel(fibers.numPoints, INT_MIN);
    std::map<int32_t, std::vector<int64_t>> members;
    if (labels) {
      for (size_t f = 0; f < fibers.numFibers; ++f) {
        for (int64_t v = fibers.offsets[f]; v < fibers.offsets[f + 1]; ++v) {
          const int64_t p = fibers.pointOf(size_t(v));
          if (p >= 0 && size_t(p) < fibers.numPoints && pointLabel[size_t(p)] == INT_MIN) {
            pointLabel[size_t(p)] = labels[f];
            members[labels[f]].push_back(p);
          }
        }
      }
    }
    size_t done = 0;
    const double total = double(fibers.numPoints);
    std::vector<char> measured(fibers.numPoints, 0);
    for (const auto& g : members) {
      TriangleMesh part;
      part.points = res.hull.points;
      for (size_t t = 0; t < h.triangleBundle.size(); ++t) {
        if (h.triangleBundle[t] == g.first) {
          part.triangles.insert(part.triangles.end(), res.hull.triangles.begin() + 3 * t, res.hull.triangles.begin() + 3 * t + 3);
        }
      }
      if (part.triangles.empty()) {
        continue; // this bundle made no hull: its points take the union below
      }
      SurfaceDistance sd(part.view());
      noteWarnings(sd, res);
      std::vector<float> xyz(3 * g.second.size()), d(g.second.size());
      for (size_t i = 0; i < g.second.size(); ++i) {
        std::copy(fibers.points + 3 * g.second[i], fibers.points + 3 * g.second[i] + 3, &xyz[3 * i]);
      }
      const double lo = 0.7 + 0.3 * done / total;
      done += g.second.size();
      sd.distances(xyz.data(), g.second.size(), d.data(), sub(lo, 0.7 + 0.3 * done / total));
      for (size_t i = 0; i < g.second.size(); ++i) {
        res.distance[size_t(g.second[i])] = d[i];
        measured[size_t(g.second[i])] = 1;
      }
    }
    if (done < fibers.numPoints) {
      SurfaceDistance sd(res.hull.view());
      if (members.empty()) {
        noteWarnings(sd, res);
      }
      std::vector<int64_t> rest;
      for (size_t p = 0; p < fibers.numPoints; ++p) {
        if (!measured[p]) {
          rest.push_back(int64_t(p));
        }
      }
      std::vector<float> xyz(3 * rest.size()), d(rest.size());
      for (size_t i = 0; i < rest.size(); ++i) {
        std::copy(fibers.points + 3 * rest[i], fibers.points + 3 * rest[i] + 3, &xyz[3 * i]);
      }
      sd.distances(xyz.data(), rest.size(), d.data(), sub(0.7 + 0.3 * done / total, 1.0));
      for (size_t i = 0; i < rest.size(); ++i) {
        res.distance[size_t(rest[i])] = d[i];
      }
    }
  }
  size_t bad = 0;
  for (float d : res.distance) {
    bad += std::isnan(d) ? 1 : 0;
  }
  if (bad) {
    res.warnings.push_back(std::to_string(bad) + " points are not finite; their distance is NaN");
  }
  if (cb && !cb(1.0)) {
    throw Aborted();
  }
  return res;
}

} // namespace be
