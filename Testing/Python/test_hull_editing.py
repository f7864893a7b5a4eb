"""pvpython: the paper's editing loop. Fibers from Fiber Tracking; a Threshold on SeedId or an
Extract Selection of some fibers feeds Fiber Hull, and the hull follows each change of the
selection: it encloses exactly the selected fibers (all their points inside), shrinks when
fibers are removed, and comes back when the selection is restored."""
import numpy as np

import betest
import geometry_checks as gc
import tracking_pipeline
from paraview.simple import *
from vtkmodules.util.numpy_support import vtk_to_numpy

betest.load_plugin(globals())
ph, tr = tracking_pipeline.make(globals(), truth=True)
all_fibers = betest.fetch(tr)
seeds = vtk_to_numpy(all_fibers.GetCellData().GetArray("SeedId"))
print("tracked %d fibers" % len(seeds), flush=True)


def hull_of(source, label):
    h = FiberHull(Input=source)
    pd = betest.fetch(h)
    vol = pd.GetFieldData().GetArray("HullVolume").GetValue(0) if pd and pd.GetNumberOfCells() else 0.0
    print("%-32s %6d triangles, volume %.0f mm3" % (label, pd.GetNumberOfCells() if pd else 0, vol), flush=True)
    return h, pd, vol


def all_inside(fibers_pd, hull_pd, label):
    pts = gc.fiber_points(fibers_pd)
    inside = np.zeros(len(pts), bool)
    for k in set(vtk_to_numpy(hull_pd.GetCellData().GetArray("HullId")).tolist()):
        inside |= gc.enclosed(pts, gc.submesh(hull_pd, "HullId", k))
    betest.check(inside.mean() >= 0.995, "%s: only %.4f of the selected fiber points inside" % (label, inside.mean()))


_, full_pd, full_vol = hull_of(tr, "all fibers")
all_inside(all_fibers, full_pd, "all fibers")

# Threshold on SeedId: the first half of the seeds.
mid = float(np.median(seeds))
th = Threshold(Input=tr, Scalars=["CELLS", "SeedId"], LowerThreshold=float(seeds.min()), UpperThreshold=mid)
h_th, th_pd, th_vol = hull_of(th, "Threshold SeedId <= median")
all_inside(betest.fetch(th), th_pd, "threshold")
betest.check(0 < th_vol < full_vol, "the hull of half the fibers (%.0f) is not smaller than the full one (%.0f)" % (th_vol, full_vol))

# Changing the threshold recomputes the hull.
th.UpperThreshold = float(seeds.max())
again = betest.fetch(h_th)
vol_again = again.GetFieldData().GetArray("HullVolume").GetValue(0)
print("threshold widened to all seeds: volume %.0f mm3" % vol_again, flush=True)
betest.check(abs(vol_again / full_vol - 1) < 0.01, "widening the threshold did not restore the full hull")

# Extract Selection of a few fibers by cell id (what a selection in the render view gives).
n = len(seeds)
ids = list(range(0, n // 3))
sel = IDSelectionSource(IDs=sum(([0, i] for i in ids), []), FieldType="CELL")
ex = ExtractSelection(Input=tr, Selection=sel)
h_ex, ex_pd, ex_vol = hull_of(ex, "Extract Selection (a third)")
ex_fibers = betest.fetch(ex)
betest.check(ex_fibers.GetNumberOfCells() == len(ids), "Extract Selection kept %d cells" % ex_fibers.GetNumberOfCells())
all_inside(ex_fibers, ex_pd, "extract selection")
betest.check(0 < ex_vol < full_vol, "the hull of a third of the fibers is not smaller")
# A different selection: the hull follows.
sel.IDs = sum(([0, i] for i in range(n // 3, n)), [])
moved = betest.fetch(h_ex)
moved_vol = moved.GetFieldData().GetArray("HullVolume").GetValue(0)
print("selection changed to the other two thirds: volume %.0f mm3" % moved_vol, flush=True)
betest.check(moved_vol > ex_vol, "the hull did not follow the new selection")
all_inside(betest.fetch(ex), moved, "changed selection")
betest.finish()
