"""GUI: the demo's state file loaded inside the Qt client (paraview --script=... --exit; the
plugin comes from PV_PLUGIN_PATH as the README tells a user, this script loads none itself).
paraview rejects --state together with --script, so this script calls LoadState; the plain
`paraview --state=...` route is checked on a screenshot by Testing/harness/gui_state.sh.
Checks: every BundleExplorer filter of the demo is in the pipeline and executes, the view sits
in a layout (the Qt client shows no other view), the hulls are shown as Fiber Hull plane
cutaways and the fibers as Streamtubes, and the GUI's render of the view at the demo's size
matches the demo's own Figure 7 image (the view the demo saved the state at).

Usage: BE_DEMO_DIR=DEMO_OUTDIR BE_GUI=1 paraview --script=test_gui_demo_state.py --exit
"""
import os

import numpy as np

import betest
from paraview.simple import *
from paraview import servermanager

out = os.environ["BE_DEMO_DIR"]
defs = servermanager.vtkSMProxyManager.GetProxyManager().GetActiveSessionProxyManager().GetProxyDefinitionManager()
betest.check(defs.HasDefinition("filters", "FiberTracking"), "the plugin is not loaded in the GUI (PV_PLUGIN_PATH)")
LoadState(os.path.join(out, "bundleexplorer.pvsm"))
names = set(k[0] for k in GetSources().keys())
for n in ("Phantom", "HARDIModel", "Bundle0", "Bundle1", "Bundle0File", "Bundle1File", "Hull0",
          "Hull1", "Distance0", "Distance1", "Distance1To0", "Distance0To1", "Intersection0",
          "Intersection1"):
    betest.check(n in names, "the GUI's pipeline lacks %s (has %s)" % (n, sorted(names)))
hull = FindSource("Hull0")
hull.UpdatePipeline()
betest.check(hull.GetDataInformation().GetNumberOfCells() > 1000, "Hull0 is empty in the GUI")

views = GetRenderViews()
betest.check(len(views) == 1, "%d render views after loading the state" % len(views))
view = views[0]
layout = GetLayout(view)
betest.check(layout is not None, "the state's view is in no layout: the GUI does not show it")
for h in ("Hull0", "Hull1"):
    d = GetDisplayProperties(FindSource(h), view)
    betest.check(d.Visibility == 1 and d.Representation == "Fiber Hull" and d.CutawayMode == "Plane",
                 "%s is shown as %s / %s (visible %d), not Fiber Hull / Plane"
                 % (h, d.Representation, d.CutawayMode, d.Visibility))
for t in ("Distance0", "Distance1"):
    d = GetDisplayProperties(FindSource(t), view)
    betest.check(d.Visibility == 1 and d.Representation == "Streamtubes" and d.ColorCoding == "Direction",
                 "%s is shown as %s / %s (visible %d)" % (t, d.Representation, d.ColorCoding, d.Visibility))

# The GUI's own render window at the demo's figure size, against the demo's Figure 7.
demo_png = os.path.join(out, "fig7_plane.png")
path = os.path.join(betest.OUTPUT, "gui_demo_state.png")
# paraview.simple's first Render of a view resets its camera; the Qt client keeps the state's
import paraview.simple
paraview.simple._DisableFirstRenderCameraReset()
Render(view)
SaveScreenshot(path, view, ImageResolution=[800, 600])
img = betest.read_png(path)
ref = betest.read_png(demo_png)
betest.check(img.shape == ref.shape, "size %s vs the demo's %s" % (img.shape, ref.shape))
if img.shape == ref.shape:
    diff = np.abs(img - ref)
    mean, bad = float(diff.mean()), float((diff.max(axis=2) > 40).mean())
    print("GUI render vs the demo's fig7_plane.png: mean abs diff %.2f, pixels off by > 40: %.4f"
          % (mean, bad), flush=True)
    betest.check(mean < 4.0 and bad < 0.03, "the GUI's view differs from the demo's Figure 7")
r, g, b = img[..., 0], img[..., 1], img[..., 2]
red = ((r > 120) & (r > 2 * g) & (r > 2 * b)).mean()         # bundle 0, direction x
green = ((g > 100) & (g > 1.3 * r) & (g > 1.5 * b)).mean()    # bundle 1, mostly y
yellow = ((r > 150) & (g > 150) & (b < 80)).mean()            # the plane's cross-section outline
hullc = ((b > r + 15) & (b > 80)).mean()                      # bundle 0's blue-grey hull
print("GUI render: red %.3f green %.3f yellow %.4f hull %.3f" % (red, green, yellow, hullc), flush=True)
betest.check(red > 0.01 and green > 0.01, "fibers missing in the GUI's view")
betest.check(hullc > 0.01, "hull missing in the GUI's view")
betest.check(yellow > 0.0005, "plane outline missing in the GUI's view")
betest.finish()
