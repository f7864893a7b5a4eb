"""BundleExplorer demo on the built-in phantom (run through scripts/demo.sh).

Loads the HARDI phantom (two bundles crossing at 60 degrees, as the paper's pyramidal tract and
corpus callosum), writes its ground-truth fibers as an MRtrix .tck with the plugin's writer,
reads the tractogram back with the plugin's reader, renders screenshots and saves a ParaView
state file to continue interactively (paraview --state=OUT/bundleexplorer.pvsm).

Usage: pvpython scripts/demo.py OUTDIR PLUGIN [--server PORT]
"""
import os
import sys
import time

from paraview.simple import *

out, plugin = sys.argv[1], sys.argv[2]
server_port = int(sys.argv[sys.argv.index("--server") + 1]) if "--server" in sys.argv else None
os.makedirs(out, exist_ok=True)
t0 = time.time()


def progress(msg):
    print("[%5.1fs] %s" % (time.time() - t0, msg), flush=True)


if server_port:
    progress("connecting to pvserver on 127.0.0.1:%d (rendering on the server)" % server_port)
    Connect("127.0.0.1", server_port)
    LoadPlugin(plugin, remote=True, ns=globals())
    GetSettingsProxy("RenderViewSettings").RemoteRenderThreshold = 0
LoadPlugin(plugin, remote=False, ns=globals())

progress("HARDI phantom: 2 bundles crossing at 60 degrees, b=3000, 60 directions, SNR 25")
phantom = HARDIPhantom(registrationName="Phantom", Dimensions=[48, 48, 24], CrossingAngle=60,
                       BundleRadius=9, NumberOfDirections=60, SNR=25)
phantom.UpdatePipeline()
info = phantom.GetDataInformation()
progress("  %d voxels x %d volumes" % (info.GetNumberOfPoints(),
                                       phantom.PointData["DWI"].GetNumberOfComponents()))

tck = os.path.join(out, "phantom_fibers.tck")
trk = os.path.join(out, "phantom_fibers.trk")
progress("writing the ground-truth fibers to %s (MRtrix) and %s (TrackVis)" % (tck, trk))
SaveData(tck, proxy=OutputPort(phantom, 1))
SaveData(trk, proxy=OutputPort(phantom, 1))
# The .trk keeps the per-fiber "Bundle" property; read it back as a user would.
fibers = TractogramReader(registrationName="Fibers", FileNames=[trk])
fibers.UpdatePipeline()
progress("  read back %d streamlines, %d points" % (fibers.GetDataInformation().GetNumberOfCells(),
                                                   fibers.GetDataInformation().GetNumberOfPoints()))

view = GetActiveViewOrCreate("RenderView")
view.ViewSize = [1024, 768]
view.OrientationAxesVisibility = 0
try:
    view.UseColorPaletteForBackground = 0
except AttributeError:
    pass
view.Background = [0.1, 0.1, 0.14]

sl = Slice(registrationName="AxialSlice", Input=phantom)
sl.SliceType = "Plane"
sl.SliceType.Origin = [0, 0, -6]
sl.SliceType.Normal = [0, 0, 1]
sd = Show(sl, view)
ColorBy(sd, ("POINTS", "FiberCount"))
lut = GetColorTransferFunction("FiberCount")
lut.ApplyPreset("Grayscale", True)
lut.RescaleTransferFunction(0.0, 3.0)
lut.AutomaticRescaleRangeMode = "Never"

fd = Show(fibers, view)
ColorBy(fd, ("CELLS", "Bundle"))
blut = GetColorTransferFunction("Bundle")
blut.ApplyPreset("Rainbow Uniform", True)
blut.RescaleTransferFunction(0.0, 2.0)
fd.LineWidth = 2.0
outline = Show(phantom, view)
outline.SetRepresentationType("Outline")
outline.ColorArrayName = [None, ""]

view.CameraPosition = [70, -170, 120]
view.CameraFocalPoint = [0, 0, -2]
view.CameraViewUp = [0, 0, 1]
Render(view)
shot = os.path.join(out, "01_phantom_fibers.png")
SaveScreenshot(shot, view, ImageResolution=[1024, 768])
progress("wrote %s" % shot)

view.CameraPosition = [0, 0, 150]
view.CameraFocalPoint = [0, 0, 0]
view.CameraViewUp = [0, 1, 0]
ResetCamera(view)
Render(view)
shot = os.path.join(out, "02_crossing_top.png")
SaveScreenshot(shot, view, ImageResolution=[1024, 768])
progress("wrote %s" % shot)

state = os.path.join(out, "bundleexplorer.pvsm")
SaveState(state)
progress("wrote %s (open with: paraview --state=%s)" % (state, state))
progress("done")
