"""The real-data recipe (examples/real_data.py) on a data set simulated with DIPY
(examples/make_dipy_dataset.py: two bundles crossing at 70 degrees, multi-tensor signal,
Rician noise, FSL bvals/bvecs beside the NIfTI): the tracked bundles follow the simulated
axes (mean |tangent . axis| > 0.95 each), and every image shows what its figure must show.

Mode "sh": the same from DIPY's own CSA ODF fit of that data (sh_dipy.nii.gz, descoteaux07
basis, fitted against the FSL bvecs) through SHImageReader instead of the DWI.

Usage: pvpython test_real_data.py PYTHON [dwi|sh]   (PYTHON: a python3 with DIPY and nibabel)
"""
import math
import os
import runpy
import subprocess
import sys

import numpy as np

import betest
from paraview import servermanager
from paraview.simple import FindSource
from vtkmodules.util.numpy_support import vtk_to_numpy

python = sys.argv[1]
mode = sys.argv[2] if len(sys.argv) > 2 else "dwi"
root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
data = os.path.join(betest.OUTPUT, "dipy_dataset_" + mode)
out = os.path.join(betest.OUTPUT, "real_data_" + mode)
subprocess.check_call([python, os.path.join(root, "examples", "make_dipy_dataset.py"), data])
for p in os.listdir(out) if os.path.isdir(out) else []:
    if p.startswith("real_"):
        os.remove(os.path.join(out, p))
os.environ["BE_PLUGIN"] = betest.PLUGIN
source = (["--dwi", os.path.join(data, "dwi.nii.gz")] if mode == "dwi" else
          ["--sh", os.path.join(data, "sh_dipy.nii.gz"), "--basis=DIPY descoteaux07"])
sys.argv = ["real_data.py", out] + source + ["--seed0=-25,0,0,5", "--seed1=12,30,0,5"]
runpy.run_path(os.path.join(root, "examples", "real_data.py"), run_name="__main__")

a = math.radians(70.0)
for name, axis in (("Bundle0", [1, 0, 0]), ("Bundle1", [math.cos(a), math.sin(a), 0])):
    poly = servermanager.Fetch(FindSource(name))
    pts = vtk_to_numpy(poly.GetPoints().GetData()).astype(float)
    lines = poly.GetLines()
    conn = vtk_to_numpy(lines.GetConnectivityArray())
    offs = vtk_to_numpy(lines.GetOffsetsArray())
    dots, lengths = [], []
    for i in range(len(offs) - 1):
        p = pts[conn[offs[i]:offs[i + 1]]]
        seg = np.diff(p, axis=0)
        n = np.linalg.norm(seg, axis=1)
        dots.extend(np.abs(seg @ np.array(axis)) / np.maximum(n, 1e-12))
        lengths.append(n.sum())
    m = float(np.mean(dots))
    print("%s: %d fibers, median length %.1f mm, mean |tangent . axis| %.3f" % (
        name, len(lengths), float(np.median(lengths)), m), flush=True)
    betest.check(len(lengths) >= 50, "%s: only %d fibers" % (name, len(lengths)))
    betest.check(m > 0.95, "%s does not follow its simulated axis (%.3f)" % (name, m))
    betest.check(np.median(lengths) > 40, "%s: fibers stop early" % name)

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
EXPECT = {
    "real_codings_direction": {"red": 0.05, "hull": 0.05},
    "real_codings_ismi": {"red": 0.01, "yellow": 0.01, "hull": 0.05},
    "real_codings_distance": {"red": 0.01, "hull": 0.05},
    "real_intersection": {"green": 0.02, "hull": 0.03, "lightblue": 0.0005},
    "real_distance": {"red": 0.005, "white": 0.005, "hull": 0.02},
}
from test_example_classes import classes
for key, want in EXPECT.items():
    path = os.path.join(out, key + ".png")
    betest.check(os.path.exists(path), "no %s" % path)
    if not os.path.exists(path):
        continue
    img = betest.read_png(path)[..., :3]
    fr = {k: float(v.mean()) for k, v in classes(img).items()}
    print(key, " ".join("%s %.4f" % kv for kv in fr.items()), flush=True)
    for k, minimum in want.items():
        betest.check(fr[k] >= minimum, "%s: %s covers %.4f < %.4f" % (key, k, fr[k], minimum))
betest.check(os.path.exists(os.path.join(out, "real.pvsm")), "no state file")
betest.finish()
