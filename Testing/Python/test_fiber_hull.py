"""Fiber Hull representation on the phantom: the hull of bundle 0 (with the Overlap array of
Bundle Intersection against bundle 1) over both bundles' fibers, fixed window and camera.

For every cutaway mode: a render baseline and pixel checks that do not depend on it: where a
mode cuts, fiber colors show (red bundle 0 inside the hull); where it does not, the hull's
color does. Without a cutaway no fiber inside the hull shows (depth against the fibers), the
silhouettes are there (dark pixels that vanish with SilhouetteWidth 0). Moving the marker or
the plane changes the image and re-executes no filter. One script for every way a user runs
ParaView (argument: builtin, pvbatch, clientserver, mpi); all compare with the same baselines.
"""
import math
import os
import sys

import numpy as np

import betest
from paraview.simple import *

mode = sys.argv[1] if len(sys.argv) > 1 else "builtin"
remote = mode in ("clientserver", "mpi")
if remote:
    Connect("127.0.0.1", int(os.environ["BE_SERVER_PORT"]))
    betest.load_plugin(globals(), remote=True)
    GetSettingsProxy("RenderViewSettings").RemoteRenderThreshold = 0
else:
    betest.load_plugin(globals())

W, H = 480, 360
HULL = np.array([0.55, 0.65, 0.85])
ph = HARDIPhantom(NumberOfFibers=60)
fibers = OutputPort(ph, 1)
b0 = Threshold(Input=fibers, Scalars=["CELLS", "Bundle"], LowerThreshold=0, UpperThreshold=0)
b1 = Threshold(Input=fibers, Scalars=["CELLS", "Bundle"], LowerThreshold=1, UpperThreshold=1)
hull = FiberHull(Input=b0)
marked = BundleIntersection(Input=hull, Bundle=b1)
marked.UpdatePipeline()
shown = marked
if mode == "mpi":
    # Split the hull between the two ranks (the phantom's bundle lands on one rank): the
    # silhouettes must not draw the split.
    shown = ExtractSurface(Input=RedistributeDataSet(Input=marked))
    ranks = ProcessIdScalars(Input=shown)
    ranks.UpdatePipeline()
    rank_range = ranks.PointData["ProcessId"].GetRange()
    print("hull points on ranks %g..%g" % rank_range, flush=True)
    betest.check(rank_range == (0.0, 1.0), "the hull is not split between the ranks: %s" % (rank_range,))
    Delete(ranks)
bounds = marked.GetDataInformation().GetBounds()
center = [0.5 * (bounds[0] + bounds[1]), 0.5 * (bounds[2] + bounds[3]), 0.5 * (bounds[4] + bounds[5])]

view = betest.plain_view([1, 1, 1], [W, H])
for src, color in ((b0, [0.85, 0.1, 0.1]), (b1, [0.1, 0.7, 0.1])):
    d = Show(src, view)
    d.ColorArrayName = ["POINTS", ""]
    d.AmbientColor = d.DiffuseColor = color
    d.LineWidth = 2.0
hd = Show(shown, view)
hd.SetRepresentationType("Fiber Hull")
hd.ColorArrayName = ["POINTS", ""]
hd.AmbientColor = hd.DiffuseColor = list(HULL)

view.CameraPosition = [center[0] + 15, center[1] - 110, center[2] + 80]
view.CameraFocalPoint = center
view.CameraViewUp = [0, 0, 1]
view.CameraViewAngle = 30
import paraview.simple
paraview.simple._DisableFirstRenderCameraReset()  # keep this camera (project() relies on it)


def project(p):
    """Pixel (column, row from the top) of world point p for the view's camera."""
    eye = np.array(view.CameraPosition, float)
    f = np.array(view.CameraFocalPoint, float) - eye
    f /= np.linalg.norm(f)
    up = np.array(view.CameraViewUp, float)
    right = np.cross(f, up)
    right /= np.linalg.norm(right)
    up = np.cross(right, f)
    d = np.array(p, float) - eye
    z = d.dot(f)
    t = math.tan(math.radians(view.CameraViewAngle) / 2)
    x = d.dot(right) / (z * t * W / H)
    y = d.dot(up) / (z * t)
    return int(round((x + 1) / 2 * W)), int(round((1 - y) / 2 * H))


def shot(name):
    Render(view)
    path = os.path.join(betest.OUTPUT, "fiber_hull_%s_%s.png" % (name, mode))
    SaveScreenshot(path, view, ImageResolution=[W, H])
    return path, betest.read_png(path)[::-1]  # the PNG reader's row 0 is the bottom


def dark_like_baseline(name, img):
    """The silhouettes' dark pixels match the baseline's in number (a false line along a rank
    split or a missing contour changes it by far more than rendering noise; so do lines that
    a rank in front draws over what another rank holds nearer, when the ranks' images of a
    translucent hull are blended in visibility order without depth)."""
    base = betest.read_png(os.path.join(betest.BASELINES, name + ".png"))
    nb, nc = int((base.max(axis=2) < 50).sum()), int((img.max(axis=2) < 50).sum())
    print("%s: %d dark pixels, baseline %d" % (name, nc, nb), flush=True)
    betest.check(abs(nc - nb) <= 0.05 * nb + 20, "%s: %d dark pixels, baseline %d" % (name, nc, nb))


def red(img):      # bundle 0's fibers (lit: a range of reds)
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    return (r > 90) & (r > 2.2 * g) & (r > 2.2 * b)


def green(img):    # bundle 1's fibers
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    return (g > 90) & (g > 1.8 * r) & (g > 1.8 * b)


def hullish(img):  # the hull's blue-grey, any shade
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    return (b > 40) & (b > r + 15) & (b >= g) & (g > 0.8 * r)


def frac(mask, box):
    c0, r0, c1, r1 = box
    return float(mask[r0:r1, c0:c1].mean())


def disc(cx, cy, rad):
    yy, xx = np.mgrid[0:H, 0:W]
    return (xx - cx) ** 2 + (yy - cy) ** 2 <= rad * rad


def report(name, **vals):
    print(name + ": " + ", ".join("%s %.3f" % kv for kv in vals.items()), flush=True)


