"""GUI: the Fiber Hull representation in the Qt client. The hull of the phantom's bundle 0 is
shown as "Fiber Hull" with the Plane cutaway; gui_shot.sh then saves the whole screen (render
view with the plane widget, and the Properties panel with the Fiber Hull groups) for review.
Checks here: the representation type, its cutaway enumeration and the widget-driven
properties exist in the GUI session, and the view renders the cut hull."""
import os

import betest
from paraview.simple import *

betest.load_plugin(globals())
ph = HARDIPhantom(NumberOfFibers=60)
b0 = Threshold(Input=OutputPort(ph, 1), Scalars=["CELLS", "Bundle"], LowerThreshold=0, UpperThreshold=0)
hull = FiberHull(Input=b0)
view = GetActiveViewOrCreate("RenderView")
fd = Show(b0, view)
fd.ColorArrayName = ["POINTS", ""]
fd.AmbientColor = fd.DiffuseColor = [0.85, 0.1, 0.1]
hd = Show(hull, view)
hd.SetRepresentationType("Fiber Hull")
betest.check(hd.GetProperty("Representation").GetData() == "Fiber Hull", "the GUI did not switch to Fiber Hull")
hd.CutawayMode = "Plane"
hd.PlaneNormal = [1, -0.6, 0.3]
for name in ("MarkerPosition", "MarkerRadius", "PlaneOrigin", "PlaneNormal", "SilhouetteWidth",
             "SilhouetteColor", "IntersectionMarking"):
    betest.check(hd.GetProperty(name) is not None, "no %s in the GUI session" % name)
SetActiveSource(hull)
view.ResetCamera()
cam = GetActiveCamera()
cam.Elevation(35)
cam.Azimuth(10)
Render(view)
shot = os.path.join(betest.OUTPUT, "gui_fiber_hull_view.png")
SaveScreenshot(shot, view, ImageResolution=[400, 300])
img = betest.read_png(shot)
red = ((img[..., 0] > 90) & (img[..., 0] > 2.2 * img[..., 1]) & (img[..., 0] > 2.2 * img[..., 2])).mean()
print("GUI view: red (fibers through the cut) fraction %.3f" % red, flush=True)
betest.check(red > 0.01, "the fibers do not show through the plane cut in the GUI")
betest.finish()
