"""GUI (issue 7, Marker cutaway): in the Qt client the user places the hull marker with a plain
left click on the hull. The hull of the phantom's bundle 0 is shown as "Fiber Hull" with no
cutaway; the test clicks (XTest) the "Click to Place on Hull" button of the
Hull Marker group, then clicks a render-view pixel on the hull, away from its outline.
Checks: MarkerPosition moved onto the hull surface (distance to the mesh < half a voxel) at
the point under the cursor (the ray through that pixel, cast here against the fetched
mesh), CutawayMode switched from None to Marker, the cut opened there (the fibers' red
appears around the click, the hull's color stays away from it), no filter re-executed, and
Edit > Undo puts marker and mode back in one step; a click before arming and a drag while
armed (the camera rotates) leave the marker alone. gui_shot.sh then saves the screen.
With BE_GUI_SERVER=1 the client first connects to a pvserver it starts (server-side
rendering; the filter-execution count is skipped there: the filters run on the server)."""
import os

import numpy as np

import betest
import guitest
from paraview.simple import *
from paraview import servermanager
from vtkmodules.vtkCommonCore import mutable, vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellLocator
from vtkmodules.vtkFiltersGeneral import vtkOBBTree

# BE_GUI_SERVER=1: the same in a client-server session, the client connected to a pvserver
# this script starts (server-side rendering): the pick then runs on the server
remote = bool(os.environ.get("BE_GUI_SERVER"))
server = None
if remote:
    import socket
    import subprocess
    import time
    sock = socket.socket()
    sock.bind(("127.0.0.1", 0))
    port = sock.getsockname()[1]
    sock.close()
    slog = open(os.path.join(betest.OUTPUT, "gui_hull_marker_click_pvserver.log"), "w+")
    # bounded by timeout: it also ends when gui_shot.sh stops this client after the screenshot
    server = subprocess.Popen(["timeout", "150", "pvserver", "--server-port=%d" % port,
                               "--force-offscreen-rendering"],
                              stdout=slog, stderr=subprocess.STDOUT)
    for _ in range(300):
        slog.seek(0)
        if "Accepting connection" in slog.read() or server.poll() is not None:
            break
        time.sleep(0.2)
    Connect("127.0.0.1", port)
    betest.load_plugin(globals(), remote=True)
    GetSettingsProxy("RenderViewSettings").RemoteRenderThreshold = 0
    betest.check(servermanager.ActiveConnection is not None and servermanager.ActiveConnection.IsRemote(),
                 "the GUI is not connected to the pvserver")
    print("report: client-server session, pvserver on port %d" % port, flush=True)
else:
    betest.load_plugin(globals())
HULL = [0.55, 0.65, 0.85]
ph = HARDIPhantom(NumberOfFibers=60)
b0 = Threshold(Input=OutputPort(ph, 1), Scalars=["CELLS", "Bundle"], LowerThreshold=0, UpperThreshold=0)
hull = FiberHull(Input=b0)
hull.UpdatePipeline()
view = betest.plain_view([1, 1, 1], view=GetActiveViewOrCreate("RenderView"))
fd = Show(b0, view)
fd.ColorArrayName = ["POINTS", ""]
fd.AmbientColor = fd.DiffuseColor = [0.85, 0.1, 0.1]
fd.LineWidth = 2.0
hd = Show(hull, view)
hd.SetRepresentationType("Fiber Hull")
hd.ColorArrayName = ["POINTS", ""]
hd.AmbientColor = hd.DiffuseColor = HULL
hd.CutawayMode = "None"
hd.MarkerRadius = 6.0
b = hull.GetDataInformation().GetBounds()
center = [0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5])]
view.CameraPosition = [center[0] + 15, center[1] - 110, center[2] + 80]
view.CameraFocalPoint = center
view.CameraViewUp = [0, 0, 1]
view.CameraViewAngle = 30
import paraview.simple
paraview.simple._DisableFirstRenderCameraReset()
SetActiveSource(hull)
Render(view)
guitest.spin(2.0)  # the main window lays out and the Properties panel builds its widgets

