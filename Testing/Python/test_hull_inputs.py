"""pvpython: Fiber Hull on inputs other than the straight crossing bundles, every criterion of
the issue checked on each:

 (a) the HARDIPhantom's ground-truth fibers (port 1) in the Fanning and Kissing configurations;
 (b) curved fibers (a U-shaped arc and a helix, two bundles) written by nibabel as a .trk with
     an oblique voxel-to-RAS affine and read back by the TractogramReader: the hull must
     enclose nibabel's own RAS-mm coordinates (the hull is in the fibers' world space);
 (c) Fiber Tracking output on the noisy phantom (HARDI Model peaks, SNR 30).

Per hull (HullId): every edge shared by exactly two triangles, once in each direction; no
non-manifold vertex; no self-intersecting triangle pair (the unit tests' independent checker,
the mesh_check tool); positive volume (outward); unit point normals agreeing with the faces;
>= 99.5% of its bundle's fiber points inside (vtkSelectEnclosedPoints) or within half a voxel
(vtkImplicitPolyDataDistance); hull / rasterized fiber volume <= 1.6. Finally one hull is
rendered with its fibers (Surface representation) to BE_OUTPUT_DIR/hull_inputs_render.png,
which must show both the hull's and the fibers' colors.
"""
import os

import numpy as np

import betest
import geometry_checks as gc
import tracking_pipeline
from paraview import servermanager
from paraview.simple import *
from vtkmodules.util.numpy_support import vtk_to_numpy

betest.load_plugin(globals())
OUT = os.path.join(betest.OUTPUT, "hull_inputs")
os.makedirs(OUT, exist_ok=True)
if not os.environ.get("BE_MESH_CHECK"):
    betest.fail("BE_MESH_CHECK does not name the mesh_check tool (self-intersections cannot be checked)")


def point_labels(fibers, array):
    """Per fiber point, the value of a cell array (0 everywhere without it)."""
    n = fibers.GetNumberOfPoints()
    arr = fibers.GetCellData().GetArray(array) if array else None
    lab = np.zeros(n, int)
    if arr is None:
        return lab
    cell = vtk_to_numpy(arr).astype(int)
    off = vtk_to_numpy(fibers.GetLines().GetOffsetsArray())
    conn = vtk_to_numpy(fibers.GetLines().GetConnectivityArray())
    for c in range(len(off) - 1):
        lab[conn[off[c]:off[c + 1]]] = cell[c]
    return lab