# --- 1. no cutaway: the hull hides bundle 0, silhouettes drawn --------------------------------
hd.CutawayMode = "None"
path, img = shot("none")
betest.compare_image(path, "fiber_hull_none", tolerance=3.0, max_bad_fraction=0.02)
dark_like_baseline("fiber_hull_none", img)
cx, cy = project(center)
core = disc(cx, cy, 25)
core &= ~green(img)  # bundle 1 passes in front of the hull here
foot = hullish(img)  # where the uncut hull shows; the checks below look only there
report("none", red_in_core=red(img)[core].mean(), hull_in_core=hullish(img)[core].mean())
betest.check(red(img)[core].mean() < 0.01, "fibers inside the uncut hull show through")
betest.check(hullish(img)[core].mean() > 0.8, "the hull's color is missing at its centre")
dark = (img.max(axis=2) < 50).sum()
hd.SilhouetteWidth = 0
_, img0 = shot("nosil")
dark0 = (img0.max(axis=2) < 50).sum()
report("silhouettes", dark_px=dark, dark_px_without=dark0)
betest.check(dark > dark0 + 300, "silhouettes add too few dark pixels: %d vs %d" % (dark, dark0))
hd.SilhouetteWidth = 1.5

# --- 2. marker: a spherical cut around a point on the hull's top -----------------------------
top = [center[0], center[1], bounds[5]]
hd.CutawayMode = "Marker"
hd.MarkerPosition = top
hd.MarkerRadius = 8
path, img = shot("marker")
betest.compare_image(path, "fiber_hull_marker", tolerance=3.0, max_bad_fraction=0.02)
dark_like_baseline("fiber_hull_marker", img)
mx, my = project(top)
inner, ring = disc(mx, my, 12) & foot, disc(mx, my, 60) & ~disc(mx, my, 40) & foot
report("marker", red_inside=red(img)[inner].mean(), hull_outside=hullish(img)[ring].mean())
betest.check(red(img)[inner].mean() > 0.15, "no fibers inside the marker's cut")
betest.check(hullish(img)[ring].mean() > 0.6, "the hull is missing outside the marker's cut")

# --- 3. view centre: a circle around the viewport centre, follows the camera -----------------
hd.CutawayMode = "ViewCenter"
hd.CutawayRadius = 0.2
hd.CutawaySmoothness = 0.3
path, img = shot("viewcenter")
betest.compare_image(path, "fiber_hull_viewcenter", tolerance=3.0, max_bad_fraction=0.02)
dark_like_baseline("fiber_hull_viewcenter", img)
inner = disc(W / 2, H / 2, 0.15 * H) & foot
ends = np.zeros((H, W), bool)
for p in ([bounds[0] + 6, center[1], center[2]], [bounds[1] - 6, center[1], center[2]]):
    ex, ey = project(p)
    ends |= disc(ex, ey, 10)
ends &= foot
report("viewcenter", red_inside=red(img)[inner].mean(), hull_at_ends=hullish(img)[ends].mean())
betest.check(red(img)[inner].mean() > 0.15, "no fibers inside the view-centre cut")
betest.check(hullish(img)[ends].mean() > 0.8, "the hull is missing outside the view-centre cut")
# a screenshot larger than the view renders in tiles (4 here): the circle stays around the
# whole image's centre, the same size relative to it
tpath = os.path.join(betest.OUTPUT, "fiber_hull_viewcenter_tiled_%s.png" % mode)
SaveScreenshot(tpath, view, ImageResolution=[2 * W, 2 * H])
timg = betest.read_png(tpath)[::-1][::2, ::2]
report("viewcenter tiled", red_inside=red(timg)[inner].mean(), hull_at_ends=hullish(timg)[ends].mean())
# (thinner lines after the 2x subsampling: 0.47 against 0.60; with the circle misplaced 0.15)
betest.check(red(timg)[inner].mean() > 0.6 * red(img)[inner].mean(),
             "too few fibers inside the view-centre cut of a tiled screenshot: %.3f, untiled %.3f"
             % (red(timg)[inner].mean(), red(img)[inner].mean()))
betest.check(hullish(timg)[ends].mean() > 0.8, "the hull is missing outside the view-centre cut of a tiled screenshot")

# --- 4. view vector: see-through where the hull faces the viewer ----------------------------
hd.CutawayMode = "ViewVector"
hd.FacingThreshold = 0.5
hd.CutawaySmoothness = 0.2
path, img = shot("viewvector")
betest.compare_image(path, "fiber_hull_viewvector", tolerance=3.0, max_bad_fraction=0.02)
dark_like_baseline("fiber_hull_viewvector", img)
core = disc(cx, cy, 25) & foot
report("viewvector", red_in_core=red(img)[core].mean())
betest.check(red(img)[core].mean() > 0.15, "no fibers where the hull faces the viewer")
# dithered instead of blended: the same cut, the fibers show as much
hd.DitheredTransparency = 1
_, imgd = shot("viewvector_dithered")
report("viewvector dithered", red_in_core=red(imgd)[core].mean())
betest.check(abs(red(imgd)[core].mean() - red(img)[core].mean()) < 0.15,
             "dithered view-vector cut shows %.3f fibers, blended %.3f" % (red(imgd)[core].mean(), red(img)[core].mean()))
hd.DitheredTransparency = 0
hd.FacingThreshold = 1.0
hd.CutawaySmoothness = 0.0
_, img1 = shot("viewvector_opaque")
betest.check(red(img1)[core].mean() < 0.02, "FacingThreshold 1 should leave the hull opaque")

# --- 5. plane: the +x side cut away, the cross-section outlined in yellow ---------------------
hd.CutawayMode = "Plane"
hd.PlaneOrigin = center
hd.PlaneNormal = [1, -0.6, 0.3]  # tilted toward the camera: the cross-section shows
path, img = shot("plane")
betest.compare_image(path, "fiber_hull_plane", tolerance=3.0, max_bad_fraction=0.02)
dark_like_baseline("fiber_hull_plane", img)
right = disc(*project([center[0] + 20, center[1], center[2]]), 12) & foot
left = disc(*project([center[0] - 20, center[1], center[2]]), 12) & foot
yellow = (img[..., 0] > 200) & (img[..., 1] > 200) & (img[..., 2] < 80)
report("plane", red_cut_side=red(img)[right].mean(), hull_kept_side=hullish(img)[left].mean(),
       yellow_px=yellow.sum())