mesh = servermanager.Fetch(hull)
voxel = float(mesh.GetFieldData().GetArray("VoxelSize").GetTuple1(0))
locator = vtkCellLocator()
locator.SetDataSet(mesh)
locator.BuildLocator()
obb = vtkOBBTree()
obb.SetDataSet(mesh)
obb.BuildLocator()


def distance_to_mesh(p):
    closest, cell, sub, d2 = [0.0, 0.0, 0.0], mutable(0), mutable(0), mutable(0.0)
    locator.FindClosestPoint(p, closest, cell, sub, d2)
    return float(d2) ** 0.5


def red(img):
    r, g, bl = (img[..., k].astype(float) for k in range(3))
    return (r > 90) & (r > 2.2 * g) & (r > 2.2 * bl)


def hullish(img):
    r, g, bl = (img[..., k].astype(float) for k in range(3))
    return (bl > 40) & (bl > r + 15) & (bl >= g) & (g > 0.8 * r)


def disc(shape, cx, cy, rad):
    yy, xx = np.mgrid[0:shape[0], 0:shape[1]]
    return (xx - cx) ** 2 + (yy - cy) ** 2 <= rad * rad


rw = guitest.render_widget()
W, H = rw.width(), rw.height()
print("report: render view widget %dx%d at screen %s, voxel %.3f mm" % (W, H, guitest.screen_pos(rw, 0, 0), voxel), flush=True)
before = guitest.grab(rw)
hmask = hullish(before)
betest.check(hmask.mean() > 0.02, "the hull does not show in the render view (%.3f)" % hmask.mean())

# a hull pixel well inside its image (a 12 px disc around it all hull), left of the centre
ys, xs = np.nonzero(hmask)
target = (xs.min() + 0.3 * (xs.max() - xs.min()), 0.5 * (ys.min() + ys.max()))
ok = [(x, y) for x, y in zip(xs[::7], ys[::7])
      if 12 <= x < W - 12 and 12 <= y < H - 12 and hmask[y - 12:y + 13, x - 12:x + 13].all()]
betest.check(len(ok) > 0, "no hull pixel away from the hull's outline")
col, row = min(ok, key=lambda p: (p[0] - target[0]) ** 2 + (p[1] - target[1]) ** 2)

# the surface point under that pixel: the ray from the near to the far plane, cast against
# the hull mesh (the first crossing is the visible front wall: nothing is cut yet)
ren = view.GetRenderer()
ends = []
for z in (0.0, 1.0):
    ren.SetDisplayPoint(float(col), float(H - 1 - row), z)
    ren.DisplayToWorld()
    w = ren.GetWorldPoint()
    ends.append([w[i] / w[3] for i in range(3)])
hits = vtkPoints()
obb.IntersectWithLine(ends[0], ends[1], hits, None)
betest.check(hits.GetNumberOfPoints() > 0, "the ray through the chosen pixel misses the hull")
expected = np.array(hits.GetPoint(0)) if hits.GetNumberOfPoints() else np.zeros(3)

old_marker = list(hd.MarkerPosition)
runs = []
# (the filters' own VTK objects live in this process only in a builtin session)
observed = [] if remote else [
    (p.GetClientSideObject(), p.GetClientSideObject().AddObserver("EndEvent", lambda *a: runs.append(1)))
    for p in (ph, b0, hull)]

