#!/usr/bin/python3
"""Writes a small DWI data set simulated with DIPY (not with this project's phantom), for the
real-data recipe (examples/real_data.py) and its test: two straight bundles of radius 8 mm
crossing at 70 degrees in the axial plane, multi-tensor signal (dipy.sims.voxel.multi_tensor,
eigenvalues 1.7e-3/0.3e-3/0.3e-3, CSF-like isotropic background), b=3000 s/mm^2 with 64
directions + 2 b0, Rician noise SNR 30, 2 mm voxels, an affine with the origin off centre.

Usage: python3 examples/make_dipy_dataset.py OUTDIR
    -> OUTDIR/dwi.nii.gz, OUTDIR/dwi.bval, OUTDIR/dwi.bvec (FSL conventions), and
       OUTDIR/sh_dipy.nii.gz: DIPY's own CSA ODF fit of it (order 6, descoteaux07 basis)
"""
import os
import sys

import nibabel as nib
import numpy as np
from dipy.core.gradients import gradient_table
from dipy.core.sphere import disperse_charges, HemiSphere
from dipy.sims.voxel import multi_tensor

out = sys.argv[1]
os.makedirs(out, exist_ok=True)
rng = np.random.default_rng(7)

# 64 well-spread directions (electrostatic repulsion), two b0
theta = np.pi * rng.random(64)
phi = 2 * np.pi * rng.random(64)
hemi, _ = disperse_charges(HemiSphere(theta=theta, phi=phi), 5000)
bvecs = np.vstack([[0, 0, 0], [0, 0, 0], hemi.vertices])
bvals = np.array([0, 0] + [3000] * 64, float)
gtab = gradient_table(bvals, bvecs)

dims = (40, 40, 12)
vox = 2.0
affine = np.diag([vox, vox, vox, 1.0])
affine[:3, 3] = [-39.0, -41.0, -11.0]    # world (mm) = affine @ voxel index
ijk = np.stack(np.meshgrid(*[np.arange(n) for n in dims], indexing="ij"), -1).reshape(-1, 3)
world = ijk * vox + affine[:3, 3]

angle = np.radians(70.0)
axes = [np.array([1.0, 0, 0]), np.array([np.cos(angle), np.sin(angle), 0])]
radius = 8.0
inside = [np.linalg.norm(world - np.outer(world @ a, a), axis=1) <= radius for a in axes]

evals = np.array([1.7e-3, 0.3e-3, 0.3e-3])
iso = np.array([2.0e-3] * 3)
signal = np.empty((len(world), len(bvals)), np.float32)
cache = {}
for v in range(len(world)):
    key = (bool(inside[0][v]), bool(inside[1][v]))
    if key not in cache:
        present = [a for a, k in zip(axes, key) if k]
        if present:
            mevals = np.array([evals] * len(present))
            sticks = np.array(present)
            fr = [100.0 / len(present)] * len(present)
        else:
            mevals, sticks, fr = np.array([iso]), np.array([[1.0, 0, 0]]), [100.0]
        cache[key], _ = multi_tensor(gtab, mevals, S0=1000.0, angles=sticks, fractions=fr,
                                     snr=None)
    signal[v] = cache[key]
sigma = 1000.0 / 30.0
noisy = np.sqrt((signal + rng.normal(0, sigma, signal.shape)) ** 2 +
                rng.normal(0, sigma, signal.shape) ** 2).astype(np.float32)
img = nib.Nifti1Image(noisy.reshape(dims + (len(bvals),)), affine)
img.set_sform(affine, code=1)
img.set_qform(affine, code=1)
nib.save(img, os.path.join(out, "dwi.nii.gz"))
# FSL bvecs are in image (voxel) axes, x flipped for a positive-determinant affine
fsl = bvecs.copy()
fsl[:, 0] *= -1
np.savetxt(os.path.join(out, "dwi.bval"), bvals[None], fmt="%g")
np.savetxt(os.path.join(out, "dwi.bvec"), fsl.T, fmt="%.6f")
# As a DIPY user would: read the FSL files back, fit DIPY's CSA ODF (order 6, descoteaux07
# basis) and save its coefficients: an SH image from outside this project.
from dipy.io.gradients import read_bvals_bvecs
from dipy.reconst.shm import CsaOdfModel
fb, fv = read_bvals_bvecs(os.path.join(out, "dwi.bval"), os.path.join(out, "dwi.bvec"))
fit = CsaOdfModel(gradient_table(fb, fv), 6).fit(noisy.reshape(dims + (len(bvals),)))
nib.save(nib.Nifti1Image(fit.shm_coeff.astype(np.float32), affine), os.path.join(out, "sh_dipy.nii.gz"))
print("wrote %s/dwi.nii.gz (%s, %d volumes), dwi.bval, dwi.bvec, sh_dipy.nii.gz; bundle 0 along x, bundle 1 "
      "at 70 degrees, crossing at world (0, 0, 0)" % (out, dims, len(bvals)))
