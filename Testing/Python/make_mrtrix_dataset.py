#!/usr/bin/python3
"""Inputs for the real-data recipe's MRtrix and tractogram routes, made by tools outside this
project from the DIPY-simulated data set (examples/make_dipy_dataset.py DIR):

1. DIR/oblique/dwi.nii.gz: the same voxels under an oblique affine with a negative determinant
   (stored left-to-right flipped, as scanners usually store images, then rotated 30 degrees
   about z and 20 about x), FSL bvecs rewritten for it (FSL flips x only when det > 0), so
   conventions that only look right on a diagonal affine fail here.
2. MRtrix3 as a user runs it: mrconvert -fslgrad -> dwi.mif, dwi2response fa, dwi2fod csd ->
   fod.mif, and mrconvert -strides -1,2,3,4 fod.mif fod.nii.gz (a NIfTI stored x-reversed).
3. With --tracts: bundle0.tck from MRtrix tckgen (SD_STREAM on fod.mif, seed sphere 0) and
   bundle1.trk from DIPY LocalTracking (CSA peaks, seed sphere 1) saved with
   dipy.io.streamline.save_trk (nibabel's TrackVis writer).

DIR/oblique/truth.json: world (RAS mm) bundle axes, seed spheres and the crossing point.
Usage: python3 make_mrtrix_dataset.py DIR [--tracts]     (DIR holds make_dipy_dataset's files)
"""
import json
import os
import subprocess
import sys

import nibabel as nib
import numpy as np

src = sys.argv[1]
tracts = "--tracts" in sys.argv[2:]
out = os.path.join(src, "oblique")
os.makedirs(out, exist_ok=True)


def P(name):
    return os.path.join(out, name)


def mr(*cmd):
    # options last: dwi2response (a Python script) takes them only after its algorithm
    subprocess.run(list(cmd) + ["-quiet", "-force", "-nthreads", "2"], check=True)


def rot(axis, deg):
    a = np.radians(deg)
    c, s = np.cos(a), np.sin(a)
    i, j = [k for k in range(3) if k != axis]
    m = np.eye(3)
    m[i, i], m[i, j], m[j, i], m[j, j] = c, -s, s, c
    return m


img = nib.load(os.path.join(src, "dwi.nii.gz"))
a0 = img.affine
# new world = M @ old world, M a rotation times an x mirror: voxel data untouched
M = rot(2, 30.0) @ rot(0, 20.0) @ np.diag([-1.0, 1.0, 1.0])
aff = np.eye(4)
aff[:3, :3] = M @ a0[:3, :3]
aff[:3, 3] = M @ a0[:3, 3]
assert np.linalg.det(aff[:3, :3]) < 0
new = nib.Nifti1Image(np.asarray(img.dataobj), aff)
new.set_sform(aff, code=1)
new.set_qform(aff, code=1)
nib.save(new, P("dwi.nii.gz"))
# make_dipy_dataset's bvecs are FSL's for a det > 0 affine (x flipped against the voxel axes);
# for det < 0 FSL does not flip, so the voxel-axis directions are written as they are
bvec = np.loadtxt(os.path.join(src, "dwi.bvec"))
bvec[0] *= -1
np.savetxt(P("dwi.bvec"), bvec, fmt="%.6f")
with open(os.path.join(src, "dwi.bval")) as f, open(P("dwi.bval"), "w") as g:
    g.write(f.read())

ang = np.radians(70.0)
truth = {
    "axes": [list(M @ [1.0, 0, 0]), list(M @ [np.cos(ang), np.sin(ang), 0])],
    "seeds": [list(M @ [-25.0, 0, 0]) + [5.0], list(M @ [12.0, 30.0, 0]) + [5.0]],
    "crossing": [0.0, 0.0, 0.0],
    "radius": 8.0,
}
with open(P("truth.json"), "w") as f:
    json.dump(truth, f, indent=1)

mr("mrconvert", P("dwi.nii.gz"), "-fslgrad", P("dwi.bvec"), P("dwi.bval"), P("dwi.mif"))
mr("dwi2response", "fa", P("dwi.mif"), P("response.txt"), "-scratch", P("dwi2response-tmp"))
mr("dwi2fod", "csd", P("dwi.mif"), P("response.txt"), P("fod.mif"))
mr("mrconvert", P("fod.mif"), "-strides", "-1,2,3,4", P("fod.nii.gz"))
print("wrote %s: dwi.nii.gz/.bval/.bvec (oblique, det < 0), dwi.mif, fod.mif, fod.nii.gz, truth.json"
      % out, flush=True)
if not tracts:
    sys.exit(0)

s0 = truth["seeds"][0]
mr("tckgen", P("fod.mif"), P("bundle0.tck"), "-algorithm", "SD_STREAM",
   "-seed_sphere", ",".join("%g" % v for v in s0), "-select", "150", "-cutoff", "0.1")

from dipy.core.gradients import gradient_table
from dipy.data import default_sphere
from dipy.direction import peaks_from_model
from dipy.io.gradients import read_bvals_bvecs
from dipy.io.stateful_tractogram import Space, StatefulTractogram
from dipy.io.streamline import save_trk
from dipy.reconst.shm import CsaOdfModel
from dipy.tracking import utils
from dipy.tracking.local_tracking import LocalTracking
from dipy.tracking.stopping_criterion import ThresholdStoppingCriterion
from dipy.tracking.streamline import Streamlines

data = np.asarray(new.dataobj)
# DIPY takes bvecs in voxel axes: true of FSL's files for a det < 0 image like this one
gtab = gradient_table(*read_bvals_bvecs(P("dwi.bval"), P("dwi.bvec")))
pk = peaks_from_model(CsaOdfModel(gtab, 6), data, default_sphere, relative_peak_threshold=0.5,
                      min_separation_angle=25, npeaks=3)
ijk = np.stack(np.meshgrid(*[np.arange(n) for n in data.shape[:3]], indexing="ij"), -1)
world = ijk @ aff[:3, :3].T + aff[:3, 3]
s1 = np.array(truth["seeds"][1])
seed_mask = np.linalg.norm(world - s1[:3], axis=-1) <= s1[3]
seeds = utils.seeds_from_mask(seed_mask, aff, density=2)
sc = ThresholdStoppingCriterion(pk.gfa, 0.1)
sl = Streamlines(LocalTracking(pk, sc, seeds, aff, step_size=0.5))
save_trk(StatefulTractogram(sl, new, Space.RASMM), P("bundle1.trk"), bbox_valid_check=False)
print("wrote bundle0.tck (MRtrix tckgen SD_STREAM) and bundle1.trk (DIPY LocalTracking, %d "
      "streamlines)" % len(sl), flush=True)
