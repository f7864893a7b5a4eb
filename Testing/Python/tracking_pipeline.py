"""The pipelines shared by the tracking tests: the phantom, HARDI Model and Fiber Tracking from a
seed sphere inside bundle 0 (along x). truth=True tracks the ground-truth directions instead."""
import os

import numpy as np


def make(ns, truth=False, snr=30):
    ph = ns["HARDIPhantom"](Dimensions=[40, 40, 16], CrossingAngle=90, SNR=0 if truth else snr,
                            NumberOfDirections=60)
    if truth:
        src, peaks = ph, "TrueDirections"
    else:
        src, peaks = ns["HARDIModel"](Input=ph), "Peaks"
    tr = ns["FiberTracking"](Input=src, PeaksArrayName=peaks, SeedType="Sphere",
                             SeedCenter=[-24.0, 0.0, 0.0], SeedRadius=5.0, SeedsPerVoxel=2,
                             StepSize=0.5, MinLength=5.0)
    return ph, tr


def arrays(pd):
    """Points, offsets and seed ids of a fiber polydata as numpy arrays."""
    from vtkmodules.util.numpy_support import vtk_to_numpy
    if pd is None or pd.GetNumberOfPoints() == 0:
        return np.zeros((0, 3), np.float32), np.zeros(1, np.int64), np.zeros(0, np.int64)
    pts = vtk_to_numpy(pd.GetPoints().GetData()).copy()
    off = vtk_to_numpy(pd.GetLines().GetOffsetsArray()).astype(np.int64).copy()
    seed = vtk_to_numpy(pd.GetCellData().GetArray("SeedId")).astype(np.int64).copy()
    return pts, off, seed


def reference_path(out):
    return os.path.join(out, "tracking_reference.npz")