def check_hull(tag, fiber_source, points=None, labels=None, bundle_array="Bundle", expect_hulls=None, fibers=None,
               **props):
    """Runs Fiber Hull on fiber_source and checks every criterion; points/labels: the fiber
    points (and their bundle) to test for enclosure, by default the source's own."""
    hull = FiberHull(Input=fiber_source, BundleArrayName=bundle_array, **props)
    pd = betest.fetch(hull)
    if not betest.check(pd is not None and pd.GetNumberOfCells() > 100, "%s: no hull" % tag):
        return hull
    if fibers is None:
        fibers = betest.fetch(fiber_source)
    if points is None:
        points = gc.fiber_points(fibers)
        labels = point_labels(fibers, bundle_array)
    fd = pd.GetFieldData()
    voxel = fd.GetArray("VoxelSize").GetValue(0)
    ratio = fd.GetArray("HullVolume").GetValue(0) / fd.GetArray("RasterizedFiberVolume").GetValue(0)
    hull_id = vtk_to_numpy(pd.GetCellData().GetArray("HullId"))
    hull_bundle = vtk_to_numpy(pd.GetCellData().GetArray("Bundle"))
    ids = sorted(set(hull_id.tolist()))
    print("%s: %d fibers, %d hulls, %d triangles, voxel %.3f mm, hull/rasterized volume %.3f, sparse grids %.1f MB"
          % (tag, fibers.GetNumberOfCells(), len(ids), pd.GetNumberOfCells(), voxel, ratio,
             fd.GetArray("SparseGridBytes").GetValue(0) / 1e6), flush=True)
    betest.check(ratio <= 1.6, "%s: hull volume / rasterized fiber volume %.3f > 1.6" % (tag, ratio))
    if expect_hulls is not None:
        betest.check(len(ids) == expect_hulls, "%s: %d hulls, expected %d" % (tag, len(ids), expect_hulls))
    normals = vtk_to_numpy(pd.GetPointData().GetNormals()).astype(float)
    betest.check(np.allclose(np.linalg.norm(normals, axis=1), 1, atol=1e-4), "%s: point normals are not unit" % tag)
    pts, tris = gc.triangles(pd)
    fn = np.cross(pts[tris[:, 1]] - pts[tris[:, 0]], pts[tris[:, 2]] - pts[tris[:, 0]])
    acc = np.zeros_like(pts)
    for k in range(3):
        np.add.at(acc, tris[:, k], fn)
    agree = ((acc * normals).sum(1) > 0).mean()
    betest.check(agree >= 0.999, "%s: point normals disagree with the faces at %.4f of the points" % (tag, 1 - agree))
    # Enclosure per bundle: its points inside the union of its hulls (ray parity), or within
    # half a voxel of one (brute-force distance). (vtkSelectEnclosedPoints, tried first, votes
    # over random rays and flagged different deep-inside points on identical hulls per run.)
    for b in sorted(set(hull_bundle.tolist())):
        p = points[labels == b]
        out = None
        for h in ids:
            if int(hull_bundle[hull_id == h][0]) != b:
                continue
            r = gc.mesh_check(gc.submesh(pd, "HullId", h), os.path.join(OUT, "mesh.bin"), p, 0.5 * voxel)
            if r is None:
                break
            o = set(r["outside"])
            out = o if out is None else out & o
        if out is None:
            betest.fail("%s: the mesh_check tool is missing" % tag)
            continue
        frac = 1 - len(out) / len(p)
        print("  bundle %d: %d fiber points, %.5f inside or within half a voxel" % (b, len(p), frac), flush=True)
        betest.check(frac >= 0.995, "%s bundle %d: only %.4f of the fiber points inside" % (tag, b, frac))
    for h in ids:
        m = gc.submesh(pd, "HullId", h)
        r = gc.mesh_check(m, os.path.join(OUT, "mesh.bin"))
        if r is None:
            betest.fail("%s: the mesh_check tool is missing" % tag)
            continue
        print("  hull %d: %d edges, %d not shared by two triangles, %d misoriented, %d non-manifold vertices, "
              "%d self-intersecting pairs, volume %.0f mm3" % (h, r["edges"], r["not_two"], r["same_direction"],
              r["nonmanifold_vertices"], r["self_intersections"], r["volume"]), flush=True)
        for key, what in (("not_two", "edges not shared by exactly two triangles"),
                          ("same_direction", "inconsistently oriented edges"),
                          ("nonmanifold_vertices", "non-manifold vertices"),
                          ("self_intersections", "self-intersecting triangle pairs")):
            betest.check(r[key] == 0, "%s hull %d: %d %s" % (tag, h, r[key], what))
        betest.check(r["volume"] > 0, "%s hull %d is not oriented outward" % (tag, h))
    return hull


# --- (a) phantom ground truth: fanning and kissing --------------------------------------------
for conf in ("Fanning", "Kissing"):
    ph = HARDIPhantom(Configuration=conf)
    check_hull("phantom %s" % conf, OutputPort(ph, 1), expect_hulls=2, fibers=servermanager.Fetch(ph, idx=1))

# --- (b) curved bundles written by nibabel as .trk ----------------------------------------------
import nibabel as nib
from nibabel.streamlines import Tractogram, TrkFile

rng = np.random.default_rng(5)


def bundle(curve, length, radius, n, step=0.7):
    s = np.arange(0, length, step)
    c = curve(s)
    t = np.gradient(c, axis=0)
    t /= np.linalg.norm(t, axis=1)[:, None]
    u = np.cross(t, [0.3, 0.2, 0.93])
    u /= np.linalg.norm(u, axis=1)[:, None]
    v = np.cross(t, u)
    out = []
    for _ in range(n):
        r, th, ph = radius * np.sqrt(rng.uniform()), rng.uniform(0, 2 * np.pi), rng.uniform(0, 2 * np.pi)
        w = 0.5 * np.sin(s / 6.0 + ph)
        out.append((c + (r * np.cos(th) + w)[:, None] * u + r * np.sin(th) * v).astype(np.float32))
    return out


arc = bundle(lambda s: np.stack([20 * np.cos(s / 20), 20 * np.sin(s / 20), 0 * s], 1), np.pi * 20, 3.5, 120)
L = np.hypot(2 * np.pi * 12, 25)
helix = bundle(lambda s: np.stack([12 * np.cos(2 * np.pi * s / L) + 55, 12 * np.sin(2 * np.pi * s / L),
                                   25 * s / L], 1), 1.3 * L, 3.0, 120)