button = guitest.widgets("QPushButton", "BEPlaceMarkerByClick")
betest.check(len(button) == 1, "no 'Click to Place on Hull' button in the GUI")
if button:
    button = button[0]
    betest.check(guitest.bring_into_view(button), "the place-marker button cannot be brought on screen")
    sx, sy = guitest.screen_pos(rw, col, row)
    # not armed: a click on the hull is an ordinary click
    guitest.xinput(sx, sy)
    guitest.spin(1.0)
    betest.check(list(hd.MarkerPosition) == old_marker and hd.CutawayMode == "None",
                 "a click moved the marker before the toggle was on")
    guitest.click_widget(button)
    betest.check(button.isChecked(), "clicking the place-marker button did not arm it")
    print("report: clicking the hull at view pixel (%d, %d), screen (%d, %d)" % (col, row, sx, sy), flush=True)
    guitest.xinput(sx, sy)
    moved = guitest.wait_for(lambda: list(hd.MarkerPosition) != old_marker, 10.0)
    guitest.spin(1.0)
    after = guitest.grab(rw)
    marker = np.array(hd.MarkerPosition)
    dmesh = distance_to_mesh(marker)
    dexp = float(np.linalg.norm(marker - expected))
    print("report: marker %s -> %s; distance to the hull mesh %.4f mm (half voxel %.3f); to the ray's hit %s: %.3f mm" % (
        [round(v, 2) for v in old_marker], [round(v, 2) for v in marker], dmesh, voxel / 2,
        [round(v, 2) for v in expected], dexp), flush=True)
    betest.check(moved, "the click did not move MarkerPosition")
    betest.check(dmesh < voxel / 2, "the marker is %.3f mm off the hull surface" % dmesh)
    # one pixel is about 0.15 mm here: a pixel's rounding between Qt and VTK stays far below
    betest.check(dexp < voxel / 2, "the marker is %.3f mm from the surface point under the cursor" % dexp)
    betest.check(hd.CutawayMode == "Marker", "CutawayMode is %s after placing the marker, not Marker" % hd.CutawayMode)
    near = disc(before.shape, col, row, 15)
    ring = disc(before.shape, col, row, 90) & ~disc(before.shape, col, row, 60) & hmask
    print("report: red around the click: before %.3f, after %.3f; hull in a ring 60-90 px away: after %.3f" % (
        red(before)[near].mean(), red(after)[near].mean(), hullish(after)[ring].mean()), flush=True)
    betest.check(red(before)[near].mean() < 0.01, "fibers showed around the click before the cut")
    betest.check(red(after)[near].mean() > 0.10, "no fibers show in the cut around the click")
    betest.check(hullish(after)[ring].mean() > 0.6, "the hull is missing away from the marker")
    betest.check(len(runs) == 0, "placing the marker re-executed %d filters" % len(runs))

    undo = guitest.action("actionEditUndo")
    betest.check(undo is not None and undo.isEnabled(), "no enabled Edit > Undo after placing the marker")
    if undo is not None and undo.isEnabled():
        print("report: undo: %s" % undo.text(), flush=True)
        undo.trigger()
        guitest.spin(0.5)
        betest.check(np.allclose(hd.MarkerPosition, old_marker) and hd.CutawayMode == "None",
                     "one undo did not restore marker and mode: %s %s" % (list(hd.MarkerPosition), hd.CutawayMode))
        redo = guitest.action("actionEditRedo")
        if redo is not None and redo.isEnabled():
            redo.trigger()
            guitest.spin(0.5)
    # armed, a drag on the hull (away from the marker's handle, which a drag would move)
    # still rotates the camera and leaves the marker alone
    ry, rx = np.nonzero(ring & hullish(after))
    placed, cam = list(hd.MarkerPosition), list(view.GetActiveCamera().GetPosition())
    if len(rx):
        dx, dy = guitest.screen_pos(rw, rx[len(rx) // 2], ry[len(ry) // 2])
        guitest.xinput("--drag", dx, dy, dx + 40, dy + 10, 10)
        guitest.spin(1.0)
    moved_cam = float(np.linalg.norm(np.subtract(view.GetActiveCamera().GetPosition(), cam)))
    print("report: drag on the hull while armed: camera moved %.2f mm, marker moved %.4f mm" % (
        moved_cam, np.linalg.norm(np.subtract(hd.MarkerPosition, placed))), flush=True)
    betest.check(list(hd.MarkerPosition) == placed, "a drag while armed moved the marker")
    betest.check(moved_cam > 1.0, "a drag while armed did not rotate the camera")
    guitest.save(after, os.path.join(betest.OUTPUT, "gui_hull_marker_click_view.png"))
for obj, tag in observed:
    obj.RemoveObserver(tag)
del observed
betest.finish()
