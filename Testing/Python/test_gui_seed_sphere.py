"""GUI (issue 4, "Interactive"): the FiberTracking panel shows ParaView's interactive sphere
for SeedCenter/SeedRadius, and dragging it with the mouse re-tracks. Phantom -> HARDIModel ->
FiberTracking (sphere seeds, >= 1,000 fibers, the scene of pvpython_tracking_interactive),
camera looking down z; the test drags (XTest, left button held) from the sphere's centre
DRAG_PX pixels to the right, with ParaView's auto-apply on.
Checks: the panel has the sphere widget and its 3D sphere is drawn; SeedCenter moved along
+x by the dragged distance (converted to world units at the sphere's depth; 25% tolerance,
the widget translates at its pick point) and no more than a few percent sideways; the
tracking re-ran and its output is exactly that of a FiberTracking set to the new centre
(same fibers, point by point; the old seeds gave other fibers), every fiber passes through the new
sphere (a necessary condition only: fibers along the bundle pass it anyway), >= 1,000 fibers;
HARDIModel did not re-execute. Prints the time from the SeedCenter change to the end of the
tracking run (asserted under a second, the issue's figure) and to the next finished render."""
import os
import time

import numpy as np

import betest
import guitest
from paraview.simple import *
from paraview import servermanager
from vtkmodules.util.numpy_support import vtk_to_numpy

DRAG_PX = 60
betest.load_plugin(globals())
GetSettingsProxy("GeneralSettings").AutoApply = 1
ph = HARDIPhantom(CrossingAngle=60, SNR=30, NumberOfDirections=60)
model = HARDIModel(Input=ph)
tr = FiberTracking(Input=model, SeedType="Sphere", SeedCenter=[-24.0, 0.0, 0.0], SeedRadius=5.0,
                   SeedsPerVoxel=16, StepSize=0.5, MinLength=5.0)
view = betest.plain_view([0.1, 0.1, 0.15], view=GetActiveViewOrCreate("RenderView"))
td = Show(tr, view)
td.ColorArrayName = ["POINTS", ""]
td.AmbientColor = td.DiffuseColor = [0.85, 0.1, 0.1]
Hide(ph, view)
view.CameraFocalPoint = [-12.0, 0.0, 0.0]
view.CameraPosition = [-12.0, 0.0, 120.0]
view.CameraViewUp = [0, 1, 0]
view.CameraViewAngle = 30
import paraview.simple
paraview.simple._DisableFirstRenderCameraReset()
SetActiveSource(tr)
Render(view)
guitest.spin(2.0)

runs = {"model": 0, "tracking": 0}
stamps = {"prop": [], "tracked": [], "rendered": []}
model_obj, tr_obj = model.GetClientSideObject(), tr.GetClientSideObject()
obs = [(model_obj, model_obj.AddObserver("EndEvent", lambda *a: runs.__setitem__("model", runs["model"] + 1))),
       (tr_obj, tr_obj.AddObserver("EndEvent", lambda *a: (runs.__setitem__("tracking", runs["tracking"] + 1),
                                                         stamps["tracked"].append(time.perf_counter()))))]
prop = tr.GetProperty("SeedCenter").SMProperty
prop_tag = prop.AddObserver("ModifiedEvent", lambda *a: stamps["prop"].append(time.perf_counter()))
renwin = view.GetRenderWindow()
ren_tag = renwin.AddObserver("EndEvent", lambda *a: stamps["rendered"].append(time.perf_counter()))
first = tr.GetDataInformation().GetNumberOfCells()
print("report: fibers before the drag: %d" % first, flush=True)

sphere_widgets = guitest.widgets("pqSpherePropertyWidget")
betest.check(len(sphere_widgets) == 1, "the FiberTracking panel has %d sphere widgets, not 1" % len(sphere_widgets))
rw = guitest.render_widget()
W, H = rw.width(), rw.height()
ren = view.GetRenderer()


def to_display(p):
    ren.SetWorldPoint(p[0], p[1], p[2], 1.0)
    ren.WorldToDisplay()
    return ren.GetDisplayPoint()


def to_world(x, y, z):
    ren.SetDisplayPoint(x, y, z)
    ren.DisplayToWorld()
    w = ren.GetWorldPoint()
    return np.array([w[i] / w[3] for i in range(3)])


