#!/usr/bin/env pvpython
"""CSD peak error in the crossing voxels with and without HARDIModel's PeakOverlapFit, on the
crossing phantom's geometry with the signal simulated by DIPY's multi_tensor (as the "DIPY sim."
rows of check_tracking_scores.py: 40 x 40 x 20, 2 mm, 60 directions at b = 3000, fibre tensor
1.7/0.3/0.3 um^2/ms, Rician noise sigma = S0/SNR; one simulation per --draws noise seed), read
through DWIReader. Crossing voxels: both bundle fractions >= 0.3. Per case it prints, for the
maxima (PeakOverlapFit off) and the fit (on), over the crossing voxels:
- both: share with >= 2 peaks;
- pair: mean over the voxels with >= 2 peaks of the mean angle of the two truths to their own
  peak (the better of the two pairings of the first two peaks);
- near: mean over all crossing voxels and both truths of the angle to the nearest peak.

    pvpython Testing/Python/check_peak_overlap.py --plugin BUILD/lib/paraview-5.11/plugins/BundleExplorer/BundleExplorer.so
"""
import argparse
import os
import re
import subprocess
import tempfile

import numpy as np

ap = argparse.ArgumentParser()
ap.add_argument("--plugin", default=os.environ.get("BE_PLUGIN"))
ap.add_argument("--tmpdir", default=tempfile.gettempdir())
ap.add_argument("--angles", type=float, nargs="+", default=[45, 60, 90])
ap.add_argument("--snrs", type=float, nargs="+", default=[20, 30])
ap.add_argument("--draws", type=int, nargs="+", default=[45, 101, 103])
args = ap.parse_args()

from paraview.simple import *  # noqa: E402
from paraview import servermanager as sm  # noqa: E402
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402

if args.plugin:
    LoadPlugin(args.plugin, remote=False, ns=globals())
here = os.path.dirname(os.path.abspath(__file__))
# The simulation is check_tracking_scores.py's, so that both measure the same data.
SIM_CHILD = re.search(r'SIM_CHILD = r"""(.*?)"""', open(os.path.join(here, "check_tracking_scores.py")).read(),
                      re.S).group(1)
work = os.path.join(args.tmpdir, "check_peak_overlap")
os.makedirs(work, exist_ok=True)


def angles_deg(a, b):
    return np.degrees(np.arccos(np.clip(np.abs(np.sum(a * b, axis=-1)), 0, 1)))


print("| angle | SNR | draw | crossing voxels | both: maxima / fit | pair: maxima / fit | near: maxima / fit |")
print("|---|---|---|---|---|---|---|")
summary = {}
for angle in args.angles:
    geo = HARDIPhantom(CrossingAngle=angle, SNR=0, NumberOfDirections=60)
    img = sm.Fetch(geo)
    pd = img.GetPointData()
    dims, h, origin = img.GetDimensions(), img.GetSpacing()[0], np.array(img.GetOrigin())
    frac = vtk_to_numpy(pd.GetArray("Fractions"))
    true = vtk_to_numpy(pd.GetArray("TrueDirections")).reshape(-1, 3, 3)
    cross = (frac[:, 0] >= 0.3) & (frac[:, 1] >= 0.3)
    bvals = vtk_to_numpy(img.GetFieldData().GetArray("BValues")).astype(np.float64).ravel()
    bvecs = vtk_to_numpy(img.GetFieldData().GetArray("GradientDirections")).astype(np.float64).reshape(-1, 3)
    for snr in args.snrs:
        for draw in args.draws:
            d = os.path.join(work, "a%g_s%g_d%d" % (angle, snr, draw))
            os.makedirs(d, exist_ok=True)
            if not os.path.exists(os.path.join(d, "sim.nii.gz")):
                np.savez(os.path.join(d, "sim_in.npz"), dims=np.array(dims), h=h, origin=origin, bvals=bvals,
                         bvecs=bvecs, fractions=frac, directions=true.reshape(-1, 9))
                subprocess.run(["/usr/bin/python3", "-c", SIM_CHILD, d, str(snr), str(draw)], check=True)
            rd = DWIReader(FileNames=[os.path.join(d, "sim.nii.gz")], BValuesFile=os.path.join(d, "sim.bval"),
                           BVectorsFile=os.path.join(d, "sim.bvec"))
            row = []
            for fit in (0, 1):
                m = HARDIModel(Input=rd, Model="CSD", PeakOverlapFit=fit)
                out = sm.Fetch(m)
                peaks = vtk_to_numpy(out.GetPointData().GetArray("Peaks")).reshape(-1, 3, 3)[cross]
                t = true[cross][:, :2]
                norm = np.linalg.norm(peaks, axis=-1)
                npk = (norm > 0.5).sum(axis=1)
                two = npk >= 2
                e1 = 0.5 * (angles_deg(peaks[:, 0], t[:, 0]) + angles_deg(peaks[:, 1], t[:, 1]))
                e2 = 0.5 * (angles_deg(peaks[:, 0], t[:, 1]) + angles_deg(peaks[:, 1], t[:, 0]))
                pair = np.minimum(e1, e2)[two].mean()
                near = []
                for b in range(2):
                    a = np.stack([np.where(norm[:, q] > 0.5, angles_deg(peaks[:, q], t[:, b]), 90.0)
                                  for q in range(3)], axis=1)
                    near.append(a.min(axis=1))
                row.append((two.mean(), pair, np.mean(near)))
                Delete(m)
            Delete(rd)
            print("| %g° | %g | %d | %d | %.3f / %.3f | %.2f° / %.2f° | %.2f° / %.2f° |" % (
                angle, snr, draw, cross.sum(), row[0][0], row[1][0], row[0][1], row[1][1], row[0][2], row[1][2]),
                flush=True)
            summary.setdefault((angle, snr), []).append(row)
    Delete(geo)
print("\nmeans over the draws (pair: maxima -> fit; near: maxima -> fit):")
for (angle, snr), rows in summary.items():
    r = np.array(rows)
    print("  %g°, SNR %g: pair %.2f° -> %.2f°, near %.2f° -> %.2f°, both %.3f -> %.3f" % (
        angle, snr, r[:, 0, 1].mean(), r[:, 1, 1].mean(), r[:, 0, 2].mean(), r[:, 1, 2].mean(),
        r[:, 0, 0].mean(), r[:, 1, 0].mean()))
