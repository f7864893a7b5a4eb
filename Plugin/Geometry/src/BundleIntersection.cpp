// Bundle intersection: both bundles as narrow-band level sets on one grid (the hull via
// OpenVDB's meshToLevelSet, fibers via the hull volume of FiberVolume.cpp), their intersection
// as the pointwise maximum, its volume from the marching-tetrahedra surface of that maximum,
// and the outline on the hull as a surface distance (fast marching) from where the other
// bundle's level set crosses zero on the hull.
#include "be/BundleIntersection.h"

#include "MeshOps.h"
#include "VdbHull.h"

#include <openvdb/tools/MeshToVolume.h>

#include <cmath>
#include <limits>
#include <sstream>

namespace be {

namespace {

openvdb::FloatGrid::Ptr surfaceToLevelSet(const TriangleMesh& m, const openvdb::math::Transform& xform, detail::Progress& prog)
{
  std::vector<openvdb::Vec3s> pts(m.numPoints());
  for (size_t i = 0; i < pts.size(); ++i) {
    pts[i] = openvdb::Vec3s(m.points[3 * i], m.points[3 * i + 1], m.points[3 * i + 2]);
  }
  std::vector<openvdb::Vec3I> tris(m.numTriangles());
  for (size_t t = 0; t < tris.size(); ++t) {
    tris[t] = openvdb::Vec3I(openvdb::Index32(m.triangles[3 * t]), openvdb::Index32(m.triangles[3 * t + 1]),
      openvdb::Index32(m.triangles[3 * t + 2]));
  }
  auto g = openvdb::tools::meshToLevelSet<openvdb::FloatGrid>(prog, xform, pts, tris, 3.0f);
  prog.check();
  return g;
}

TriangleMesh checkedSurface(const MeshView& s, const char* what, std::vector<std::string>& warnings,
  std::vector<int64_t>* map = nullptr)
{
  if (!s.points || !s.triangles || s.numTriangles == 0) {
    throw GeometryError(std::string(what) + " has no triangles");
  }
  for (size_t i = 0; i < 3 * s.numTriangles; ++i) {
    if (s.triangles[i] < 0 || size_t(s.triangles[i]) >= s.numPoints) {
      throw GeometryError(std::string(what) + " has a triangle with a point index out of range");
    }
  }
  for (size_t i = 0; i < 3 * s.numPoints; ++i) {
    if (!std::isfinite(s.points[i])) {
      throw GeometryError(std::string(what) + " has non-finite (NaN or infinite) points");
    }
  }
  TriangleMesh m = detail::mergeCoincidentPoints(s, map);
  const detail::EdgeTopology topo = detail::edgeTopology(m.triangles);
  if (!topo.closedManifold()) {
    std::ostringstream w;
    w << what << " is not a closed surface (" << topo.boundaryEdges << " boundary edges, " << topo.nonManifoldEdges
      << " non-manifold edges): its inside is only approximate";
    warnings.push_back(w.str());
  }
  return m;
}

} // namespace

BundleIntersectionResult intersectBundles(const MeshView& hullIn, const FiberView* otherFibers,
  const MeshView* otherSurface, const BundleIntersectionParams& params, const ProgressCallback& cb)
{
  using namespace detail;
  Progress prog(cb);
  BundleIntersectionResult res;
  if ((otherFibers != nullptr) == (otherSurface != nullptr)) {
    throw GeometryError("give the second bundle either as fibers or as a surface");
  }
  std::vector<int64_t> pointMap;
  const TriangleMesh hull = checkedSurface(hullIn, "the hull", res.warnings, &pointMap);

  // --- the common grid ----------------------------------------------------------------------
  double lo[3], hi[3];
  for (int k = 0; k < 3; ++k) {
    lo[k] = std::numeric_limits<double>::max();
    hi[k] = -lo[k];
  }
  for (size_t i = 0; i < hull.numPoints(); ++i) {
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], double(hull.points[3 * i + k]));
      hi[k] = std::max(hi[k], double(hull.points[3 * i + k]));
    }
  }
  double h = params.voxelSize;
  if (std::isnan(h) || std::isinf(h)) {
    throw GeometryError("VoxelSize is not a finite number");
  }
  if (!(h > 0)) {
    const double side = std::max({ hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2] });
    h = side > 1e-6 ? std::max(0.05, side / 100.0) : 1.0;
  }
  res.voxelSize = h;
  const double reach = std::max({ std::abs(lo[0]), std::abs(lo[1]), std::abs(lo[2]), std::abs(hi[0]), std::abs(hi[1]), std::abs(hi[2]) });
  if (reach / h > double(1 << 19) - 64) {
    std::ostringstream s;
    s << "VoxelSize " << h << " mm is too small for a hull reaching " << reach << " mm from the origin";
    throw GeometryError(s.str());
  }
  const double imageVoxels = (std::ceil(hi[0] / h) - std::floor(lo[0] / h) + 3) *
    (std::ceil(hi[1] / h) - std::floor(lo[1] / h) + 3) * (std::ceil(hi[2] / h) - std::floor(lo[2] / h) + 3);
  if (imageVoxels > 512e6) {
    std::ostringstream s;
    s << "VoxelSize " << h << " mm would make an overlap image of " << imageVoxels << " voxels; increase it";
    throw GeometryError(s.str());
  }
  openvdb::math::Transform::Ptr xform = openvdb::math::Transform::createLinearTransform(h);

  // --- both solids ----------------------------------------------------------------------------
  prog.setRange(0.0, 0.3);
  openvdb::FloatGrid::Ptr A = surfaceToLevelSet(hull, *xform, prog);
  prog.stage("hull to level set");
  openvdb::FloatGrid::Ptr B;
  prog.setRange(0.3, 0.6);
  if (otherSurface) {
    const TriangleMesh other = checkedSurface(*otherSurface, "the second bundle's surface", res.warnings);
    B = surfaceToLevelSet(other, *xform, prog);
  } else {
    if (otherFibers->numFibers == 0 || otherFibers->numVertices() == 0) {
      throw GeometryError("the second bundle has no fibers");
    }
    FiberHullParams fp = params.fiberHull;
    fp.voxelSize = h;
    fp = resolveHullParams(*otherFibers, fp, res.warnings);
    // the whole band: the Overlap array samples this grid at hull vertices away from its
    // surface, so its values (not only its signs) count there
    FiberVolume vol = rasterizeFibers(*otherFibers, {}, fp, prog, res.warnings, false);
    if (!vol.hullSdf) {
      throw GeometryError("the second bundle's fibers have no finite points");
    }
    B = vol.hullSdf;
  }
  prog.stage("second bundle to level set");

  // --- their intersection: max(A, B) on the union of both bands --------------------------------
  prog.setRange(0.6, 0.8);
  openvdb::FloatGrid::Ptr O = A->deepCopy();
  O->tree().topologyUnion(B->tree());
  {
    // Every value, active or not, voxel or tile: inactive values carry the sign (inside
    // tiles), and a region where neither band reaches has a constant sign in both grids.
    auto a = A->getConstAccessor();
    auto b = B->getConstAccessor();
    for (auto it = O->tree().beginValueAll(); it; ++it) {
      const openvdb::Coord c = it.getCoord();
      it.setValue(std::max(a.getValue(c), b.getValue(c)));
    }
  }
  prog.check();
  TriangleMesh overlapSurface;
  marchingTetrahedra(*O, overlapSurface, &prog);
  res.overlapVolume = std::max(0.0, signedVolume(overlapSurface.points.data(), overlapSurface.triangles.data(), overlapSurface.numTriangles()));
  res.hullVolume = signedVolume(hull.points.data(), hull.triangles.data(), hull.numTriangles());
  prog.stage("overlap volume");
  if (res.overlapVolume == 0) {
    res.warnings.push_back("the bundles do not overlap");
  }

  // --- Overlap on the hull: surface distance to where B crosses zero -----------------------
  prog.setRange(0.8, 0.9);
  std::vector<float> phiB(hull.numPoints());
  {
    auto b = B->getConstAccessor();
    for (size_t i = 0; i < phiB.size(); ++i) {
      phiB[i] = sampleWorld(b, 1.0 / h, &hull.points[3 * i]);
    }
  }
  const std::vector<double> D = geodesicToZeroSet(hull, phiB);
  const double diag = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) + (hi[2] - lo[2]) * (hi[2] - lo[2]));
  std::vector<float> merged(hull.numPoints());
  for (size_t i = 0; i < merged.size(); ++i) {
    const double d = std::isinf(D[i]) ? std::max(diag, h) : D[i];
    merged[i] = float(phiB[i] < 0 ? -d : d);
  }
  res.overlap.resize(hullIn.numPoints);
  for (size_t i = 0; i < hullIn.numPoints; ++i) {
    res.overlap[i] = merged[size_t(pointMap[i])];
  }
  prog.stage("overlap outline distance");

  // --- the mask image over the hull's box ---------------------------------------------------
  prog.setRange(0.9, 1.0);
  OverlapImage& img = res.image;
  int i0[3];
  for (int k = 0; k < 3; ++k) {
    i0[k] = int(std::floor(lo[k] / h)) - 1;
    const int i1 = int(std::ceil(hi[k] / h)) + 1;
    img.dims[size_t(k)] = i1 - i0[k] + 1;
    img.origin[size_t(k)] = i0[k] * h;
  }
  img.spacing = h;
  img.mask.assign(size_t(img.dims[0]) * size_t(img.dims[1]) * size_t(img.dims[2]), 0);
  {
    auto o = O->getConstAccessor();
    for (int z = 0; z < img.dims[2]; ++z) {
      prog.report(double(z) / img.dims[2]);
      for (int y = 0; y < img.dims[1]; ++y) {
        for (int x = 0; x < img.dims[0]; ++x) {
          if (o.getValue(openvdb::Coord(i0[0] + x, i0[1] + y, i0[2] + z)) < 0) {
            img.mask[size_t(x) + size_t(img.dims[0]) * (size_t(y) + size_t(img.dims[1]) * size_t(z))] = 1;
          }
        }
      }
    }
  }
  prog.stage("overlap image");
  prog.setRange(0, 1);
  prog.report(1.0);
  return res;
}

} // namespace be
