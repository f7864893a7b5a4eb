"""The demo's state file reopens the same pipeline: LoadState in a fresh pvpython, every
BundleExplorer filter of the demo is there and executes, the view renders the plane
exploration (both hulls, streamtubes in the direction coding) as the demo left it.

Usage: pvpython test_demo_state.py DEMO_OUTDIR   (after scripts/demo.py DEMO_OUTDIR PLUGIN)
"""
import os
import sys

import numpy as np

import betest
from paraview.simple import *

betest.load_plugin(globals())
out = sys.argv[1]
state = os.path.join(out, "bundleexplorer.pvsm")
betest.check(os.path.exists(state), "no state file %s" % state)
LoadState(state)
names = set(k[0] for k in GetSources().keys())
for n in ("Phantom", "HARDIModel", "Bundle0", "Bundle1", "Bundle0File", "Bundle1File", "Hull0",
          "Hull1", "Distance0", "Distance1", "Distance1To0", "Distance0To1", "Intersection0",
          "Intersection1"):
    betest.check(n in names, "state lacks %s (has %s)" % (n, sorted(names)))
hull = FindSource("Hull0")
hull.UpdatePipeline()
betest.check(hull.GetDataInformation().GetNumberOfCells() > 1000, "Hull0 is empty after LoadState")
inter = FindSource("Intersection0")
inter.UpdatePipeline()
rng = inter.PointData["Overlap"].GetRange()
betest.check(rng[0] < 0 < rng[1], "Overlap range %s has no inside and outside" % (rng,))

view = GetActiveView() or GetRenderViews()[0]
hd = GetDisplayProperties(hull, view)
betest.check(hd.Representation == "Fiber Hull" and hd.CutawayMode == "Plane",
             "Hull0 is shown as %s / %s, not Fiber Hull / Plane" % (hd.Representation, hd.CutawayMode))
td = GetDisplayProperties(FindSource("Distance0"), view)
betest.check(td.Representation == "Streamtubes" and td.ColorCoding == "Direction",
             "Distance0 is shown as %s / %s" % (td.Representation, td.ColorCoding))

# paraview.simple's first Render would reset the camera the state carries
import paraview.simple
paraview.simple._DisableFirstRenderCameraReset()
path = os.path.join(betest.OUTPUT, "demo_state.png")
Render(view)
SaveScreenshot(path, view, ImageResolution=[800, 600])
img = betest.read_png(path).astype(int)
ref = betest.read_png(os.path.join(out, "fig7_plane.png")).astype(int)
if betest.check(img.shape == ref.shape, "size %s vs the demo's fig7_plane.png %s" % (img.shape, ref.shape)):
    diff = abs(img - ref)
    mean, bad = float(diff.mean()), float((diff.max(axis=2) > 40).mean())
    print("state render vs the demo's fig7_plane.png: mean abs diff %.2f, pixels off by > 40: %.4f"
          % (mean, bad))
    betest.check(mean < 4.0 and bad < 0.03, "the reloaded view differs from the demo's Figure 7")
r, g, b = img[..., 0], img[..., 1], img[..., 2]
red = ((r > 120) & (r > 2 * g) & (r > 2 * b)).mean()          # bundle 0, direction x
green = ((g > 100) & (g > 1.3 * r) & (g > 1.5 * b)).mean()     # bundle 1, direction mostly y
yellow = ((r > 150) & (g > 150) & (b < 80)).mean()             # the plane's cross-section outline
hullc = ((b > r + 15) & (b > 80)).mean()                       # bundle 0's blue-grey hull
print("state render: red %.3f green %.3f yellow %.4f hull %.3f" % (red, green, yellow, hullc))
betest.check(red > 0.01 and green > 0.01, "fibers missing in the reloaded view")
betest.check(hullc > 0.01, "hull missing in the reloaded view")
betest.check(yellow > 0.0005, "plane outline missing in the reloaded view")
betest.finish()