betest.check(red(img)[right].mean() > 0.15, "no fibers on the cut side of the plane")
betest.check(hullish(img)[left].mean() > 0.8, "the hull is missing on the kept side of the plane")
betest.check(yellow.sum() > 100, "no yellow cross-section outline")
# moving the plane moves the cut: now the -x half is cut
hd.PlaneNormal = [-1, 0.6, -0.3]
_, img2 = shot("plane_flipped")
betest.check(red(img2)[left].mean() > 0.15 and hullish(img2)[right].mean() > 0.8,
             "flipping the plane normal did not flip the cut")

# --- 6. intersection marking: the overlap with bundle 1 transparent, outlined light blue ------
hd.CutawayMode = "None"
hd.IntersectionMarking = 1
path, img = shot("intersection")
betest.compare_image(path, "fiber_hull_intersection", tolerance=3.0, max_bad_fraction=0.02)
dark_like_baseline("fiber_hull_intersection", img)
blue = (img[..., 2] > 220) & (img[..., 1] > 160) & (img[..., 0] > 100) & (img[..., 0] < 190)
report("intersection", light_blue_px=blue.sum())
betest.check(blue.sum() > 100, "no light-blue overlap outline")
hd.IntersectionMarking = 0

# --- 6b. blended route: the same image as depth peeling -----------------------------------
# A hull that is the only partly transparent thing in the view is blended after the opaque
# pass instead of going through depth peeling (AlwaysDepthPeel 0, the default); the images
# must agree with the depth-peeled ones. With anything else translucent in the view, depth
# peeling again (a translucent bundle here). With 2 ranks the hull always goes through depth
# peeling (a split hull needs ordered compositing), so both images are the same there.
local = mode in ("builtin", "pvbatch")  # where the route can be read (the rendering process)


def route():
    hd.UpdatePropertyInformation()
    return hd.GetProperty("TranslucencyRoute").GetData()


view.UseFXAA = 1  # (the images below are smoothed; see the check)
setups = [("viewcenter", dict(CutawayMode="ViewCenter", CutawayRadius=0.2, CutawaySmoothness=0.3)),
          ("viewvector", dict(CutawayMode="ViewVector", FacingThreshold=0.5, CutawaySmoothness=0.2)),
          ("marker_faint", dict(CutawayMode="Marker", MarkerPosition=top, MarkerRadius=8, CutawayOpacity=0.3)),
          ("intersection", dict(CutawayMode="None", IntersectionMarking=1))]
for name, props in setups:
    for k, v in props.items():
        setattr(hd, k, v)
    imgs, routes = {}, {}
    for peel in (0, 1):
        hd.AlwaysDepthPeel = peel
        _, imgs[peel] = shot("route_%s_%d" % (name, peel))
        routes[peel] = route() if local else None
    diff = np.abs(imgs[0] - imgs[1])
    bad = float((diff.max(axis=2) > 40).mean())
    bad20 = float((diff.max(axis=2) > 20).mean())
    report("blended vs depth peeling, " + name, mean_abs_diff=diff.mean(), px_over_40=bad,
           px_over_20=bad20)
    if local:
        betest.check(routes[0] == 1 and routes[1] == 2,
                     "%s: routes %s (want 1 blended, 2 with AlwaysDepthPeel)" % (name, routes))
    # (FXAA on, as ParaView's default here: VTK runs it before the pass that draws the
    # blended fragments, which therefore runs it again itself; without that, fiber-colored
    # specks along the view-centre cut's rim, 0.16% of the pixels over 20, and a view-vector
    # mean difference of 0.41)
    betest.check(diff.mean() < 0.1 and bad20 < 2e-4,
                 "%s: blended route differs from depth peeling: mean %.3f, %.5f of pixels over 20"
                 % (name, diff.mean(), bad20))
    betest.check(imgs[0].std() > 3.0, "%s: blank image" % name)
    hd.AlwaysDepthPeel = 0
    hd.CutawayOpacity = 0.0
    hd.IntersectionMarking = 0
# something else translucent: depth peeling for the hull too
hd.CutawayMode = "ViewVector"
fd1 = GetDisplayProperties(b1, view)
fd1.Opacity = 0.5
_, img = shot("route_with_translucent_fibers")
if local:
    betest.check(route() == 2, "with translucent fibers in the view the hull must be depth-peeled (route %s)" % route())
fd1.Opacity = 1.0
_, img = shot("route_opaque_again")
if local:
    betest.check(route() == 1, "back to the blended route once nothing else is translucent (route %s)" % route())
# the hull's own Opacity below 1: depth peeling
hd.Opacity = 0.7
shot("route_hull_opacity")
if local:
    betest.check(route() == 2, "a hull with Opacity 0.7 must be depth-peeled (route %s)" % route())
hd.Opacity = 1.0
# a moved hull (Position), the camera moved with it: its untransformed box is off screen, the
# blended route must still run (the overlay actor is culled with the hull's placed bounds)
cam0 = (list(view.CameraPosition), list(view.CameraFocalPoint))
shift = [400.0, 0.0, 0.0]
hd.Position = shift
view.CameraPosition = [a + b for a, b in zip(cam0[0], shift)]
view.CameraFocalPoint = [a + b for a, b in zip(cam0[1], shift)]
moved = {}
for peel in (0, 1):
    hd.AlwaysDepthPeel = peel
    _, moved[peel] = shot("route_moved_%d" % peel)
    if local and peel == 0:
        betest.check(route() == 1, "moved hull: route %s, want 1" % route())
hd.AlwaysDepthPeel = 0
diff = np.abs(moved[0] - moved[1])
report("moved hull, blended vs depth peeling", mean_abs_diff=diff.mean(), hull=hullish(moved[0]).mean())
betest.check(diff.mean() < 0.1 and hullish(moved[0]).mean() > 0.05,
             "moved hull: blended differs from depth peeling (mean %.3f) or no hull (%.3f)"
             % (diff.mean(), hullish(moved[0]).mean()))
hd.Position = [0.0, 0.0, 0.0]
view.CameraPosition, view.CameraFocalPoint = cam0
hd.CutawayMode = "None"

# --- 6c. one hull draw for the hull and its silhouettes ------------------------------------
# An opaque hull that is whole in this process is drawn once, offscreen, and composited with
# its silhouettes (SilhouettePass 2); the image must be the one the separate depth pass gives
# (BE_SILHOUETTE_DEPTH_PASS=1, read by the rendering process each frame: builtin and pvbatch
# only). Partly transparent hulls (blended route) and hulls split across ranks keep the depth
# pass (SilhouettePass 1). Checked in a tiled screenshot too, and with the hull moved.


