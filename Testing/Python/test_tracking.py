"""pvpython: Fiber Tracking on the phantom's ground-truth field stays in its bundle, crosses the
crossing, records its arrays, and is deterministic."""
import numpy as np

import betest
import tracking_pipeline
import paraview.simple as simple
from paraview.simple import *
from vtkmodules.util.numpy_support import vtk_to_numpy

betest.load_plugin(globals())
ph, tr = tracking_pipeline.make(globals(), truth=True)
pd = betest.fetch(tr)
n = pd.GetNumberOfCells()
print("fibers: %d, points: %d" % (n, pd.GetNumberOfPoints()), flush=True)
betest.check(n > 50, "expected many fibers from the seed sphere, got %d" % n)
for name in ("Tangent", "GFA", "ISMI", "WMDistance"):
    betest.check(pd.GetPointData().GetArray(name) is not None, "point array %s missing" % name)
for name in ("Length", "SeedId", "StopReason"):
    betest.check(pd.GetCellData().GetArray(name) is not None, "cell array %s missing" % name)

pts = vtk_to_numpy(pd.GetPoints().GetData()).astype(float)
radius, voxel = 10.0, 2.0  # phantom defaults: bundle radius 10 mm, 2 mm voxels
inside = (np.hypot(pts[:, 1], pts[:, 2]) <= radius + voxel).mean()
print("points within bundle 0 (dilated one voxel): %.4f" % inside, flush=True)
betest.check(inside >= 0.99, "only %.3f of the points stay in bundle 0" % inside)

# Fibers seeded at x=-24 cross the 90-degree crossing at x=0 and reach the far side.
lines = pd.GetLines()
from vtkmodules.vtkCommonCore import vtkIdList
ids = vtkIdList()
crossed = 0
lines.InitTraversal()
tangent = vtk_to_numpy(pd.GetPointData().GetArray("Tangent"))
ang = np.degrees(np.arccos(np.clip(np.abs(tangent[:, 0]), 0, 1)))
while lines.GetNextCell(ids):
    xs = pts[[ids.GetId(i) for i in range(ids.GetNumberOfIds())], 0]
    crossed += xs.max() > 20.0
print("fibers through the crossing: %d of %d; mean angle to the truth %.3f deg" % (crossed, n, ang.mean()), flush=True)
betest.check(crossed >= 0.95 * n, "only %d of %d fibers cross the crossing" % (crossed, n))
betest.check(ang.mean() <= 2.0, "mean angle to the true direction %.2f deg" % ang.mean())

seed = vtk_to_numpy(pd.GetCellData().GetArray("SeedId"))
betest.check(np.all(np.diff(seed) > 0), "fibers are not in seed order")
stop = vtk_to_numpy(pd.GetCellData().GetArray("StopReason"))
names = pd.GetFieldData().GetAbstractArray("StopReasonNames")
betest.check(names is not None and names.GetValue(0) == "LeftVolume", "StopReasonNames missing")
betest.check(np.all(stop[:, 1] == 0) and np.all(stop[:, 0] == 0),
             "fibers along a straight bundle should end by leaving the volume: %s" % np.unique(stop))

# Same again: identical output.
tr.RandomSeed = 0
tr.SeedRadius = 5.0001
tr.SeedRadius = 5.0
again = betest.fetch(tr)
betest.check(np.array_equal(vtk_to_numpy(again.GetPoints().GetData()), vtk_to_numpy(pd.GetPoints().GetData())),
             "tracking is not deterministic")

# Bad input: no peak array -> error, empty output, no crash.
bad = FiberTracking(Input=ph, PeaksArrayName="NoSuchArray")
out = betest.fetch(bad)
betest.check(out is None or out.GetNumberOfPoints() == 0, "tracking without a peak array produced output")
betest.finish()
