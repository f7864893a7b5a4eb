"""pvpython: moving the seed sphere re-tracks without re-fitting the HARDI model (issue 4,
"Interactive"). Phantom -> HARDIModel -> FiberTracking from a sphere seeded with >= 1,000 fibers;
the sphere's centre then moves along bundle 0 ten times. Checks that the model filter executes
once (seed changes must not reach upstream), that the tracking re-executes on every move and
that each position gives >= 1,000 fibers; prints the median re-tracking time (UpdatePipeline
after setting SeedCenter). No time limit is asserted: the 2-core CI machine is shared; the
README quotes the measured medians."""
import statistics
import time

import betest
from paraview.simple import *

betest.load_plugin(globals())
ph = HARDIPhantom(CrossingAngle=60, SNR=30, NumberOfDirections=60)
model = HARDIModel(Input=ph)
tr = FiberTracking(Input=model, SeedType="Sphere", SeedCenter=[-24.0, 0.0, 0.0], SeedRadius=5.0, SeedsPerVoxel=16,
                   StepSize=0.5, MinLength=5.0)
runs = {"model": 0, "tracking": 0}
model.GetClientSideObject().AddObserver("EndEvent", lambda *a: runs.__setitem__("model", runs["model"] + 1))
tr.GetClientSideObject().AddObserver("EndEvent", lambda *a: runs.__setitem__("tracking", runs["tracking"] + 1))
tr.UpdatePipeline()
betest.check(runs == {"model": 1, "tracking": 1}, "first update: executions %s" % runs)
first = tr.GetDataInformation().GetNumberOfCells()
print("fibers at the first position: %d" % first, flush=True)

times, counts = [], []
for k in range(10):
    tr.SeedCenter = [-24.0 + 2.0 * ((k + 1) % 5), 0.5 * (k % 3), 0.0]
    t0 = time.perf_counter()
    tr.UpdatePipeline()
    times.append(time.perf_counter() - t0)
    counts.append(tr.GetDataInformation().GetNumberOfCells())
print("re-tracking after moving SeedCenter: fibers %s; seconds %s; median %.3f s" % (
    counts, [round(t, 3) for t in times], statistics.median(times)), flush=True)
betest.check(runs["model"] == 1, "HARDIModel re-executed when only the seeds moved: %d runs" % runs["model"])
betest.check(runs["tracking"] == 11, "FiberTracking executed %d times for 10 seed moves" % (runs["tracking"] - 1))
betest.check(min(counts + [first]) >= 1000, "fewer than 1,000 fibers at some seed position: %s" % counts)
betest.finish()
