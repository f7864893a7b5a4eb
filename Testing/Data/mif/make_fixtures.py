#!/usr/bin/python3
"""Writes the .mif fixtures of Testing/Unit/TestMifFormat.cpp with MRtrix3's own mrconvert
(3.0.3), from NIfTI files written by nibabel: a 4x3x2x5 ramp, value(i,j,k,v) = i + 10 j +
100 k + 1000 v at NIfTI voxel (i,j,k), volume v, under an oblique affine with det < 0
(affine.txt: 4x4 rows, NIfTI voxel -> world). MRtrix realigns the axes on import, so the
.mif's index order, transform and strides differ from the NIfTI's; the test maps each .mif
voxel to world and back to the NIfTI index to know the value it must hold.
  ramp_strides.mif     float32 LE, layout -0,+2,-1,+3 (mrconvert -strides -1,3,-2,4)
  ramp_int16.mif.gz    int16 BE with scaling (stored s, value = 1 + 0.5 s), gzip
Usage: python3 make_fixtures.py   (in this folder; needs nibabel and mrconvert)"""
import subprocess

import nibabel as nib
import numpy as np

i, j, k, v = np.meshgrid(np.arange(4), np.arange(3), np.arange(2), np.arange(5), indexing="ij")
ramp = (i + 10 * j + 100 * k + 1000 * v).astype(np.float32)
a = np.radians(25.0)
rot = np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]])
aff = np.eye(4)
aff[:3, :3] = rot @ np.diag([-2.0, 3.0, 4.0])
aff[:3, 3] = [10.0, -20.0, 5.0]
np.savetxt("affine.txt", aff, fmt="%.10g")
img = nib.Nifti1Image(ramp, aff)
img.set_sform(aff, 1)
img.set_qform(aff, 1)
nib.save(img, "/tmp/be_ramp.nii")
subprocess.run(["mrconvert", "-quiet", "-force", "/tmp/be_ramp.nii", "-strides", "-1,3,-2,4",
                "ramp_strides.mif"], check=True)
# int16 with a NIfTI slope/intercept: mrconvert keeps the type and writes "scaling: 1,0.5"
s = ((ramp - 1) / 0.5).astype(np.int16)
hdr = nib.Nifti1Header()
hdr.set_data_dtype(np.int16)
ii = nib.Nifti1Image(s, aff, hdr)
ii.header.set_slope_inter(0.5, 1.0)
ii.set_sform(aff, 1)
ii.set_qform(aff, 1)
nib.save(ii, "/tmp/be_ramp16.nii")
subprocess.run(["mrconvert", "-quiet", "-force", "/tmp/be_ramp16.nii", "-datatype", "int16be",
                "ramp_int16.mif.gz"], check=True)
