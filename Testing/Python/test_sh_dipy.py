"""SHImageReader with Basis='DIPY descoteaux07': the output (MRtrix basis, world frame) is the
same function on the sphere as DIPY's coefficients in the FSL-bvec frame, for an oblique,
x-flipped affine. Reference values come from DIPY (sh_to_sf) and MRtrix's conventions."""
import os

import betest
import numpy as np
import nibabel as nib
from dipy.core.sphere import Sphere as DipySphere
from dipy.reconst.shm import sh_to_sf
from paraview.simple import *
from vtkmodules.util.numpy_support import vtk_to_numpy

betest.load_plugin(globals())
rng = np.random.default_rng(3)
out = os.path.join(betest.OUTPUT, "sh_dipy")
os.makedirs(out, exist_ok=True)

# Affine with positive determinant (FSL flips x there) and an oblique rotation.
c, s = np.cos(0.4), np.sin(0.4)
rot = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]]) @ np.array([[1, 0, 0], [0, np.cos(0.3), -np.sin(0.3)], [0, np.sin(0.3), np.cos(0.3)]])
aff = np.eye(4)
aff[:3, :3] = rot @ np.diag([2.0, 2.0, 2.5])
aff[:3, 3] = [-10, 5, 3]
lmax, ncoef = 8, 45
coef = rng.normal(size=(3, 2, 2, ncoef)).astype(np.float32)
path = os.path.join(out, "dipy_sh.nii.gz")
nib.save(nib.Nifti1Image(coef, aff), path)

r = SHImageReader(FileNames=[path], Basis="DIPY descoteaux07")
img = betest.fetch(r)
sh = vtk_to_numpy(img.GetPointData().GetArray("SH")).astype(np.float64)
betest.check(sh.shape == (12, ncoef), "SH shape %s" % (sh.shape,))

# Directions in world; the same directions in the FSL frame (x flipped when det > 0).
dw = rng.normal(size=(200, 3))
dw /= np.linalg.norm(dw, axis=1)[:, None]
R = aff[:3, :3] / np.linalg.norm(aff[:3, :3], axis=0)
F = np.diag([-1.0, 1, 1]) if np.linalg.det(R) > 0 else np.eye(3)
dfsl = (F @ R.T @ dw.T).T
with np.testing.suppress_warnings() as sup:
    sup.filter(DeprecationWarning)
    sup.filter(PendingDeprecationWarning)
    ref = sh_to_sf(coef.astype(np.float64), DipySphere(xyz=dfsl), sh_order=lmax, basis_type="descoteaux07")
    ours_vals = sh_to_sf(sh.reshape(2, 2, 3, ncoef).transpose(2, 1, 0, 3), DipySphere(xyz=dw), sh_order=lmax,
                         basis_type="tournier07", legacy=False)
# VTK point order is x fastest; nibabel array order is [i, j, k].
err = np.abs(ours_vals - ref).max() / np.abs(ref).max()
print("max relative difference DIPY descoteaux07 (FSL frame) vs ours (MRtrix basis, world): %.2e" % err)
betest.check(err < 1e-4, "SH conversion differs from DIPY: %.3e" % err)

# MRtrix basis files pass through unchanged.
r2 = SHImageReader(FileNames=[path], Basis="MRtrix")
sh2 = vtk_to_numpy(betest.fetch(r2).GetPointData().GetArray("SH"))
betest.check(np.allclose(sh2, coef.transpose(2, 1, 0, 3).reshape(-1, ncoef)), "MRtrix basis not passed through")
betest.finish()
