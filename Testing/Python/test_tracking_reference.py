"""pvpython, 1 process: tracks the shared pipeline and stores the fibers; test_mpi_tracking.py
compares the 2-rank union with them."""
import numpy as np

import betest
import tracking_pipeline
from paraview.simple import *

betest.load_plugin(globals())
ph, tr = tracking_pipeline.make(globals())
pts, off, seed = tracking_pipeline.arrays(betest.fetch(tr))
print("reference: %d fibers, %d points" % (len(seed), len(pts)), flush=True)
betest.check(len(seed) > 50, "too few fibers (%d) for a meaningful comparison" % len(seed))
np.savez(tracking_pipeline.reference_path(betest.OUTPUT), pts=pts, off=off, seed=seed)
betest.finish()
