"""BundleExplorer demo on the built-in phantom (run through scripts/demo.sh).

Loads the HARDI phantom (two bundles crossing at 60 degrees, as the paper's pyramidal tract and
corpus callosum), fits the HARDI model (CSA ODF, peaks, ISMI), tracks both bundles from seed
spheres, writes them as .tck/.trk with the plugin's writers and reads them back, renders
screenshots and saves a ParaView state file to continue interactively
(paraview --state=OUT/bundleexplorer.pvsm).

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

progress("HARDI model: CSA Q-ball ODF (order 6), GFA, peaks, ISMI per voxel")
model = HARDIModel(registrationName="HARDIModel", Input=phantom)
model.UpdatePipeline()

# Two bundles, as the paper's pyramidal tract and corpus callosum: one seed sphere in each,
# away from the crossing.
progress("tracking bundle 0 (along x) and bundle 1 (at 60 degrees)")
tract0 = FiberTracking(registrationName="Bundle0", Input=model, SeedCenter=[-30, 0, 0],
                       SeedRadius=6, SeedsPerVoxel=2)
tract1 = FiberTracking(registrationName="Bundle1", Input=model, SeedCenter=[15, 26, 0],
                       SeedRadius=6, SeedsPerVoxel=2)
for t in (tract0, tract1):
    t.UpdatePipeline()
progress("  %d + %d fibers" % (tract0.GetDataInformation().GetNumberOfCells(),
                                tract1.GetDataInformation().GetNumberOfCells()))

tck = os.path.join(out, "bundle0.tck")
trk = os.path.join(out, "bundle1.trk")
progress("writing %s (MRtrix) and %s (TrackVis) and reading them back" % (tck, trk))
SaveData(tck, proxy=tract0)
SaveData(trk, proxy=tract1)
fibers0 = TractogramReader(registrationName="Bundle0File", FileNames=[tck])
fibers1 = TractogramReader(registrationName="Bundle1File", FileNames=[trk])
for f in (fibers0, fibers1):
    f.UpdatePipeline()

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

# Fibers colored by the ISMI class along them (paper: isotropic white, single yellow,
# multiple red).
ismi_lut = GetColorTransferFunction("ISMI")
ismi_lut.InterpretValuesAsCategories = 1
ismi_lut.Annotations = ["0", "isotropic", "1", "single fiber", "2", "multiple fibers"]
ismi_lut.IndexedColors = [1.0, 1.0, 1.0, 1.0, 0.9, 0.1, 0.9, 0.1, 0.1]
for t in (tract0, tract1):
    fd = Show(t, view)
    ColorBy(fd, ("POINTS", "ISMI"))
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