def silhouette_pass():
    hd.UpdatePropertyInformation()
    return hd.GetProperty("SilhouettePass").GetData()


def both_passes(name, resolution=None):
    imgs, passes = {}, {}
    try:
        for separate in ("0", "1"):
            os.environ["BE_SILHOUETTE_DEPTH_PASS"] = separate
            Render(view)
            path = os.path.join(betest.OUTPUT, "fiber_hull_pass_%s_%s_%s.png" % (name, separate, mode))
            SaveScreenshot(path, view, ImageResolution=resolution or [W, H])
            imgs[separate] = betest.read_png(path)[::-1]
            passes[separate] = silhouette_pass()
    finally:
        os.environ.pop("BE_SILHOUETTE_DEPTH_PASS", None)
    diff = np.abs(imgs["0"] - imgs["1"])
    dark = int((imgs["0"].max(axis=2) < 50).sum())
    report("one draw vs depth pass, " + name, mean_abs_diff=diff.mean(), max_diff=diff.max(),
           dark_px=dark, pass_one_draw=passes["0"], pass_depth=passes["1"])
    betest.check(imgs["0"].std() > 3.0, "%s: blank image" % name)
    betest.check(dark > 300, "%s: too few silhouette pixels (%d)" % (name, dark))
    return diff, passes


if local:
    for name, props in [("none", dict(CutawayMode="None")),
                        ("marker", dict(CutawayMode="Marker", MarkerPosition=top, MarkerRadius=8)),
                        ("plane", dict(CutawayMode="Plane", PlaneOrigin=center, PlaneNormal=[1, 0, 0]))]:
        for k, v in props.items():
            setattr(hd, k, v)
        diff, passes = both_passes(name)
        betest.check(passes == {"0": 2, "1": 1}, "%s: silhouette passes %s, want 2 then 1" % (name, passes))
        betest.check(diff.max() <= 1.0, "%s: one-draw image differs from the depth pass's (max %.0f)"
                     % (name, diff.max()))
    # tiled: a screenshot twice the view's size (4 tiles)
    hd.CutawayMode = "Marker"
    diff, passes = both_passes("marker_tiled", [2 * W, 2 * H])
    betest.check(diff.max() <= 1.0 and passes["0"] == 2,
                 "tiled: one-draw image differs (max %.0f) or pass %s" % (diff.max(), passes))
    # moved hull, camera moved along
    hd.Position = shift
    view.CameraPosition = [a + b for a, b in zip(cam0[0], shift)]
    view.CameraFocalPoint = [a + b for a, b in zip(cam0[1], shift)]
    diff, passes = both_passes("moved")
    betest.check(diff.max() <= 1.0 and passes["0"] == 2,
                 "moved hull: one-draw image differs (max %.0f) or pass %s" % (diff.max(), passes))
    hd.Position = [0.0, 0.0, 0.0]
    view.CameraPosition, view.CameraFocalPoint = cam0
    # where the offscreen image cannot stand in for the hull's draw, the depth pass, and the
    # same image: a translucent hull (Opacity 0.5, depth-peeled), dithered partial opacity
    # (the dither's holes are no silhouettes), ambient occlusion (VTK's SSAO pass draws the
    # opaque geometry into buffers of its own)
    for name, props, undo in [
            ("opacity", dict(CutawayMode="None", Opacity=0.5), dict(Opacity=1.0)),
            ("dithered", dict(CutawayMode="ViewCenter", CutawaySmoothness=0.3, DitheredTransparency=1),
             dict(DitheredTransparency=0, CutawaySmoothness=0.25))]:
        for k, v in props.items():
            setattr(hd, k, v)
        diff, passes = both_passes(name)
        betest.check(passes == {"0": 1, "1": 1} and diff.max() <= 1.0,
                     "%s: passes %s (want 1, 1), max difference %.0f" % (name, passes, diff.max()))
        for k, v in undo.items():
            setattr(hd, k, v)
    if hasattr(view, "UseAmbientOcclusion"):
        hd.CutawayMode = "Marker"
        view.UseAmbientOcclusion = 1
        diff, passes = both_passes("ssao")
        view.UseAmbientOcclusion = 0
        # (SSAO's own sampling differs a little between two renders: a few pixels by up to 6;
        # the offscreen draw inside SSAO's pass gave 12k pixels off by up to 164)
        over = float((diff.max(axis=2) > 20).mean())
        betest.check(passes == {"0": 1, "1": 1} and diff.mean() < 0.05 and over < 0.001,
                     "ambient occlusion: passes %s (want 1, 1), mean difference %.3f, %.4f over 20"
                     % (passes, diff.mean(), over))
    # partly transparent (blended route): the depth pass
    hd.CutawayMode = "ViewCenter"
    Render(view)
    betest.check(silhouette_pass() == 1, "view centre (blended): silhouette pass %s, want 1" % silhouette_pass())
    hd.CutawayMode = "Marker"
    hd.SilhouetteWidth = 0
    Render(view)
    betest.check(silhouette_pass() == 0, "no silhouettes: pass %s, want 0" % silhouette_pass())
    hd.SilhouetteWidth = 1.5
hd.CutawayMode = "None"

# --- 9. depth against streamtubes: bundle 0 as Streamtubes shows only through the marker cut ---
# (pixel checks only, no baseline: the Streamtubes representation has its own tests)
fd0 = GetDisplayProperties(b0, view)
fd0.SetRepresentationType("Streamtubes")
fd0.TubeRadius = 0.4
hd.CutawayMode = "Marker"
hd.MarkerPosition = top
hd.MarkerRadius = 8
_, img = shot("streamtubes_marker")
inner = disc(mx, my, 12) & foot
core = disc(cx, cy + 25, 12) & foot & ~green(img)  # below the cut, on the hull's side
report("streamtubes", red_inside_cut=red(img)[inner].mean(), red_elsewhere=red(img)[core].mean())
betest.check(red(img)[inner].mean() > 0.15, "no streamtubes inside the marker's cut")
betest.check(red(img)[core].mean() < 0.01, "streamtubes inside the hull show outside the cut")
fd0.SetRepresentationType("Surface")

