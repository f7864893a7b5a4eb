#!/usr/bin/python3
"""Writes a fixture for the GradientTable.MatchesMRtrix unit test: what MRtrix3 makes of FSL
bvecs on images with awkward affines.

Usage: check_fslgrad_mrtrix.py OUTDIR

For each case a small 4D NIfTI (nibabel) with an oblique, anisotropic, axis-permuting affine
is written with a random gradient table (bvals + bvecs in FSL layout), imported with
`mrconvert dwi.nii.gz -fslgrad bvecs bvals dwi.mif`, and `mrinfo dwi.mif -dwgrad` (the
scanner-space table MRtrix derives) is saved. Files per case: affine.txt (4x4 voxel-to-world
as stored in the file, one row per line), bvals, bvecs, mrtrix_dwgrad.txt (gx gy gz b).

  OUTDIR/         det(affine) < 0: a flip plus an oblique rotation (FSL's radiological case)
  OUTDIR/posdet/  det(affine) > 0: oblique rotation, no flip (FSL negates x)

The test then checks be::fslToWorld against MRtrix's directions to 1e-5. Needs mrtrix3
(mrconvert, mrinfo) on PATH and python3-nibabel.
"""
import os
import shutil
import subprocess
import sys

import nibabel as nib
import numpy as np


def rotation(axis, angle):
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * k @ k


def write_case(outdir, linear, seed):
    os.makedirs(outdir, exist_ok=True)
    rng = np.random.default_rng(seed)
    nvol = 14
    bvals = np.array([0, 1000, 1000, 2000, 0] + [3000] * (nvol - 5), dtype=float)
    bvecs = rng.normal(size=(nvol, 3))
    bvecs /= np.linalg.norm(bvecs, axis=1, keepdims=True)
    bvecs[bvals == 0] = 0
    # The standard axes as well, so a sign error cannot hide in a random mix.
    bvecs[1:4] = np.eye(3)

    affine = np.eye(4)
    affine[:3, :3] = linear
    affine[:3, 3] = [-30.5, 12.25, 7.0]
    img = nib.Nifti1Image(rng.random((4, 5, 3, nvol)).astype(np.float32), affine)
    img.set_sform(affine, code=1)
    img.set_qform(affine, code=1)
    path = os.path.join(outdir, "dwi.nii.gz")
    nib.save(img, path)
    # Use the affine as stored (float32 rounding), which is what MRtrix reads.
    stored = nib.load(path).get_sform()
    np.savetxt(os.path.join(outdir, "affine.txt"), stored, fmt="%.17g")

    with open(os.path.join(outdir, "bvals"), "w") as f:
        f.write(" ".join(f"{b:g}" for b in bvals) + "\n")
    with open(os.path.join(outdir, "bvecs"), "w") as f:
        for c in range(3):
            f.write(" ".join(f"{v:.17g}" for v in bvecs[:, c]) + "\n")

    mif = os.path.join(outdir, "dwi.mif")
    subprocess.run(["mrconvert", "-quiet", "-force", path, "-fslgrad", os.path.join(outdir, "bvecs"),
                    os.path.join(outdir, "bvals"), mif], check=True)
    out = subprocess.run(["mrinfo", "-quiet", mif, "-dwgrad"], check=True, capture_output=True, text=True).stdout
    rows = [line.split() for line in out.splitlines() if line.strip()]
    if len(rows) != nvol or any(len(r) != 4 for r in rows):
        raise SystemExit(f"unexpected mrinfo -dwgrad output:\n{out}")
    with open(os.path.join(outdir, "mrtrix_dwgrad.txt"), "w") as f:
        f.write(out)
    os.remove(mif)
    return np.linalg.det(stored[:3, :3])


def main():
    if len(sys.argv) != 2:
        raise SystemExit(__doc__)
    for tool in ("mrconvert", "mrinfo"):
        if shutil.which(tool) is None:
            raise SystemExit(f"{tool} not found (Debian package mrtrix3)")
    outdir = sys.argv[1]
    oblique = rotation([0.3, -0.5, 1.0], 0.35)
    # Voxel axes that are roughly (-y, z, x) in the world: a sagittal-like acquisition, so
    # MRtrix also permutes the axes on load, and y is flipped: det < 0.
    permute_flip = np.array([[0, 0, 1], [-1, 0, 0], [0, 1, 0]], float)
    det_neg = write_case(outdir, oblique @ permute_flip @ np.diag([2.0, 2.5, 3.0]), seed=1)
    # Coronal-like axes (x, z, -y), no flip overall: det > 0.
    permute = np.array([[1, 0, 0], [0, 0, -1], [0, 1, 0]], float)
    det_pos = write_case(os.path.join(outdir, "posdet"), rotation([1, 1, 0.2], -0.25) @ permute @ np.diag([1.8, 1.8, 4.0]), seed=2)
    if not (det_neg < 0 < det_pos):
        raise SystemExit("fixture construction error: determinant signs")
    print(f"wrote MRtrix fslgrad fixture to {outdir} (det {det_neg:.3g} and {det_pos:.3g})")


if __name__ == "__main__":
    main()