streamlines = arc + helix
affine = np.array([[0.0, -1.25, 0.1, 40.0], [1.2, 0.0, 0.0, -30.0], [0.0, 0.1, 1.5, 10.0], [0, 0, 0, 1]])
trk = os.path.join(OUT, "curved.trk")
header = {"dimensions": (120, 100, 60), "voxel_sizes": (1.2, 1.25, 1.5), "voxel_to_rasmm": affine}
tg = Tractogram(streamlines, data_per_streamline={"Bundle": np.repeat([[0.0], [1.0]], [len(arc), len(helix)], 0)},
                affine_to_rasmm=np.eye(4))
TrkFile(tg, header=header).save(trk)
ref = nib.streamlines.load(trk)  # nibabel's own reading, in RAS mm
ref_points = np.concatenate(list(ref.streamlines)).astype(float)
ref_labels = np.concatenate([np.full(len(s), int(b)) for s, b in
                             zip(ref.streamlines, ref.tractogram.data_per_streamline["Bundle"][:, 0])])
reader = TractogramReader(FileNames=[trk])
rd = betest.fetch(reader)
print("nibabel .trk: %d streamlines, %d points (reader: %d cells, %d points, cell arrays %s)"
      % (len(ref.streamlines), len(ref_points), rd.GetNumberOfCells(), rd.GetNumberOfPoints(),
         [rd.GetCellData().GetArrayName(i) for i in range(rd.GetCellData().GetNumberOfArrays())]), flush=True)
bundle_array = "Bundle" if rd.GetCellData().GetArray("Bundle") else ""
betest.check(bundle_array == "Bundle", "the .trk's Bundle property did not arrive as a cell array")
curved_hull = check_hull("nibabel .trk (arc + helix)", reader, points=ref_points,
                         labels=ref_labels if bundle_array else np.zeros(len(ref_points), int),
                         bundle_array=bundle_array, expect_hulls=2)

# --- (c) tracking output on the noisy phantom ----------------------------------------------------
ph, tr = tracking_pipeline.make(globals(), truth=False, snr=30)
tracked_hull = check_hull("Fiber Tracking output", tr, bundle_array="")

# --- bad input through the filters: NaN points, single-point fibers, empty data, open surface --
from vtkmodules.util.numpy_support import numpy_to_vtk, numpy_to_vtkIdTypeArray
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter


def write_fibers(path, fibers):
    pts = np.concatenate(fibers).astype(np.float32) if fibers else np.zeros((0, 3), np.float32)
    off = np.concatenate([[0], np.cumsum([len(f) for f in fibers])]).astype(np.int64)
    pd = vtkPolyData()
    p = vtkPoints()
    p.SetData(numpy_to_vtk(pts, deep=True))
    pd.SetPoints(p)
    ca = vtkCellArray()
    ca.SetData(numpy_to_vtkIdTypeArray(off, deep=True), numpy_to_vtkIdTypeArray(np.arange(len(pts), dtype=np.int64), deep=True))
    pd.SetLines(ca)
    w = vtkXMLPolyDataWriter()
    w.SetFileName(path)
    w.SetInputData(pd)
    w.Write()
    return XMLPolyDataReader(FileName=[path])


tube = bundle(lambda s: np.stack([s - 15, 0 * s, 0 * s], 1), 30, 3.0, 40)
tube[3] = tube[3].copy()
tube[3][5] = np.nan                                    # one NaN point
messy = tube + [np.array([[0.0, 12.0, 0.0]], np.float32), np.array([[0.0, -12.0, 0.0]], np.float32)]  # two one-point fibers
src = write_fibers(os.path.join(OUT, "messy.vtp"), messy)
gc.clear()
mh = betest.fetch(FiberHull(Input=src))
hull_ids = set(vtk_to_numpy(mh.GetCellData().GetArray("HullId")).tolist()) if mh and mh.GetNumberOfCells() else set()
print("NaN point + single-point fibers: %d triangles, hulls %s, warned NaN %s, warned single %s"
      % (mh.GetNumberOfCells() if mh else 0, sorted(hull_ids), gc.said("not finite"), gc.said("single point")), flush=True)
betest.check(len(hull_ids) == 3, "expected the bundle's hull and one ball per single-point fiber, got %s" % sorted(hull_ids))
betest.check(gc.said("not finite") and gc.said("single point"), "no warnings for NaN / single-point fibers: %s" % gc.messages)
md = betest.fetch(FiberDistance(Input=src))
mdd = vtk_to_numpy(md.GetPointData().GetArray("HullDistance"))
nan_index = sum(len(f) for f in tube[:3]) + 5
betest.check(np.isnan(mdd[nan_index]) and np.isfinite(np.delete(mdd, nan_index)).all() and (np.delete(mdd, nan_index) <= 0).all(),
             "Fiber Distance: the NaN point should get NaN, every other point a distance <= 0 to its own hull")
