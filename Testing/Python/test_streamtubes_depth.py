"""Depth of the "Streamtubes" surface, read back from the depth buffer (pvpython, builtin).

1. A straight tube of radius R seen side-on in parallel projection: the depth at each pixel
   against the round profile sqrt(R^2 - y^2) in front of the axis. DepthMode "Exact" (the
   ray-cast hit's depth per fragment) within 0.01 R; "Folded Strip" within 0.085 R (its
   5-column profile fits within 0.074 R) at 50 px per radius, and within 0.22 R at 3 px per
   radius (3 columns below 4 px: 0.207 R). "Automatic" (the default) gives exactly the exact
   buffer at 50 px per radius and the folded one at 3 px.
2. A tube tilted 50 degrees towards the eye, in perspective, crossed by a second tube, with
   their caps in view: every drawn pixel's point (its ray at the depth read back) against the
   true surface (two capsules). Exact within 0.01 R; folded within 0.3 R, 0.06 R on average.
3. Both modes draw the same pixels, and DepthMode re-executes nothing.
"""
import builtins
import math

import betest
from paraview.simple import *
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkRenderingCore import vtkWindowToImageFilter

import numpy as np

betest.load_plugin(globals())
R = 1.0
W, H = 400, 300

def polyline(p, q, n):
    pts = []
    for i in range(n):
        t = i / (n - 1.0)
        pts += [p[k] + t * (q[k] - p[k]) for k in range(3)]
    return PolyLineSource(Points=pts)


def depth_buffer(view):
    """Depth buffer of the last render as eye distance along the view direction (NaN where
    nothing was drawn)."""
    Render(view)
    rw = view.GetRenderWindow()
    f = vtkWindowToImageFilter()
    f.SetInput(rw)
    f.SetInputBufferTypeToZBuffer()
    f.ReadFrontBufferOff()
    f.ShouldRerenderOff()
    f.Update()
    img = f.GetOutput()
    nx, ny, _ = img.GetDimensions()
    zb = vtk_to_numpy(img.GetPointData().GetScalars()).reshape(ny, nx).astype(np.float64)
    cam = view.GetActiveCamera()
    n, fa = cam.GetClippingRange()
    if cam.GetParallelProjection():
        ze = n + zb * (fa - n)
    else:
        ndc = 2.0 * zb - 1.0
        ze = 2.0 * fa * n / ((fa + n) - ndc * (fa - n))
    ze[zb >= 1.0] = np.nan
    return ze


def make_view():
    return betest.plain_view([0.2, 0.2, 0.25], [W, H])


# --- 1. side-on, parallel: against the analytic profile --------------------------------------
view = make_view()
tube = polyline((-6.0, 0.0, 0.0), (6.0, 0.0, 0.0), 13)
d = Show(tube, view)
d.SetRepresentationType("Streamtubes")
d.ColorArrayName = [None, ""]
d.TubeRadius = R
betest.check(d.DepthMode == "Automatic", "DepthMode default %s" % d.DepthMode)
MODES = {0: "Folded Strip", 1: "Exact"}
view.CameraPosition = [0.0, 0.0, 20.0]
view.CameraFocalPoint = [0.0, 0.0, 0.0]
view.CameraViewUp = [0.0, 1.0, 0.0]
view.CameraParallelProjection = 1
view.CameraParallelScale = 3.0  # half the view height: 3 mm -> 50 px per mm
Render(view)
view.CameraPosition = [0.0, 0.0, 20.0]  # (ParaView may reset the camera on the first render)
view.CameraFocalPoint = [0.0, 0.0, 0.0]
view.CameraParallelScale = 3.0

rep = d.GetClientSideObject().GetActiveRepresentation()
gtime = rep.GetRenderedDataObject(0).GetMTime()
stime = tube.GetDataInformation().DataInformation.GetMTime()