# --- 8. translucent hulls: the same image as ParaView's own Surface (depth peeling) ----------
# Two translucent hulls (bundle 0's and bundle 1's) around their fibers, no cutaway, no
# silhouettes: the Fiber Hull's Phong shading and ordering must match the stock Surface
# representation, which ParaView orders with depth peeling.
hd.CutawayMode = "None"
hd.SilhouetteWidth = 0
hull1 = FiberHull(Input=b1)
h1 = Show(hull1, view)
h1.ColorArrayName = ["POINTS", ""]
h1.AmbientColor = h1.DiffuseColor = [0.9, 0.75, 0.4]
h1.SetRepresentationType("Fiber Hull")
h1.SilhouetteWidth = 0
for d in (hd, h1):
    d.Opacity = 0.45
images = {}
for rep in ("Surface", "Fiber Hull"):
    for d in (hd, h1):
        d.SetRepresentationType(rep)
    path, images[rep] = shot("translucent_" + rep.replace(" ", "").lower())
diff = np.abs(images["Surface"] - images["Fiber Hull"])
report("translucent", mean_abs_diff_vs_surface=diff.mean(), px_over_20=(diff.max(axis=2) > 20).mean(),
       red_visible=red(images["Fiber Hull"]).mean())
betest.check(diff.mean() < 1.0 and (diff.max(axis=2) > 20).mean() < 0.005,
             "translucent Fiber Hull differs from Surface: mean %.3f" % diff.mean())
betest.check(red(images["Fiber Hull"]).mean() > 0.005, "no fibers seen through the translucent hull")
betest.compare_image(path, "fiber_hull_translucent", tolerance=3.0, max_bad_fraction=0.02)

# --- 7. moving a cutaway re-executes no filter, rebuilds no shader or buffer -----------------
for d in (hd, h1):
    d.Opacity = 1.0
Hide(hull1, view)
hd.SetRepresentationType("Fiber Hull")
hd.SilhouetteWidth = 1.5


def builds():
    hd.UpdatePropertyInformation()
    return hd.GetProperty("ShaderBuilds").GetData(), hd.GetProperty("BufferBuilds").GetData()


# moving a cutaway rebuilds no shader and no buffer (the counters are read from the local
# rendering process: builtin and pvbatch; the client of a server renders nothing)
hd.CutawayMode = "Marker"
shot("builds_before")
before = builds()
for k in range(3):
    hd.MarkerPosition = [center[0] - 10 + 10 * k, center[1], bounds[5]]
    hd.MarkerRadius = 5 + k
    shot("builds%d" % k)
hd.CutawayMode = "Plane"
hd.PlaneOrigin = [center[0] + 3, center[1], center[2]]
hd.PlaneNormal = [1, 0.2, 0]
shot("builds_plane")
after = builds()
print("shader generations, buffer builds before %s, after moving marker and plane %s" % (before, after), flush=True)
if not remote:
    betest.check(before[0] > 0 and before[1] > 0, "the build counters do not count: %s" % (before,))
    betest.check(after == before, "moving a cutaway rebuilt shaders or buffers: %s -> %s" % (before, after))

if mode == "builtin":
    executions = []
    observed = [(p.GetClientSideObject(), p.GetClientSideObject().AddObserver(
        "EndEvent", lambda *a: executions.append(1))) for p in (ph, b0, b1, hull, marked, hull1)]
    hd.CutawayMode = "Marker"
    images = []
    for k in range(5):
        hd.MarkerPosition = [center[0] - 20 + 10 * k, center[1], bounds[5]]
        hd.MarkerRadius = 6 + k
        images.append(shot("move%d" % k)[1])
    hd.CutawayMode = "Plane"
    hd.PlaneOrigin = [center[0] + 5, center[1], center[2]]
    hd.SilhouetteColor = [0.3, 0, 0]
    shot("move_plane")
    # Holding the filters' VTK objects to the end kept the session alive into static
    # destruction, where the IO library's adopted-array map is already gone: pvpython crashed
    # at exit (see the report). Let go of them here.
    for obj, tag in observed:
        obj.RemoveObserver(tag)
    del observed, obj
    changed = sum(float(np.abs(images[k] - images[k - 1]).mean()) > 0.05 for k in range(1, 5))
    print("moving the marker 5 times: %d filter executions, %d of 4 images changed" % (len(executions), changed), flush=True)
    betest.check(len(executions) == 0, "moving a cutaway re-executed %d filters" % len(executions))
    betest.check(changed == 4, "moving the marker did not change the image every time")

# --- 10. folds: the view cuts spare only the far wall (FarWallOnly) ---------------------------
# Two spheres one behind the other along the view direction, one surface: a fold in its
# simplest form. Colored by elevation along the view (near sphere blue, far one red). At the
# view centre the outer wall of both is cut; the near sphere's inner wall lies in front of the
# far wall: with FarWallOnly (default) it is cut too and the far sphere's inner wall shows
# (red); with FarWallOnly off the near sphere's inner wall stays (blue). For the view-centre
# cut, hard-edged (opaque route, one hull draw) and soft (blended route), and the view-vector
# cut.
fold_view = betest.plain_view([1, 1, 1], [W, H])
spheres = AppendGeometry(Input=[Sphere(Center=[0, 0, 0], Radius=1.0, ThetaResolution=48, PhiResolution=48),
                                Sphere(Center=[0, 4, 0], Radius=1.6, ThetaResolution=48, PhiResolution=48)])
fold = Elevation(Input=spheres, LowPoint=[0, -1, 0], HighPoint=[0, 5.6, 0])


def two_color_hull(src, array, rgb0, rgb1, width):
    """src as a Fiber Hull in fold_view, colored by point array from rgb0 (0) to rgb1 (1)."""
    d = Show(src, fold_view)
    d.SetRepresentationType("Fiber Hull")
    ColorBy(d, ("POINTS", array))
    lut = GetColorTransferFunction(array)
    lut.ColorSpace = "RGB"
    lut.RGBPoints = [0.0] + list(rgb0) + [1.0] + list(rgb1)
    d.SilhouetteWidth = width
    return d


sd = two_color_hull(fold, "Elevation", (0, 0, 1), (1, 0, 0), 1.5)
fold_view.CameraPosition = [0, -12, 0]
fold_view.CameraFocalPoint = [0, 4, 0]
fold_view.CameraViewUp = [0, 0, 1]
fold_view.CameraViewAngle = 30


