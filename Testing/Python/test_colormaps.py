"""pvpython: the plugin ships its ISMI color maps (paper §3.4: isotropic white, single fiber
yellow, multiple fibers red). Loading the plugin registers them as named presets (once, also
when loaded again) and as the defaults for arrays named ISMI / ISMIIndex, so coloring the HARDI
Model output by ISMI gives those colors without further setup; checked on rendered pixels."""
import json
import os

import numpy as np

import betest
from paraview.simple import *
from paraview.modules.vtkRemotingViews import vtkSMTransferFunctionPresets

betest.load_plugin(globals())

src = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "Plugin", "ColorMaps",
                   "BundleExplorerColorMaps.json")
shipped = {p["Name"]: p for p in json.load(open(src))}
store = vtkSMTransferFunctionPresets.GetInstance()
names = [store.GetPresetName(i) for i in range(store.GetNumberOfPresets())]
for name, preset in shipped.items():
    betest.check(names.count(name) == 1, "preset %r registered %d times" % (name, names.count(name)))
    if store.HasPreset(name):
        got = json.loads(store.GetPresetAsString(names.index(name)))
        for key in ("IndexedColors", "Annotations", "RGBPoints"):
            betest.check(got.get(key) == preset.get(key), "preset %r: %s %r != shipped %r"
                         % (name, key, got.get(key), preset.get(key)))

# The HARDI model of the built-in phantom (60-degree crossing in the middle), seen from above.
ph = HARDIPhantom(Dimensions=[32, 32, 6], CrossingAngle=60.0, SNR=30.0)
model = HARDIModel(Input=ph)
model.UpdatePipeline()
classes = np.zeros(3)
from vtkmodules.util.numpy_support import vtk_to_numpy
ismi = vtk_to_numpy(servermanager.Fetch(model).GetPointData().GetArray("ISMI"))
for c in range(3):
    classes[c] = float((ismi == c).sum())
print("voxels per ISMI class:", classes, flush=True)
betest.check(classes.min() > 0, "the phantom should have voxels of all three classes: %s" % classes)

view = betest.plain_view([0.2, 0.2, 0.3], [320, 320])
disp = Show(model, view)
disp.SetRepresentationType("Slice")
disp.SliceMode = "XY Plane"
disp.Slice = 3
ColorBy(disp, ("POINTS", "ISMI"))
disp.MapScalars = 1
disp.Ambient = 1.0
disp.Diffuse = 0.0
lut = GetColorTransferFunction("ISMI")
betest.check(lut.InterpretValuesAsCategories == 1, "ISMI color map is not categorical")
betest.check(list(lut.IndexedColors) == shipped["BundleExplorer ISMI"]["IndexedColors"],
             "ISMI color map colors %s" % list(lut.IndexedColors))
betest.check(list(lut.Annotations) == shipped["BundleExplorer ISMI"]["Annotations"],
             "ISMI annotations %s" % list(lut.Annotations))
view.CameraPosition = [0, 0, 100]
view.CameraFocalPoint = [0, 0, 0]
view.CameraViewUp = [0, 1, 0]
ResetCamera(view)
Render(view)
png = os.path.join(betest.OUTPUT, "colormaps_ismi.png")
SaveScreenshot(png, view, ImageResolution=[320, 320])
img = betest.read_png(png)
palette = {"white": (255, 255, 255), "yellow": (255, 255, 0), "red": (255, 0, 0)}
counts = {k: int((np.abs(img - np.array(v)).max(axis=2) <= 8).sum()) for k, v in palette.items()}
print("pixels per color:", counts, flush=True)
for k, n in counts.items():
    betest.check(n > 100, "no %s pixels: the ISMI colors are not applied (%s)" % (k, counts))

# The continuous index keeps its absolute range [0, 2] (class boundaries at 1 and 1 + ratio).
ColorBy(disp, ("POINTS", "ISMIIndex"))
view.Update()
ilut = GetColorTransferFunction("ISMIIndex")
pts = list(ilut.RGBPoints)
ref = shipped["BundleExplorer ISMI Index"]["RGBPoints"]
# pvpython's ColorBy always rescales to the data range (the GUI honours the locked range): the
# colors are ours, and the range is locked against automatic rescaling from then on.
betest.check([pts[i] for i in range(len(pts)) if i % 4] == [ref[i] for i in range(len(ref)) if i % 4],
             "ISMIIndex colors %s are not the shipped white-yellow-red" % pts)
betest.check(ilut.AutomaticRescaleRangeMode == "Never", "ISMIIndex range mode %s" % ilut.AutomaticRescaleRangeMode)

# Other arrays keep ParaView's own default.
ColorBy(disp, ("POINTS", "GFA"))
betest.check(GetColorTransferFunction("GFA").InterpretValuesAsCategories == 0, "GFA became categorical")
betest.finish()
