"""The real-data recipe (examples/real_data.py) on a data set simulated with DIPY
(examples/make_dipy_dataset.py: two bundles crossing at 70 degrees, multi-tensor signal,
Rician noise, FSL bvals/bvecs beside the NIfTI): the tracked bundles follow the simulated
axes (mean |tangent . axis| > 0.95 each) and lie on them (95% of the points within the bundle
radius + one voxel of the axis), each hull encloses its fibers (signed Fiber Distance), and
every image shows what its figure must show.

Mode "sh": the same from DIPY's own CSA ODF fit of that data (sh_dipy.nii.gz, descoteaux07
basis, fitted against the FSL bvecs) through SHImageReader instead of the DWI.
Mode "fod": from an MRtrix3 FOD of an oblique, det < 0 copy of the data set
(make_mrtrix_dataset.py: mrconvert -fslgrad, dwi2response fa, dwi2fod csd -> fod.mif) with
the reader's default MRtrix basis; the same FOD converted by mrconvert -strides -1,2,3,4 to
fod.nii.gz must read as the same coefficients at the same world points.
Mode "tracts": --tracts with tractograms written by other tools for that oblique copy: an
MRtrix tckgen SD_STREAM .tck (bundle 0) and a DIPY LocalTracking .trk saved by
dipy.io.streamline.save_trk (bundle 1); no modeling or tracking here.

Usage: pvpython test_real_data.py PYTHON [dwi|sh|fod|tracts]   (PYTHON: python3 with DIPY,
nibabel; fod and tracts also need MRtrix3 on PATH)
"""
import json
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
a = math.radians(70.0)
truth = {"axes": [[1, 0, 0], [math.cos(a), math.sin(a), 0]], "crossing": [0, 0, 0], "radius": 8.0,
         "seeds": [[-25, 0, 0, 5], [12, 30, 0, 5]]}
if mode in ("fod", "tracts"):
    import shutil
    need = ["mrconvert", "dwi2response", "dwi2fod"] + (["tckgen"] if mode == "tracts" else [])
    if not all(shutil.which(t) for t in need):
        print("MRtrix3 (%s) not on PATH: skipped" % ", ".join(need), flush=True)
        sys.exit(77)
    here = os.path.dirname(os.path.abspath(__file__))
    subprocess.check_call([python, os.path.join(here, "make_mrtrix_dataset.py"), data] +
                          (["--tracts"] if mode == "tracts" else []))
    data = os.path.join(data, "oblique")
    with open(os.path.join(data, "truth.json")) as f:
        truth = json.load(f)
for p in os.listdir(out) if os.path.isdir(out) else []:
    if p.startswith("real_"):
        os.remove(os.path.join(out, p))
os.environ["BE_PLUGIN"] = betest.PLUGIN
seeds = ["--seed%d=%s" % (i, ",".join("%g" % v for v in s)) for i, s in enumerate(truth["seeds"])]
source = {"dwi": ["--dwi", os.path.join(data, "dwi.nii.gz")] + seeds,
          "sh": ["--sh", os.path.join(data, "sh_dipy.nii.gz"), "--basis=DIPY descoteaux07"] + seeds,
          "fod": ["--sh", os.path.join(data, "fod.mif")] + seeds,
          "tracts": ["--tracts", os.path.join(data, "bundle0.tck"), os.path.join(data, "bundle1.trk")]}
sys.argv = ["real_data.py", out] + source[mode]
recipe = runpy.run_path(os.path.join(root, "examples", "real_data.py"), run_name="__main__")

crossing = np.array(truth["crossing"], float)
for name, axis, dname in zip(("Bundle0", "Bundle1"), truth["axes"], ("Distance0", "Distance1")):
    axis = np.array(axis, float)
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
        dots.extend(np.abs(seg @ axis) / np.maximum(n, 1e-12))
        lengths.append(n.sum())
    m = float(np.mean(dots))
    rel = pts - crossing
    off_axis = np.linalg.norm(rel - np.outer(rel @ axis, axis), axis=1)
    near = float((off_axis <= truth["radius"] + 2.0).mean())
    d = vtk_to_numpy(servermanager.Fetch(FindSource(dname)).GetPointData().GetArray("HullDistance"))
    inside = float((d <= 0.5).mean())
    print("%s: %d fibers, median length %.1f mm, mean |tangent . axis| %.3f, %.3f of the points "
          "within %.0f mm of the axis, %.3f inside the hull (max distance %.2f mm)" % (
              name, len(lengths), float(np.median(lengths)), m, near, truth["radius"] + 2.0,
              inside, float(d.max())), flush=True)
    betest.check(len(lengths) >= 50, "%s: only %d fibers" % (name, len(lengths)))
    betest.check(m > 0.95, "%s does not follow its simulated axis (%.3f)" % (name, m))
    betest.check(np.median(lengths) > 40, "%s: fibers stop early" % name)
    betest.check(near > 0.95, "%s is not on its simulated axis (%.3f near it)" % (name, near))
    betest.check(inside > 0.98, "%s: the hull leaves %.3f of the fiber points outside" % (name, 1 - inside))

