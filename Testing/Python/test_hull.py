"""pvpython: Fiber Hull on the phantom's ground-truth fibers.

One closed (every edge shared by exactly two triangles), consistently and outward oriented hull
with unit point normals per bundle; >= 99.5% of each bundle's fiber points inside its hull
(ray parity, geometry_checks.enclosed) or within half a voxel of it (vtkImplicitPolyDataDistance); hull
volume (vtkMassProperties) / rasterized fiber volume <= 1.6; fibers poke through a strongly
smoothed hull only with KeepOutsideFibers off; bad input gives an error and an empty output.
Self-intersections and non-manifold vertices: the unit tests' independent checker (mesh_check).
"""
import os

import numpy as np

import betest
import geometry_checks as gc
from paraview import servermanager
from paraview.simple import *
from vtkmodules.util.numpy_support import vtk_to_numpy

betest.load_plugin(globals())

ph = HARDIPhantom()
fibers = servermanager.Fetch(ph, idx=1)
fpts = gc.fiber_points(fibers)
bundle_of_cell = vtk_to_numpy(fibers.GetCellData().GetArray("Bundle")).astype(int)
off = vtk_to_numpy(fibers.GetLines().GetOffsetsArray())
conn = vtk_to_numpy(fibers.GetLines().GetConnectivityArray())
point_bundle = np.empty(len(fpts), int)
for c in range(len(off) - 1):
    point_bundle[conn[off[c]:off[c + 1]]] = bundle_of_cell[c]

hull = FiberHull(Input=OutputPort(ph, 1))
pd = betest.fetch(hull)
betest.check(pd is not None and pd.GetNumberOfCells() > 1000, "no hull")
fd = pd.GetFieldData()
voxel = fd.GetArray("VoxelSize").GetValue(0)
ratio = fd.GetArray("HullVolume").GetValue(0) / fd.GetArray("RasterizedFiberVolume").GetValue(0)
print("hull: %d points, %d triangles, voxel %.3f mm, hull/rasterized volume %.3f"
      % (pd.GetNumberOfPoints(), pd.GetNumberOfCells(), voxel, ratio), flush=True)
betest.check(ratio <= 1.6, "hull volume / rasterized fiber volume %.3f > 1.6" % ratio)

hull_id = vtk_to_numpy(pd.GetCellData().GetArray("HullId"))
hull_bundle = vtk_to_numpy(pd.GetCellData().GetArray("Bundle"))
betest.check(sorted(set(hull_id.tolist())) == [0, 1], "expected one hull per bundle, got %s" % sorted(set(hull_id)))
normals = vtk_to_numpy(pd.GetPointData().GetNormals())
betest.check(np.allclose(np.linalg.norm(normals, axis=1), 1, atol=1e-4), "point normals are not unit")
pts, tris = gc.triangles(pd)
# Normals point outward: they agree with the (area-weighted) face normals around each point.
fn = np.cross(pts[tris[:, 1]] - pts[tris[:, 0]], pts[tris[:, 2]] - pts[tris[:, 0]])
acc = np.zeros_like(pts)
for k in range(3):
    np.add.at(acc, tris[:, k], fn)
agree = ((acc * normals).sum(1) > 0).mean()
betest.check(agree >= 0.999, "point normals disagree with the faces at %.4f of the points" % (1 - agree))

total = 0.0
for h in (0, 1):
    m = gc.submesh(pd, "HullId", h)
    b = int(hull_bundle[hull_id == h][0])
    _, mt = gc.triangles(m)
    nedges, bad, same = gc.edge_report(mt)
    vol = gc.volume(m)
    total += vol
    p = fpts[point_bundle == b]
    inside = gc.enclosed(p, m)
    near = np.abs(gc.implicit_distance(p[~inside], m)) <= 0.5 * voxel if (~inside).any() else np.array([], bool)
    frac = (inside.sum() + near.sum()) / len(p)
    print("hull %d (bundle %d): %d edges, %d not shared by two triangles, %d misoriented, volume %.0f mm3, "
          "fiber points inside or within half a voxel %.5f" % (h, b, nedges, bad, same, vol, frac), flush=True)
    betest.check(bad == 0, "hull %d: %d edges not shared by exactly two triangles" % (h, bad))
    betest.check(same == 0, "hull %d: %d inconsistently oriented edges" % (h, same))
    betest.check(vol > 0, "hull %d is not oriented outward" % h)
    betest.check(frac >= 0.995, "hull %d: only %.4f of its fiber points inside" % (h, frac))
    mc = gc.mesh_check(m, os.path.join(betest.OUTPUT, "test_hull_mesh.bin"))
    if betest.check(mc is not None, "the mesh_check tool (BE_MESH_CHECK) is missing"):
        print("hull %d: %d self-intersecting triangle pairs, %d non-manifold vertices"
              % (h, mc["self_intersections"], mc["nonmanifold_vertices"]), flush=True)
        betest.check(mc["self_intersections"] == 0, "hull %d intersects itself" % h)
        betest.check(mc["nonmanifold_vertices"] == 0, "hull %d has non-manifold vertices" % h)
betest.check(abs(total / fd.GetArray("HullVolume").GetValue(0) - 1) < 1e-3,
             "HullVolume %.1f disagrees with vtkMassProperties %.1f" % (fd.GetArray("HullVolume").GetValue(0), total))

# --- KeepOutsideFibers: a sparse bundle under a strongly shrinking smoother -----------------
sparse = HARDIPhantom(NumberOfFibers=20)
sparse_fibers = gc.fiber_points(servermanager.Fetch(sparse, idx=1))
outside = {}
for keep in (0, 1):
    h = FiberHull(Input=OutputPort(sparse, 1), SmoothingMethod="Laplacian", SmoothingIterations=60,
                  SmoothingStrength=0.7, ClosingSteps=1, KeepOutsideFibers=keep)
    s = betest.fetch(h)
    inside = np.zeros(len(sparse_fibers), bool)
    for k in set(vtk_to_numpy(s.GetCellData().GetArray("HullId")).tolist()):
        inside |= gc.enclosed(sparse_fibers, gc.submesh(s, "HullId", k))
    outside[keep] = int((~inside).sum())
print("sparse fibers: %d points, %d outside the hull with KeepOutsideFibers off, %d with it on"
      % (len(sparse_fibers), outside[0], outside[1]), flush=True)
betest.check(outside[0] > 0.01 * len(sparse_fibers), "without the constraint no fiber pokes through (test too weak)")
betest.check(outside[1] == 0, "%d fiber points poke through the constrained hull" % outside[1])

# --- bad input: clear error, empty output, no crash -------------------------------------------
for tag, src, props, pattern in (
        ("no lines", Sphere(), {}, "no line or polyline"),
        ("voxel too small", OutputPort(ph, 1), {"VoxelSize": 1e-6}, "VoxelSize"),
        ("bad strength", OutputPort(ph, 1), {"SmoothingStrength": 2.0}, "SmoothingStrength")):
    gc.clear()
    out = betest.fetch(FiberHull(Input=src, **props))
    empty = out is None or out.GetNumberOfPoints() == 0
    print("bad input %-16s empty=%s message=%s" % (tag, empty, gc.said(pattern)), flush=True)
    betest.check(empty, "%s: the output is not empty" % tag)
    betest.check(gc.said(pattern), "%s: no message matching %r (got %s)" % (tag, pattern, gc.messages))
betest.finish()