if sphere_widgets:
    betest.check(guitest.bring_into_view(sphere_widgets[0]), "the sphere widget's panel cannot be shown")
    guitest.spin(0.5)
    old = np.array(tr.SeedCenter)
    cx, cy, cz = to_display(old)
    col, row = int(round(cx)), int(round(H - 1 - cy))
    rpx = float(np.linalg.norm(np.array(to_display(old + [5.0, 0, 0])[:2]) - np.array([cx, cy])))
    img = guitest.grab(rw).astype(float)
    guitest.save(img, os.path.join(betest.OUTPUT, "gui_seed_sphere_before.png"))
    # the widget's wireframe sphere: light grey lines (the background is dark, the fibers red)
    grey = (img.min(axis=2) > 110) & (img.max(axis=2) - img.min(axis=2) < 50)
    yy, xx = np.mgrid[0:H, 0:W]
    inside = (xx - cx) ** 2 + (yy - (H - 1 - cy)) ** 2 <= (rpx + 4) ** 2
    print("report: sphere centre at view pixel (%d, %d), radius %.1f px; grey widget pixels inside %d, "
          "outside %d" % (col, row, rpx, grey[inside].sum(), grey[~inside].sum()), flush=True)
    betest.check(grey[inside].sum() > 100 and grey[~inside].sum() < 20, "the interactive sphere is not drawn in the view")
    sx, sy = guitest.screen_pos(rw, col, row)
    stamps["prop"].clear()
    guitest.xinput("--drag", sx, sy, sx + DRAG_PX, sy, 30)
    guitest.wait_for(lambda: len(stamps["tracked"]) > 0 and len(stamps["rendered"]) > 0 and
                     stamps["rendered"][-1] > stamps["tracked"][-1], 20.0)
    guitest.spin(1.0)
    new = np.array(tr.SeedCenter)
    # the expected move: DRAG_PX pixels at the depth of the sphere's centre
    expect = to_world(cx + DRAG_PX, cy, cz) - to_world(cx, cy, cz)
    moved = new - old
    along = float(moved.dot(expect) / np.linalg.norm(expect))
    side = float(np.linalg.norm(moved - along * expect / np.linalg.norm(expect)))
    print("report: SeedCenter %s -> %s: %.2f mm along the drag (expected %.2f), %.2f mm sideways" % (
        old.round(2).tolist(), new.round(2).tolist(), along, np.linalg.norm(expect), side), flush=True)
    betest.check(abs(along - np.linalg.norm(expect)) < 0.25 * np.linalg.norm(expect),
                 "the sphere moved %.2f mm, the drag asked for %.2f" % (along, np.linalg.norm(expect)))
    betest.check(side < 0.05 * np.linalg.norm(expect) + 0.05, "the sphere moved %.2f mm sideways" % side)
    betest.check(runs["model"] == 0, "HARDIModel re-executed %d times when only the seeds moved" % runs["model"])
    betest.check(runs["tracking"] >= 1, "FiberTracking did not re-execute after the drag")

    out = servermanager.Fetch(tr)
    n = out.GetNumberOfCells()
    pts = vtk_to_numpy(out.GetPoints().GetData())
    offsets = vtk_to_numpy(out.GetLines().GetOffsetsArray())
    radius = float(tr.SeedRadius[0]) if hasattr(tr.SeedRadius, "__len__") else float(tr.SeedRadius)
    step = 0.5
    through = sum(np.linalg.norm(pts[offsets[i]:offsets[i + 1]] - new, axis=1).min() <= radius + step
                  for i in range(n))
    print("report: fibers after the drag: %d, %d of them through the new sphere; tracking ran %d time(s), HARDIModel %d" % (n, through, runs["tracking"], runs["model"]), flush=True)
    betest.check(n >= 1000, "fewer than 1,000 fibers after the drag: %d" % n)
    betest.check(through == n, "%d fibers do not pass through the new seed sphere" % (n - through))

    # an independent run from the dragged centre gives the same fibers
    for o, tag in obs:
        o.RemoveObserver(tag)
    obs = []
    # (an unregistered proxy: a pipeline one would take over the Properties panel)
    ref = servermanager.filters.FiberTracking(Input=model, SeedType="Sphere", SeedCenter=new.tolist(),
                                              SeedRadius=5.0, SeedsPerVoxel=16, StepSize=0.5, MinLength=5.0)
    refout = servermanager.Fetch(ref)
    same = (refout.GetNumberOfCells() == n and refout.GetNumberOfPoints() == out.GetNumberOfPoints() and
            np.allclose(vtk_to_numpy(refout.GetPoints().GetData()), pts))
    betest.check(same, "the dragged tracking differs from a run at the new centre (%d vs %d fibers)" % (
        n, refout.GetNumberOfCells()))
    del ref

    if stamps["prop"] and stamps["tracked"]:
        t0 = stamps["prop"][-1]
        t1 = min([t for t in stamps["tracked"] if t >= t0] or [float("nan")])
        t2 = min([t for t in stamps["rendered"] if t >= t1] or [float("nan")])
        print("report: GUI re-tracking: %d SeedCenter change(s); last change -> tracking done %.3f s, "
              "-> view rendered %.3f s" % (len(stamps["prop"]), t1 - t0, t2 - t0), flush=True)
        # issue 4: "re-tracks 1,000 fibers in under a second" (measured 0.10-0.24 s here)
        betest.check(t1 - t0 < 1.0, "re-tracking after the drag took %.3f s" % (t1 - t0))
    else:
        betest.fail("no SeedCenter change or no tracking run was seen (%s)" % {k: len(v) for k, v in stamps.items()})
    guitest.spin(1.0)
for o, tag in obs:
    o.RemoveObserver(tag)
prop.RemoveObserver(prop_tag)
renwin.RemoveObserver(ren_tag)
del obs
betest.finish()