if mode == "fod":
    SHImageReader = recipe["SHImageReader"]   # the plugin's proxy, loaded by the recipe
    imgs = [servermanager.Fetch(SHImageReader(FileNames=[os.path.join(data, f)])) for f in ("fod.mif", "fod.nii.gz")]
    sh = [vtk_to_numpy(i.GetPointData().GetArray("SH")) for i in imgs]
    def vtk_affine(im):   # VTK point index -> world, from the image's own geometry
        m = np.eye(4)
        d = np.array([im.GetDirectionMatrix().GetElement(r, c) for r in range(3) for c in range(3)]).reshape(3, 3)
        m[:3, :3] = d @ np.diag(im.GetSpacing())
        m[:3, 3] = im.GetOrigin()
        return m
    aff = [vtk_affine(i) for i in imgs]
    dims = imgs[0].GetDimensions()
    ijk = np.stack(np.meshgrid(*[np.arange(n) for n in dims], indexing="ij"), -1).reshape(-1, 3)
    ijk = ijk[np.lexsort((ijk[:, 0], ijk[:, 1], ijk[:, 2]))]   # VTK point order: i fastest
    world = ijk @ aff[0][:3, :3].T + aff[0][:3, 3]
    other = np.linalg.solve(aff[1][:3, :3], (world - aff[1][:3, 3]).T).T
    on_grid = float(np.abs(other - np.round(other)).max())
    o = np.round(other).astype(int)
    d1 = imgs[1].GetDimensions()
    err = float(np.abs(sh[0] - sh[1][o[:, 0] + d1[0] * (o[:, 1] + d1[1] * o[:, 2])]).max())
    print("fod.mif vs mrconvert's fod.nii.gz at the same world points: max |SH difference| %.2e "
          "(max |SH| %.2f), grid offset %.1e voxels" % (err, float(np.abs(sh[0]).max()), on_grid), flush=True)
    betest.check(on_grid < 1e-3 and err < 1e-5, "fod.mif and fod.nii.gz read differently")

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
EXPECT = {
    "real_codings_direction": {"axis0": 0.05, "hull": 0.05},   # bundle 0 in its direction color
    "real_codings_ismi": {"red": 0.01, "yellow": 0.01, "hull": 0.05},
    "real_codings_distance": {"red": 0.01, "hull": 0.05},
    "real_intersection": {"axis1": 0.02, "hull": 0.03, "lightblue": 0.0005},  # bundle 1 likewise
    "real_distance": {"red": 0.005, "white": 0.005, "hull": 0.02},
}
from test_example_classes import classes


def direction_classes(img):
    """Pixels lit in a bundle's direction color: RGB = |axis| (the Direction coding), within
    8 degrees of it, so the check holds for oblique axes too."""
    n = np.linalg.norm(img, axis=2)
    out = {}
    for i, axis in enumerate(truth["axes"]):
        e = np.abs(np.array(axis, float)) / np.linalg.norm(axis)
        out["axis%d" % i] = (n > 120) & ((img @ e) > math.cos(math.radians(8.0)) * np.maximum(n, 1e-9))
    return out


if mode == "tracts":   # ISMI comes from the model: no such figure from tractograms alone
    betest.check(not os.path.exists(os.path.join(out, "real_codings_ismi.png")), "an ISMI figure from tractograms")
    del EXPECT["real_codings_ismi"]
for key, want in EXPECT.items():
    path = os.path.join(out, key + ".png")
    betest.check(os.path.exists(path), "no %s" % path)
    if not os.path.exists(path):
        continue
    img = betest.read_png(path)[..., :3]
    fr = {k: float(v.mean()) for k, v in list(classes(img).items()) + list(direction_classes(img).items())}
    print(key, " ".join("%s %.4f" % kv for kv in fr.items()), flush=True)
    for k, minimum in want.items():
        betest.check(fr[k] >= minimum, "%s: %s covers %.4f < %.4f" % (key, k, fr[k], minimum))
betest.check(os.path.exists(os.path.join(out, "real.pvsm")), "no state file")
betest.finish()
