"""Render test: the phantom's FiberCount slice with its ground-truth fibers, fixed window and
camera. One script for every way a user runs ParaView, all compared with one baseline:
  builtin       pvpython, local rendering
  pvbatch       pvbatch
  clientserver  pvpython client + pvserver on 127.0.0.1, rendering forced onto the server
  mpi           as clientserver with 2 pvserver ranks (distributed data, IceT compositing)
"""
import os
import sys

import betest
from paraview.simple import *

mode = sys.argv[1] if len(sys.argv) > 1 else "builtin"
if mode in ("clientserver", "mpi"):
    Connect("127.0.0.1", int(os.environ["BE_SERVER_PORT"]))
    betest.load_plugin(globals(), remote=True)
    GetSettingsProxy("RenderViewSettings").RemoteRenderThreshold = 0
else:
    betest.load_plugin(globals())

ph = HARDIPhantom(Dimensions=[32, 32, 12], NumberOfDirections=30, CrossingAngle=60)
ph.UpdatePipeline()
info = ph.GetDataInformation()
# Pieces of a distributed image share their boundary points, so check the extent.
betest.check(tuple(info.GetExtent()) == (0, 31, 0, 31, 0, 11), "phantom extent: %s" % (info.GetExtent(),))

view = betest.plain_view([0.15, 0.15, 0.2], [640, 480])

sl = Slice(Input=ph)
sl.SliceType = "Plane"
sl.SliceType.Origin = [0, 0, -4]
sl.SliceType.Normal = [0, 0, 1]
sd = Show(sl, view)
ColorBy(sd, ("POINTS", "FiberCount"))
lut = GetColorTransferFunction("FiberCount")
lut.ApplyPreset("Viridis (matplotlib)", True)
lut.RescaleTransferFunction(0.0, 2.0)
lut.AutomaticRescaleRangeMode = "Never"
sd.SetScalarBarVisibility(view, False)

fibers = OutputPort(ph, 1)
fd = Show(fibers, view)
ColorBy(fd, ("CELLS", "Bundle"))
blut = GetColorTransferFunction("Bundle")
blut.ApplyPreset("Rainbow Uniform", True)
blut.RescaleTransferFunction(0.0, 2.0)
blut.AutomaticRescaleRangeMode = "Never"
fd.SetScalarBarVisibility(view, False)
fd.LineWidth = 2.0

outline = Show(ph, view)
outline.SetRepresentationType("Outline")
outline.ColorArrayName = [None, ""]
outline.AmbientColor = outline.DiffuseColor = [0.9, 0.9, 0.9]

view.CameraPosition = [40, -110, 90]
view.CameraFocalPoint = [0, 0, -2]
view.CameraViewUp = [0, 0, 1]
view.CameraViewAngle = 30
Render(view)
out = os.path.join(betest.OUTPUT, "phantom_slice_fibers_%s.png" % mode)
SaveScreenshot(out, view, ImageResolution=[640, 480])
betest.compare_image(out, "phantom_slice_fibers", tolerance=3.0, max_bad_fraction=0.02)
betest.finish()