empty = write_fibers(os.path.join(OUT, "empty.vtp"), [])
for name, make, pattern in (("Fiber Hull", lambda: FiberHull(Input=empty), "no (points|line|fibers)"),
                            ("Fiber Distance", lambda: FiberDistance(Input=empty), "no points"),
                            ("Bundle Intersection", lambda: BundleIntersection(Input=curved_hull, Bundle=empty), "empty")):
    gc.clear()
    out = betest.fetch(make())
    is_empty = out is None or out.GetNumberOfPoints() == 0
    print("empty input to %s: empty output %s, message %s" % (name, is_empty, gc.said(pattern)), flush=True)
    betest.check(is_empty and gc.said(pattern), "%s on empty input: empty %s, messages %s" % (name, is_empty, gc.messages))
gc.clear()
cap = Sphere(Center=[0.0, 20.0, 0.0], Radius=8, StartTheta=0, EndTheta=180, ThetaResolution=32, PhiResolution=32)
oi = betest.fetch(BundleIntersection(Input=curved_hull, Bundle=cap))
print("open surface as the second bundle: output %d points, warned %s" % (oi.GetNumberOfPoints() if oi else 0, gc.said("not a closed surface")), flush=True)
betest.check(gc.said("not a closed surface"), "no warning for an open second surface: %s" % gc.messages)

# --- progress and abort through VTK (builtin session: the filters' own objects) ----------------
for name, make in (("Fiber Hull", lambda: FiberHull(Input=reader)),
                   ("Fiber Distance", lambda: FiberDistance(Input=reader)),
                   ("Bundle Intersection", lambda: BundleIntersection(Input=curved_hull, Bundle=reader))):
    for abort in (False, True):
        proxy = make()
        alg = proxy.GetClientSideObject()
        seen = []

        def on_progress(obj, event, seen=seen, abort=abort):
            seen.append(obj.GetProgress())
            if abort and len(seen) == 3:
                obj.SetAbortExecute(1)

        tag = alg.AddObserver("ProgressEvent", on_progress)
        proxy.UpdatePipeline()
        alg.RemoveObserver(tag)
        out = alg.GetOutputDataObject(0)
        n = out.GetNumberOfPoints() if out else 0
        print("%s%s: %d progress events, last %.2f, output %d points"
              % (name, " (aborted at the 3rd)" if abort else "", len(seen), seen[-1] if seen else -1, n), flush=True)
        if abort:
            betest.check(n == 0 and len(seen) < 20, "%s: abort not honoured (%d events, %d points)" % (name, len(seen), n))
        else:
            betest.check(len(seen) >= 5 and seen[-1] == 1.0 and n > 0, "%s: progress not reported (%s)" % (name, seen[:8]))
            # a progress event per OpenVDB poll flooded the GUI (10k events before the throttle)
            betest.check(len(seen) <= 400, "%s: %d progress events" % (name, len(seen)))
        Delete(proxy)

# --- render the curved hull with its fibers and look at it --------------------------------------
view = betest.plain_view([1.0, 1.0, 1.0], [800, 600])
fib = Show(reader, view)
fib.ColorArrayName = ["POINTS", ""]
fib.AmbientColor = fib.DiffuseColor = [0.85, 0.1, 0.1]
hs = Show(curved_hull, view)
hs.Representation = "Surface"
hs.ColorArrayName = ["POINTS", ""]
hs.AmbientColor = hs.DiffuseColor = [0.2, 0.45, 0.9]
hs.Opacity = 0.45
view.CameraPosition = [27.0, -60.0, 110.0]
view.CameraFocalPoint = [27.0, 0.0, 5.0]
view.CameraViewUp = [0.0, 1.0, 0.0]
view.ResetCamera()
SetActiveView(view)
GetActiveCamera().Dolly(1.3)
png = os.path.join(betest.OUTPUT, "hull_inputs_render.png")
SaveScreenshot(png, view, ImageResolution=[800, 600])
img = betest.read_png(png)
covered = (img.min(axis=2) < 200).mean()                          # not the white background
blue = (img[:, :, 2] > img[:, :, 0] + 20).mean()                  # the hull alone (its rim)
red = ((img[:, :, 0] > img[:, :, 2] + 20) & (img[:, :, 0] > img[:, :, 1] + 60)).mean()  # fibers through it
print("render: %s, covered %.3f, hull rim %.3f, fibers %.3f of the pixels" % (png, covered, blue, red), flush=True)
betest.check(covered > 0.08 and blue > 0.005 and red > 0.04,
             "the render does not show the hull and its fibers (covered %.3f, hull %.3f, fibers %.3f)" % (covered, blue, red))
betest.finish()
