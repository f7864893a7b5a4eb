"""mpi (pvbatch --symmetric, 2 ranks): readers and the phantom really distribute their data,
and the union of the pieces equals what nibabel / one rank reads."""
import os
import subprocess

import betest
from paraview.simple import *
from paraview.modules.vtkRemotingCore import vtkProcessModule
from vtkmodules.vtkParallelCore import vtkMultiProcessController
from vtkmodules.vtkCommonCore import vtkDoubleArray
from vtkmodules.util.numpy_support import vtk_to_numpy
import numpy as np

betest.load_plugin(globals())
ctrl = vtkMultiProcessController.GetGlobalController()
rank, nranks = ctrl.GetLocalProcessId(), ctrl.GetNumberOfProcesses()
betest.check(nranks == 2, "expected 2 ranks, got %d" % nranks)

tck = os.path.join(betest.OUTPUT, "mpi_fixture.tck")
ref = os.path.join(betest.OUTPUT, "mpi_fixture_ref.npy")
if rank == 0:
    # Written and summarised by nibabel, not by the code under test.
    subprocess.check_call(["/usr/bin/python3", "-c", """
import nibabel as nb, numpy as np, sys
rng = np.random.default_rng(7)
sl = [np.cumsum(rng.normal(size=(int(n), 3)), axis=0).astype(np.float32) for n in rng.integers(2, 60, 501)]
nb.streamlines.save(nb.streamlines.Tractogram(sl, affine_to_rasmm=np.eye(4)), sys.argv[1])
back = nb.streamlines.load(sys.argv[1]).streamlines
np.save(sys.argv[2], np.array([len(back), back.get_data().shape[0], back.get_data().astype(np.float64).sum()]))
""", tck, ref])
ctrl.Barrier()
expected = np.load(ref)

def allreduce(values):
    send = vtkDoubleArray()
    for v in values:
        send.InsertNextValue(float(v))
    recv = vtkDoubleArray()
    ctrl.AllReduce(send, recv, 2)  # vtkCommunicator::SUM_OP
    return [recv.GetValue(i) for i in range(recv.GetNumberOfTuples())]

reader = TractogramReader(FileNames=[tck])
reader.UpdatePipeline()
local = reader.GetClientSideObject().GetOutputDataObject(0)
pts = vtk_to_numpy(local.GetPoints().GetData()) if local.GetNumberOfPoints() else np.zeros((0, 3))
nlines = local.GetNumberOfLines()
print("rank %d: %d streamlines, %d points" % (rank, nlines, len(pts)), flush=True)
betest.check(0 < nlines < expected[0], "rank %d holds %d of %d streamlines: not distributed" % (rank, nlines, expected[0]))
total = allreduce([nlines, len(pts), pts.astype(np.float64).sum()])
betest.check(total[0] == expected[0] and total[1] == expected[1], "union %s != nibabel %s" % (total[:2], expected[:2]))
betest.check(abs(total[2] - expected[2]) <= 1e-3 * max(1.0, abs(expected[2])),
             "coordinate sum %.6f != nibabel %.6f" % (total[2], expected[2]))

ph = HARDIPhantom(Dimensions=[20, 16, 10], NumberOfDirections=12)
ph.UpdatePipeline()
img = ph.GetClientSideObject().GetOutputDataObject(0)
ext = img.GetExtent()
npts = img.GetNumberOfPoints()
print("rank %d: phantom extent %s" % (rank, ext), flush=True)
betest.check(0 < npts < 20 * 16 * 10, "rank %d phantom piece has %d points: not distributed" % (rank, npts))
betest.check(img.GetPointData().GetArray("DWI") is not None and
             img.GetPointData().GetArray("DWI").GetNumberOfComponents() == 13, "DWI array missing in piece")
betest.check(img.GetFieldData().GetArray("BValues") is not None, "field data missing in piece")
ctrl.Barrier()
betest.finish()