def profile_errors(ze, scale):
    # pixel rows -> world y (pixel centres), the middle third of the tube's length
    ys = (np.arange(H) + 0.5 - H / 2.0) * (2.0 * scale / H)
    half = int(2.0 * H / (2.0 * scale))  # x in [-2, 2] mm: the middle third of the tube
    cols = slice(W // 2 - half, W // 2 + half)
    height = 20.0 - ze[:, cols]  # world z of the surface
    inside = np.abs(ys) < 0.98 * R
    truth = np.sqrt(np.maximum(R * R - ys ** 2, 0.0))[:, None]
    err = (height - truth)[inside]
    drawn = np.isfinite(height[inside]).mean()
    return err[np.isfinite(err)], drawn


# 50 px per radius: the 5-column fold (0.074 R); 3 px: tubes under 4 px in radius get 3
# columns (0.207 R). "Automatic" must give the exact buffer at 50 px and the folded one at 3.
for scale, folded_limit, folded_mean, min_pixels in ((3.0, 0.085, 0.05, 1000), (50.0, 0.22, 0.15, 50)):
    view.CameraParallelScale = scale
    buffers = {}
    for mode in (0, 1):
        d.DepthMode = MODES[mode]
        ze = depth_buffer(view)
        buffers[mode] = ze
        err, drawn = profile_errors(ze, scale)
        worst, mean = float(np.abs(err).max()), float(np.abs(err).mean())
        limit = 0.01 if mode else folded_limit
        print("side-on, %.0f px per R, %s: %d pixels, |depth - round profile| max %.4f R, "
              "mean %.4f R (limit %.3f R), covered %.3f" % (H / (2.0 * scale), MODES[mode], err.size,
                                                            worst, mean, limit, drawn), flush=True)
        betest.check(err.size >= min_pixels and drawn > 0.999,
                     "side-on: tube not drawn (%d pixels, %.3f)" % (err.size, drawn))
        betest.check(worst <= limit * R, "side-on, %s: depth off the round profile by "
                     "%.4f R (limit %.3f R)" % (MODES[mode], worst, limit))
        if not mode:
            betest.check(mean <= folded_mean * R, "side-on folded: mean error %.4f R" % mean)
    d.DepthMode = "Automatic"
    auto = depth_buffer(view)
    want = 1 if H / (2.0 * scale) > 4.0 else 0
    same = {m: float(np.nanmax(np.abs(auto - buffers[m]))) for m in (0, 1)}
    print("side-on, %.0f px per R, Automatic: max |difference| from Folded Strip %.2e, from Exact "
          "%.2e (expected: %s)" % (H / (2.0 * scale), same[0], same[1], MODES[want]), flush=True)
    betest.check(same[want] < 1e-6 and same[1 - want] > 1e-3,
                 "Automatic at %.0f px per radius did not take %s" % (H / (2.0 * scale), MODES[want]))
betest.check(rep.GetRenderedDataObject(0).GetMTime() == gtime and
             tube.GetDataInformation().DataInformation.GetMTime() == stime,
             "DepthMode re-executed the pipeline")
Hide(tube, view)
Delete(tube)
Delete(view)

# --- 2. tilted 50 degrees, perspective, crossed by a second tube ------------------------------
# Here depth differences at one pixel mean little near a silhouette (a grazing ray's depth
# changes fast across the rim), so each drawn pixel's 3D point (its ray at the depth read
# back) is measured against the surface itself: the distance to the union of the two capsules
# (radius R around each fiber's segment: the tube with its round caps).
view = make_view()
tilt = math.radians(50.0)
dx, dz = 6.0 * math.cos(tilt), 6.0 * math.sin(tilt)
fibers = [((-dx, 0.0, -dz), (dx, 0.0, dz), 25), ((0.3, -5.0, -0.4), (0.3, 5.0, 0.6), 21)]
tubes = AppendGeometry(Input=[polyline(*f) for f in fibers])
d = Show(tubes, view)
d.SetRepresentationType("Streamtubes")
d.ColorArrayName = [None, ""]
d.TubeRadius = R
EYE, ANGLE = np.array([0.0, -2.0, 16.0]), 40.0


def set_camera():
    view.CameraPosition = list(EYE)
    view.CameraFocalPoint = [0.0, 0.0, 0.0]
    view.CameraViewUp = [0.0, 1.0, 0.0]
    view.CameraViewAngle = ANGLE


set_camera()
Render(view)
set_camera()


def surface_distance(ze):
    """|distance to the capsules' surface| of each pixel's point at eye distance ze."""
    vd = -EYE / np.linalg.norm(EYE)
    right = np.cross(vd, [0.0, 1.0, 0.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, vd)
    t = math.tan(math.radians(ANGLE) / 2.0)
    ys = ((np.arange(H) + 0.5) / H * 2.0 - 1.0) * t
    xs = ((np.arange(W) + 0.5) / W * 2.0 - 1.0) * t * W / H
    X, Y = np.meshgrid(xs, ys)
    rays = vd + X[..., None] * right + Y[..., None] * up  # unit length along vd
    pts = EYE + rays * ze[..., None]
    best = np.full(ze.shape, np.inf)
    for p, q, _ in fibers:
        p, q = np.array(p), np.array(q)
        ax = q - p
        tt = np.clip(((pts - p) @ ax) / (ax @ ax), 0.0, 1.0)
        dist = np.linalg.norm(pts - (p + tt[..., None] * ax), axis=2)
        best = np.minimum(best, np.abs(dist - R))
    return best


for mode, limit, mean_limit in ((1, 0.01, 0.005), (0, 0.3, 0.06)):
    d.DepthMode = MODES[mode]
    ze = depth_buffer(view)
    drawn = np.isfinite(ze)
    g = surface_distance(ze)[drawn]
    print("tilted, %s: %d pixels, distance of the depth's point from the surface: "
          "max %.4f R, 99th percentile %.4f R, mean %.4f R (limits %.2f, mean %.3f)"
          % (MODES[mode], drawn.sum(), g.max(), np.percentile(g, 99), g.mean(), limit, mean_limit), flush=True)
    betest.check(drawn.sum() > 5000, "tilted: too few pixels (%d)" % drawn.sum())
    betest.check(g.max() <= limit * R and g.mean() <= mean_limit * R,
                 "tilted, %s: the depth's points lie up to %.4f R (mean %.4f R) off the "
                 "surface" % (MODES[mode], g.max(), g.mean()))
    if mode:
        exact_drawn = drawn
    else:
        only = int((exact_drawn ^ drawn).sum())
        betest.check(only <= 0.002 * drawn.sum(), "tilted: modes disagree on %d pixels" % only)
betest.finish()