def fold_centre(name, scale=1, **props):
    for k, v in props.items():
        setattr(sd, k, v)
    Render(fold_view)
    path = os.path.join(betest.OUTPUT, "fiber_hull_fold_%s_%s.png" % (name, mode))
    SaveScreenshot(path, fold_view, ImageResolution=[scale * W, scale * H])
    img = betest.read_png(path)[::-1].astype(float)
    cy, cx = scale * H // 2, scale * W // 2
    patch = img[cy - 3:cy + 4, cx - 3:cx + 4].reshape(-1, img.shape[2])[:, :3].mean(axis=0)
    return patch, img


# (also in a screenshot twice the view's size, rendered in 4 tiles; with a faint cut, whose
# CutawayOpacity the folds do not take; and depth-peeled)
hard = dict(CutawayMode="ViewCenter", CutawayRadius=0.1, CutawaySmoothness=0.0)
soft = dict(CutawayMode="ViewCenter", CutawayRadius=0.1, CutawaySmoothness=0.3)
for name, props, want, scale in [
        ("viewcenter_hard", hard, (0, 2), 1),
        ("viewcenter_hard_tiled", hard, (0, 2), 2),
        ("viewcenter_soft", soft, (1, 1), 1),
        ("viewcenter_faint", dict(hard, CutawayOpacity=0.3), (1, 1), 1),
        ("viewcenter_peeled", dict(soft, AlwaysDepthPeel=1), (2, 1), 1),
        ("viewvector", dict(CutawayMode="ViewVector", FacingThreshold=0.6, CutawaySmoothness=0.2), (1, 1), 1)]:
    far, img_far = fold_centre(name + "_far", scale, FarWallOnly=1, **props)
    if local:  # (route, silhouette pass) of the rendering process
        sd.UpdatePropertyInformation()
        got = (sd.GetProperty("TranslucencyRoute").GetData(), sd.GetProperty("SilhouettePass").GetData())
        betest.check(got == want, "fold, %s: route and silhouette pass %s, want %s" % (name, got, want))
    near, _ = fold_centre(name + "_near", scale, FarWallOnly=0, **props)
    sd.CutawayOpacity = 0.0
    sd.AlwaysDepthPeel = 0
    report("fold, " + name, far_r=far[0], far_b=far[2], near_r=near[0], near_b=near[2])
    betest.check(far[0] > far[2] + 30, "%s: FarWallOnly should show the far sphere's wall (red) at the "
                 "centre, got %s" % (name, far.round()))
    betest.check(near[2] > near[0] + 30, "%s: FarWallOnly off should show the near sphere's inner wall "
                 "(blue) at the centre, got %s" % (name, near.round()))
    betest.check(img_far.std() > 3.0, "%s: blank image" % name)
# a pick through the cut hits what shows there: with FarWallOnly the far sphere's far wall
# (y 5.6), without it the near sphere's inner wall (y 1); before selection renders drew the
# far wall too, both picks hit the near sphere's inner wall
for k, v in hard.items():
    setattr(sd, k, v)
