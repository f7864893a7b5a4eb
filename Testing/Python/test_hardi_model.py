"""pvpython: HARDI Model on the phantom through ParaView: ISMI agrees with the ground truth,
peaks follow the true directions, outputs are finite, bad input fails cleanly."""
import numpy as np

import betest
from paraview.simple import *
from vtkmodules.util.numpy_support import vtk_to_numpy

betest.load_plugin(globals())
ph = HARDIPhantom(Dimensions=[40, 40, 16], CrossingAngle=90, SNR=30, NumberOfDirections=60)
model = HARDIModel(Input=ph)
img = betest.fetch(model)
pd = img.GetPointData()
for name, nc in (("SH", 28), ("GFA", 1), ("Peaks", 9), ("PeakValues", 3), ("PeakCount", 1),
                 ("ISMI", 1), ("ISMIIndex", 1)):
    a = pd.GetArray(name)
    betest.check(a is not None and a.GetNumberOfComponents() == nc, "array %s (%d components) missing" % (name, nc))
    if a is not None:
        betest.check(np.all(np.isfinite(vtk_to_numpy(a))), "%s has NaN/Inf" % name)
betest.check(pd.GetArray("DWI") is None, "the DWI signal should not be passed on")
betest.check(pd.GetArray("BundleMask") is not None, "the phantom's ground truth should be passed on")

ismi = vtk_to_numpy(pd.GetArray("ISMI"))
truth = np.minimum(vtk_to_numpy(pd.GetArray("FiberCount")), 2)
acc = (ismi == truth).mean()
per = [float((ismi == truth)[truth == c].mean()) for c in (0, 1, 2)]
print("ISMI accuracy at SNR 30: %.4f (isotropic %.3f, single %.3f, multiple %.3f)" % (acc, *per), flush=True)
betest.check(acc >= 0.95, "ISMI accuracy %.3f < 0.95" % acc)

# Single-fiber voxels: the main peak follows the true direction.
peaks = vtk_to_numpy(pd.GetArray("Peaks")).reshape(-1, 3, 3)
true = vtk_to_numpy(pd.GetArray("TrueDirections")).reshape(-1, 3, 3)
single = truth == 1
bundle = np.argmax(np.linalg.norm(true, axis=2), axis=1)
t = true[np.arange(len(true)), bundle]
cosang = np.abs(np.sum(peaks[:, 0] * t, axis=1))
ang = np.degrees(np.arccos(np.clip(cosang[single], 0, 1)))
print("single-fiber voxels: median angle of the main peak to the truth %.2f deg" % np.median(ang), flush=True)
betest.check(np.median(ang) <= 3.0, "median peak error %.2f deg" % np.median(ang))

# Bad input: an image without DWI or SH array -> clear error, empty output, no crash.
wavelet = Wavelet()
bad = betest.fetch(HARDIModel(Input=wavelet))
betest.check(bad is None or bad.GetPointData().GetArray("GFA") is None, "HARDI Model ran on data without DWI")
betest.finish()
