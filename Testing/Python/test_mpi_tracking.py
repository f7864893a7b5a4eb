"""mpi (pvbatch --symmetric, 2 ranks): each rank tracks its share of the seeds; concatenated in
rank order they are exactly the fibers one process tracks (test_tracking_reference.py)."""
import os

import numpy as np

import betest
import tracking_pipeline
from paraview.simple import *
from vtkmodules.vtkParallelCore import vtkMultiProcessController

betest.load_plugin(globals())
ctrl = vtkMultiProcessController.GetGlobalController()
rank, nranks = ctrl.GetLocalProcessId(), ctrl.GetNumberOfProcesses()
ph, tr = tracking_pipeline.make(globals())
tr.UpdatePipeline()
pts, off, seed = tracking_pipeline.arrays(tr.GetClientSideObject().GetOutputDataObject(0))
print("rank %d: %d fibers" % (rank, len(seed)), flush=True)
np.savez(os.path.join(betest.OUTPUT, "mpi_tracking_rank%d.npz" % rank), pts=pts, off=off, seed=seed)
ctrl.Barrier()
if rank == 0:
    parts = [np.load(os.path.join(betest.OUTPUT, "mpi_tracking_rank%d.npz" % r)) for r in range(nranks)]
    betest.check(all(len(p["seed"]) > 0 for p in parts), "a rank tracked nothing: seeds not split")
    ref = np.load(tracking_pipeline.reference_path(betest.OUTPUT))
    seeds = np.concatenate([p["seed"] for p in parts])
    allpts = np.concatenate([p["pts"] for p in parts])
    betest.check(np.array_equal(seeds, ref["seed"]), "seed ids differ from the 1-process run")
    betest.check(allpts.shape == ref["pts"].shape and np.array_equal(allpts, ref["pts"]),
                 "fiber points differ from the 1-process run")
    print("union of %d ranks: %d fibers, identical to 1 process: %s" %
          (nranks, len(seeds), np.array_equal(allpts, ref["pts"])), flush=True)
ctrl.Barrier()
betest.finish()