for far_only, lo, hi in ((1, 5.0, 6.0), (0, 0.5, 1.5)):
    sd.FarWallOnly = far_only
    Render(fold_view)
    SelectSurfaceCells(Rectangle=[W // 2 - 1, H // 2 - 1, W // 2 + 1, H // 2 + 1], View=fold_view)
    picked = ExtractSelection(Input=fold)
    got = betest.fetch(picked)
    ys = [0.5 * (got.GetCell(i).GetBounds()[2] + got.GetCell(i).GetBounds()[3])
          for i in range(got.GetNumberOfCells())]
    report("fold, pick through the cut, FarWallOnly %d" % far_only, cells=len(ys),
           y=float(np.mean(ys)) if ys else float("nan"))
    betest.check(ys and all(lo < y < hi for y in ys),
                 "FarWallOnly %d: the pick at the cut's centre hit cells at y %s, want %g..%g"
                 % (far_only, [round(y, 2) for y in ys], lo, hi))
    Delete(picked)
    ClearSelection(fold)
sd.FarWallOnly = 1
Hide(fold, fold_view)

# a close-up: the camera inside the data's bounds (a speck behind it), so ParaView puts the
# near plane at a thousandth of the far one, where window depth is nearly flat far away; a
# small sphere (blue) inside the big one, its far side 0.04 in front of the big one's far
# wall (red). With FarWallOnly the far wall shows at the centre. (Folds were cut where they
# lay over 1e-5 in window depth in front of the far wall: here 4e-6, so the small sphere's
# inner wall stayed. The far wall's own fragments match the far depth exactly, measured on
# the phantom hull and these spheres, so the margin is 1e-6.)
def tagged(src, tag):
    return Calculator(Input=src, ResultArrayName="Tag", Function="%d" % tag)


close = AppendGeometry(Input=[tagged(Sphere(Center=[0, 4, 0], Radius=1.6, ThetaResolution=64, PhiResolution=64), 0),
                              tagged(Sphere(Center=[0, 5.26, 0], Radius=0.3, ThetaResolution=32, PhiResolution=32), 1),
                              tagged(Sphere(Center=[0, -40, 0], Radius=0.2), 0)])
cd_ = two_color_hull(close, "Tag", (1, 0, 0), (0, 0, 1), 0)
for k, v in hard.items():
    setattr(cd_, k, v)
for far_only in (1, 0):
    cd_.FarWallOnly = far_only
    Render(fold_view)
    path = os.path.join(betest.OUTPUT, "fiber_hull_fold_closeup_%d_%s.png" % (far_only, mode))
    SaveScreenshot(path, fold_view, ImageResolution=[W, H])
    img = betest.read_png(path)[::-1].astype(float)
    c = img[H // 2 - 2:H // 2 + 3, W // 2 - 2:W // 2 + 3].reshape(-1, img.shape[2])[:, :3].mean(axis=0)
    rng = fold_view.GetActiveCamera().GetClippingRange()
    report("fold close-up, FarWallOnly %d" % far_only, near=rng[0], far=rng[1], r=c[0], b=c[2])
    if far_only:
        betest.check(c[0] > c[2] + 30, "close-up: FarWallOnly should show the far wall (red) at the centre, got %s"
                     % c.round())
    else:
        betest.check(c[2] > c[0] + 30, "close-up: FarWallOnly off should show the small sphere's inner wall "
                     "(blue), got %s" % c.round())
Delete(fold_view)
del fold_view

# --- 11. other surfaces, placed hulls ----------------------------------------------------------
other_view = betest.plain_view([1, 1, 1], [W, H])


def other_shot(name):
    Render(other_view)
    path = os.path.join(betest.OUTPUT, "fiber_hull_other_%s_%s.png" % (name, mode))
    SaveScreenshot(path, other_view, ImageResolution=[W, H])
    return betest.read_png(path)[::-1].astype(float)


# The view-vector cut follows the surface's point normals (the paper: vertex normal . view
# vector), so on a sphere it opens a disc whose rim is a circle in the image; without point
# normals each facet decides by its own normal and the rim steps from facet to facet. (The
# cut took the facet normal in both cases before: VTK names its normal normalVCVSOutput.)
globe = Sphere(Radius=10, ThetaResolution=48, PhiResolution=48)
bare = PassArrays(Input=globe, PointDataArrays=[], CellDataArrays=[])
core = Sphere(Radius=9.4, ThetaResolution=96, PhiResolution=96)
cdp = Show(core, other_view)
cdp.ColorArrayName = ["POINTS", ""]
cdp.AmbientColor = cdp.DiffuseColor = [0.9, 0.05, 0.05]
cdp.Ambient, cdp.Diffuse = 0.7, 0.3
dist, threshold = 60.0, 0.8
other_view.CameraPosition = [0, -dist, 0]
other_view.CameraFocalPoint = [0, 0, 0]
other_view.CameraViewUp = [0, 0, 1]
other_view.CameraViewAngle = 30
# the rim in the image: the point of the sphere where |n.v| falls to the threshold
th = np.linspace(0, math.pi / 2, 20001)
pts = np.stack([10 * np.sin(th), -10 * np.cos(th)], 1)
to_eye = np.array([0, -dist]) - pts
to_eye /= np.linalg.norm(to_eye, axis=1)[:, None]
i = int(np.nonzero(np.abs((pts / 10 * to_eye).sum(1)) < threshold)[0][0])
ideal = pts[i, 0] / ((dist + pts[i, 1]) * math.tan(math.radians(15))) * H / 2
rims = {}
for name, src in (("normals", globe), ("facets", bare)):
    gd = Show(src, other_view)
    gd.SetRepresentationType("Fiber Hull")
    gd.ColorArrayName = ["POINTS", ""]
    gd.AmbientColor = gd.DiffuseColor = list(HULL)
    gd.SilhouetteWidth = 0
    gd.CutawayMode, gd.FacingThreshold, gd.CutawaySmoothness = "ViewVector", threshold, 0.0
    yy, xx = np.nonzero(red(other_shot("viewvector_sphere_" + name)))
    Hide(src, other_view)
    ang = np.arctan2(yy - H / 2, xx - W / 2)
    rad = np.hypot(yy - H / 2, xx - W / 2)
    edges = np.linspace(-math.pi, math.pi, 181)
    rims[name] = np.array([rad[(ang >= a) & (ang < b)].max() if ((ang >= a) & (ang < b)).any() else 0.0
                           for a, b in zip(edges[:-1], edges[1:])])
    report("view vector on a sphere, " + name, rim_mean=rims[name].mean(), rim_std=rims[name].std(), ideal=ideal)
betest.check(abs(rims["normals"].mean() - ideal) < 2.0 and rims["normals"].std() < 1.5,
             "view vector with point normals: rim radius %.1f +- %.2f px, want the circle %.1f"
             % (rims["normals"].mean(), rims["normals"].std(), ideal))
betest.check(rims["facets"].std() > 2 * rims["normals"].std(),
             "view vector without point normals: the rim should step with the facets (%.2f px against %.2f)"
             % (rims["facets"].std(), rims["normals"].std()))
Hide(core, other_view)

# The silhouette threshold down to its domain's minimum marks contours and jumps, not smooth
# surfaces: the edge test also asks for a jump beyond the surface's own slope (read on the
# opposite side). Judged by the slope alone, a sphere at 0.0001 turned all black (91060 of
# 92k pixels at 400 px), as every surface steeper than the threshold per pixel.
sil = {}
gd = Show(globe, other_view)
gd.SetRepresentationType("Fiber Hull")
gd.ColorArrayName = ["POINTS", ""]
gd.AmbientColor = gd.DiffuseColor = list(HULL)
gd.SilhouetteWidth = 1.5
gd.CutawayMode = "None"
for t in (0.02, 0.0001):
    gd.SilhouetteDepthThreshold = t
    img = other_shot("sphere_threshold_%g" % t)
    sil[t] = int((img[..., :3].max(axis=2) < 50).sum())
report("sphere silhouettes, dark pixels", threshold_0_02=sil[0.02], threshold_0_0001=sil[0.0001],
       centre=img[H // 2, W // 2, 2])
betest.check(sil[0.02] > 100 and sil[0.0001] < 3 * sil[0.02] + 200 and img[H // 2, W // 2, 2] > 100,
             "sphere at SilhouetteDepthThreshold 0.0001: %d dark pixels against %d at 0.02 (centre %s)"
             % (sil[0.0001], sil[0.02], img[H // 2, W // 2, :3]))
Hide(globe, other_view)

# The plane's outline keeps its width on a hull the display scales (Scale 10, the camera ten
# times farther: the same picture); its cap came from the unscaled bounds (370 yellow pixels
# against 1489 at Scale 1 in a 600 px view).
pd_ = Show(marked, other_view)
pd_.SetRepresentationType("Fiber Hull")
pd_.ColorArrayName = ["POINTS", ""]
pd_.AmbientColor = pd_.DiffuseColor = list(HULL)
pd_.CutawayMode = "Plane"
pd_.PlaneNormal = [1, -0.6, 0.3]
outline = {}
for k in (1.0, 10.0):
    pd_.Scale = [k, k, k]
    pd_.PlaneOrigin = [k * x for x in center]
    other_view.CameraFocalPoint = [k * x for x in center]
    other_view.CameraPosition = [k * (center[0] + 15), k * (center[1] - 110), k * (center[2] + 80)]
    img = other_shot("plane_scale%g" % k)
    outline[k] = int(((img[..., 0] > 200) & (img[..., 1] > 200) & (img[..., 2] < 80)).sum())
report("plane outline, yellow pixels", scale_1=outline[1.0], scale_10=outline[10.0])
betest.check(outline[1.0] > 100 and abs(outline[10.0] - outline[1.0]) < 0.1 * outline[1.0],
             "plane outline on a hull scaled 10x: %d yellow pixels against %d unscaled"
             % (outline[10.0], outline[1.0]))
Hide(marked, other_view)

# The overlap's outline band stays at the outline where the surface turns away: a sphere whose
# Overlap is x + 0.2 (the outline a circle at x = -0.2). Without a cap on the band, fwidth
# grew along the contour and put outline-colored specks there, far from the outline.
ov = Calculator(Input=Sphere(Radius=1, ThetaResolution=64, PhiResolution=64), ResultArrayName="Overlap",
                Function="coordsX+0.2")
od = Show(ov, other_view)
od.SetRepresentationType("Fiber Hull")
od.ColorArrayName = ["POINTS", ""]
od.AmbientColor = od.DiffuseColor = list(HULL)
od.IntersectionMarking = 1
other_view.CameraPosition = [0.6, -4, 2]
other_view.CameraFocalPoint = [0, 0, 0]
other_view.CameraViewUp = [0, 0, 1]
img = other_shot("overlap_limb")
band = (np.abs(img[..., 0] - 140) < 25) & (np.abs(img[..., 1] - 204) < 25) & (img[..., 2] > 230)
cols = np.nonzero(band[H // 2 - 20:H // 2 + 20].any(axis=0))[0]
betest.check(cols.size > 0, "overlap on a sphere: no outline")
if cols.size:
    # (left of it the overlap is translucent, its silhouette dropped: nothing dark or blue
    # there; with the old band 45 such pixels, light-blue dots ringed by silhouettes)
    line = float(np.median(cols))
    speck = (img[..., 2] - img[..., 0] > 50) | (img[..., :3].max(axis=2) < 100)
    stray = int(speck[:, :max(0, int(line) - 25)].sum())
    report("overlap outline on a sphere", outline_column=line, stray_pixels=stray)
    betest.check(stray <= 3, "overlap outline: %d blue or dark pixels more than 25 px left of the "
                 "outline (column %.0f): specks along the contour" % (stray, line))
Hide(ov, other_view)
# Which wall is the outer one comes from the surface, not from an assumption: a closed
# surface wound inward (ReverseSense: cells and normals), and the outward sphere mirrored by
# the display (Scale -1 in x: its outer wall then shows as back faces), are opened by the view
# cuts as the outward sphere is. (Both cuts acted on front faces only: on these they opened
# nothing, the red core did not show.) An open surface counts as outward: the hemisphere
# facing the camera.
Show(core, other_view)
other_view.CameraPosition = [0, -dist, 0]
other_view.CameraFocalPoint = [0, 0, 0]
other_view.CameraViewUp = [0, 0, 1]
inward = ReverseSense(Input=globe, ReverseCells=1, ReverseNormals=1)
half = Clip(Input=globe, ClipType="Plane", Crinkleclip=0)
half.ClipType.Origin = [0, 0, 0]
half.ClipType.Normal = [0, 1, 0]
half = ExtractSurface(Input=half)
centre = disc(W // 2, H // 2, 0.15 * H)
for name, src, scale in (("inward", inward, [1, 1, 1]), ("mirrored", globe, [-1, 1, 1]),
                         ("hemisphere", half, [1, 1, 1])):
    for cut in ("ViewCenter", "ViewVector"):
        if mode == "mpi" and name == "mirrored" and cut == "ViewVector":
            # (partly transparent: with 2 ranks ParaView's ordered compositing sorts the ranks
            # by their data's bounds, without the display's Scale: mirrored, half the image
            # comes in the wrong order. Its own Surface at Opacity 0.5 shows the same.)
            continue
        wd = Show(src, other_view)
        wd.SetRepresentationType("Fiber Hull")
        wd.ColorArrayName = ["POINTS", ""]
        wd.AmbientColor = wd.DiffuseColor = list(HULL)
        wd.Scale = scale
        wd.CutawayMode, wd.CutawayRadius, wd.CutawaySmoothness, wd.FacingThreshold = cut, 0.2, 0.0, 0.8
        img = other_shot("%s_%s" % (name, cut.lower()))
        Hide(src, other_view)
        wd.Scale = [1, 1, 1]
        report("%s sphere, %s" % (name, cut), red_centre=red(img)[centre].mean())
        betest.check(red(img)[centre].mean() > 0.9, "%s sphere, %s: the cut should open the outer wall "
                     "(red core at the centre), got %.2f red" % (name, cut, red(img)[centre].mean()))
Hide(core, other_view)

# An unstructured grid (a hull thresholded, or read from a .vtu) is a Fiber Hull too: its
# outer surface, cut like the surface's (the type was offered for surfaces only).
grid = Tetrahedralize(Input=globe)
grid.UpdatePipeline()
betest.check(grid.GetDataInformation().GetDataSetTypeAsString() == "vtkUnstructuredGrid",
             "Tetrahedralize did not give an unstructured grid")
Show(core, other_view)
gd = Show(grid, other_view)
gd.SetRepresentationType("Fiber Hull")
betest.check(gd.GetProperty("Representation").GetData() == "Fiber Hull",
             "an unstructured grid cannot be shown as Fiber Hull")
gd.ColorArrayName = ["POINTS", ""]
gd.AmbientColor = gd.DiffuseColor = list(HULL)
gd.CutawayMode, gd.CutawayRadius, gd.CutawaySmoothness = "ViewCenter", 0.2, 0.0
other_view.CameraPosition = [0, -dist, 0]
other_view.CameraFocalPoint = [0, 0, 0]
other_view.CameraViewUp = [0, 0, 1]
img = other_shot("grid_viewcenter")
inside, outside = disc(W // 2, H // 2, 0.15 * H), ~disc(W // 2, H // 2, 0.24 * H) & disc(W // 2, H // 2, 0.29 * H)
report("unstructured grid, view centre", red_in=red(img)[inside].mean(), hull_out=hullish(img)[outside].mean())
betest.check(red(img)[inside].mean() > 0.9 and hullish(img)[outside].mean() > 0.9,
             "unstructured grid as Fiber Hull: the cut should show the red core inside the circle "
             "and the hull around it")
Delete(other_view)
del other_view

# Views first, then the pipeline, so nothing outlives the session (an IO-library array that
# lived into static destruction crashed pvpython at exit).
for v in list(GetViews()):
    Delete(v)
for p in list(GetSources().values()):
    Delete(p)
betest.finish()
