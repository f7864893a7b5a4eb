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

# Model = CSD on a 45-degree crossing: same arrays (order-8 FOD), the response used in the field
# data, two peaks near the truth in the crossing voxels, ISMI with the same thresholds.
ph45 = HARDIPhantom(Dimensions=[40, 40, 8], CrossingAngle=45, SNR=60, NumberOfDirections=60)
csd = betest.fetch(HARDIModel(Input=ph45, Model="CSD"))
cpd = csd.GetPointData()
for name, nc in (("SH", 45), ("GFA", 1), ("Peaks", 9), ("PeakValues", 3), ("PeakCount", 1), ("ISMI", 1)):
    a = cpd.GetArray(name)
    betest.check(a is not None and a.GetNumberOfComponents() == nc, "CSD: array %s (%d components) missing" % (name, nc))
    if a is not None:
        betest.check(np.all(np.isfinite(vtk_to_numpy(a))), "CSD: %s has NaN/Inf" % name)
resp = csd.GetFieldData().GetArray("Response")
betest.check(resp is not None and resp.GetNumberOfTuples() == 5, "CSD: no 5-value Response field array")
if resp is not None:
    r = vtk_to_numpy(resp)
    print("CSD response (zonal SH of S/S0):", np.array2string(r, precision=4), flush=True)
    betest.check(r[0] > 0 and r[1] < 0, "CSD response %s is not a fiber response" % r)
cpk = vtk_to_numpy(cpd.GetArray("Peaks")).reshape(-1, 3, 3)
ctrue = vtk_to_numpy(cpd.GetArray("TrueDirections")).reshape(-1, 3, 3)
cfc = vtk_to_numpy(cpd.GetArray("FiberCount"))
ccount = vtk_to_numpy(cpd.GetArray("PeakCount"))
cross = np.nonzero(cfc == 2)[0]
good = 0
for v in cross:
    ok = ccount[v] >= 2
    for b in range(2):
        t = ctrue[v, b]
        c = np.abs(cpk[v, :ccount[v]] @ t) if ccount[v] else np.zeros(1)
        ok = ok and np.degrees(np.arccos(min(1.0, c.max()))) <= 5.0
    good += ok
share = good / max(1, len(cross))
print("CSD, 45-degree crossing at SNR 60: two peaks within 5 deg in %.3f of %d two-fiber voxels" % (share, len(cross)), flush=True)
betest.check(share >= 0.85, "CSD two-peak share %.3f < 0.85" % share)
cismi = vtk_to_numpy(cpd.GetArray("ISMI"))
ctruth = np.minimum(cfc, 2)
cacc = (cismi == ctruth).mean()
print("CSD ISMI accuracy: %.4f" % cacc, flush=True)
betest.check(cacc >= 0.9, "CSD ISMI accuracy %.3f < 0.9" % cacc)
# A user response is used as given.
given = betest.fetch(HARDIModel(Input=ph45, Model="CSD", Response=list(vtk_to_numpy(resp)) if resp is not None else [1, -0.5, 0.2, -0.05, 0.01]))
betest.check(given is not None and given.GetPointData().GetArray("Peaks") is not None, "CSD with a given response failed")
# Too few anisotropic voxels (an isotropic phantom region only): a clear error, empty output.
iso = HARDIPhantom(Dimensions=[8, 8, 4], CrossingAngle=45, SNR=30, BundleRadius=0.5)
bad_csd = betest.fetch(HARDIModel(Input=iso, Model="CSD"))
betest.check(bad_csd is None or bad_csd.GetPointData().GetArray("Peaks") is None,
             "CSD ran without single-fiber voxels for a response")

# Bad input: an image without DWI or SH array -> clear error, empty output, no crash.
wavelet = Wavelet()
bad = betest.fetch(HARDIModel(Input=wavelet))
betest.check(bad is None or bad.GetPointData().GetArray("GFA") is None, "HARDI Model ran on data without DWI")
betest.finish()
