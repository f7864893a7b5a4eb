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

# Ghost voxels: a piece requested with one ghost level is widened by one voxel towards the other
# rank, those voxels are marked in vtkGhostType (point and cell arrays), and the HARDI model
# computed on the piece equals the model of the whole volume there, ghosts included - what a
# filter needing neighbours (tracking, Contour) relies on.
from vtkmodules.vtkCommonDataModel import vtkDataSetAttributes
# A fresh source: after a proxy UpdatePipeline() of piece r/2 without ghosts, ParaView 5.11 under
# MPI keeps answering later ghost requests of the same source with the unwidened extent (seen
# here, not in one process); a pipeline that asks for ghosts from the start gets them.
gsrc = HARDIPhantom(Dimensions=[20, 16, 10], NumberOfDirections=12)
model = HARDIModel(Input=gsrc, SHOrder=2)  # 12 directions: order 2
alg = model.GetClientSideObject()
alg.UpdatePiece(rank, nranks, 1)
piece = alg.GetOutputDataObject(0)
gext = piece.GetExtent()
ghost = piece.GetPointData().GetArray(vtkDataSetAttributes.GhostArrayName())
cghost = piece.GetCellData().GetArray(vtkDataSetAttributes.GhostArrayName())
print("rank %d: model piece with 1 ghost level, extent %s" % (rank, gext), flush=True)
betest.check(ghost is not None and cghost is not None, "rank %d: no vtkGhostType point/cell arrays" % rank)
whole_src = HARDIPhantom(Dimensions=[20, 16, 10], NumberOfDirections=12)
whole_model = HARDIModel(Input=whole_src, SHOrder=2)
walg = whole_model.GetClientSideObject()
walg.UpdatePiece(0, 1, 0)
whole = walg.GetOutputDataObject(0)
betest.check(whole.GetExtent() == (0, 19, 0, 15, 0, 9), "whole model extent %s" % (whole.GetExtent(),))
if ghost is not None:
    g = vtk_to_numpy(ghost).reshape(gext[5] - gext[4] + 1, gext[3] - gext[2] + 1, gext[1] - gext[0] + 1)
    marked = int((g & vtkDataSetAttributes.DUPLICATEPOINT).astype(bool).sum())
    # The split runs along one axis; the ghost layer is one voxel thick on the inner side.
    widened = [a for a in range(3) if (gext[2 * a], gext[2 * a + 1]) != ((0, 19, 0, 15, 0, 9)[2 * a], (0, 19, 0, 15, 0, 9)[2 * a + 1])]
    betest.check(len(widened) == 1, "rank %d: expected a split along one axis, extent %s" % (rank, gext))
    if len(widened) == 1:
        a = widened[0]
        layer = g.size // (gext[2 * a + 1] - gext[2 * a] + 1)
        betest.check(marked == layer, "rank %d: %d ghost points, expected one layer of %d" % (rank, marked, layer))
    for name in ("GFA", "Peaks", "ISMI"):
        local_v = vtk_to_numpy(piece.GetPointData().GetArray(name)).reshape(g.shape + (-1,))
        whole_v = vtk_to_numpy(whole.GetPointData().GetArray(name)).reshape(10, 16, 20, -1)
        ref = whole_v[gext[4]:gext[5] + 1, gext[2]:gext[3] + 1, gext[0]:gext[1] + 1]
        betest.check(np.array_equal(local_v, ref),
                     "rank %d: %s on the piece (ghosts included) differs from the whole-volume model" % (rank, name))
ctrl.Barrier()
betest.finish()
