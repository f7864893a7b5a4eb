#!/usr/bin/python3
"""Writes the spherical-harmonic reference data read by Testing/Unit/TestSphericalHarmonics.cpp.

Run with the system interpreter (DIPY 1.6, nibabel) and MRtrix3 3.0.3 on PATH:

    /usr/bin/python3 Testing/Python/make_sh_reference.py [outdir]

outdir defaults to Testing/Data/sh next to this script. Everything is seeded, so re-running
reproduces the files up to the last printed digit of the external tools.

The C++ library is checked against the tools, never against this script's own formulas; the
closed-form checks below only exist so that a convention change in a future DIPY/MRtrix fails
loudly here instead of silently rewriting the reference.

Files (plain text, '#' comments, one row per line, whitespace separated):
  directions.txt            N x 3 unit vectors (x y z), the sample directions
  coefficients.txt          K x 45 random lmax-8 coefficient vectors (float32-exact values), used
                            as-is in each basis
  dipy_descoteaux07.txt     K x N  dipy sh_to_sf(basis_type='descoteaux07'), DIPY 1.6 default
                            (legacy=True)
  dipy_tournier07.txt       K x N  dipy sh_to_sf(basis_type='tournier07', legacy=False)
  mrtrix_sh2amp.txt         K x N  MRtrix3 `sh2amp` of the coefficients (float64 output)
  amplitudes.txt            K x N  a non-band-limited test function sampled on the directions
  dipy_descoteaux07_fit.txt K x 45 dipy sf_to_sh(amplitudes, descoteaux07, smooth=0.006)
  mrtrix_amp2sh.txt         K x 45 MRtrix3 `amp2sh -lmax 8` of the amplitudes (plain least squares,
                            float32 output)
"""
import os
import subprocess
import sys
import tempfile
import warnings

import nibabel as nib
import numpy as np

import dipy
from dipy.core.sphere import HemiSphere, Sphere, disperse_charges
from dipy.reconst.shm import sf_to_sh, sh_to_sf

LMAX = 8
NCOEF = (LMAX + 1) * (LMAX + 2) // 2
NDIRS = 50
NVEC = 5
SEED = 20240601


def run(cmd):
    subprocess.run(cmd, check=True)


def write_rows(path, rows, header, fmt):
    with open(path, "w") as f:
        for line in header.strip().splitlines():
            f.write("# " + line + "\n")
        for r in np.atleast_2d(rows):
            f.write(" ".join(fmt % v for v in r) + "\n")


def make_directions(rng):
    # Well-spread directions keep the unregularised amp2sh fit well conditioned, so its reference
    # is not dominated by float rounding; the poles and the x axis exercise sin(theta) = 0 and
    # phi = 0. Random signs: the even basis must not care which hemisphere a direction is on.
    v = rng.normal(size=(NDIRS - 3, 3))
    v /= np.linalg.norm(v, axis=1)[:, None]
    hemi, _ = disperse_charges(HemiSphere(xyz=v), 500)
    d = hemi.vertices * rng.choice([-1.0, 1.0], size=(NDIRS - 3, 1))
    d = np.vstack([[0, 0, 1], [0, 0, -1], [1, 0, 0], d])
    return d / np.linalg.norm(d, axis=1)[:, None]


def make_coefficients(rng):
    l = np.repeat(np.arange(0, LMAX + 1, 2), np.arange(0, LMAX + 1, 2) * 2 + 1)
    c = rng.normal(size=(NVEC, NCOEF)) / (1.0 + l)
    # float32-exact, since the C++ API and the NIfTI file given to MRtrix hold float32
    return c.astype(np.float32).astype(np.float64)


def test_function(dirs, rng):
    # Two-fibre-like lobes exp(-k (u.a)^2) style, not band-limited, so a fit is a real projection.
    out = []
    for _ in range(NVEC):
        a = rng.normal(size=3); a /= np.linalg.norm(a)
        b = rng.normal(size=3); b /= np.linalg.norm(b)
        f = np.exp(-4.0 * (1 - (dirs @ a) ** 2)) + 0.6 * np.exp(-7.0 * (1 - (dirs @ b) ** 2)) + 0.1
        out.append(f)
    return np.asarray(out).astype(np.float32).astype(np.float64)


def mrtrix_sh2amp(coefs, dirs, tmp):
    img = nib.Nifti1Image(coefs.reshape(NVEC, 1, 1, NCOEF).astype(np.float32), np.eye(4))
    nib.save(img, os.path.join(tmp, "sh.nii"))
    np.savetxt(os.path.join(tmp, "dirs.txt"), dirs, fmt="%.17g")
    run(["sh2amp", "-quiet", "-force", "-datatype", "float64",
         os.path.join(tmp, "sh.nii"), os.path.join(tmp, "dirs.txt"), os.path.join(tmp, "amp.nii")])
    xyz = np.asarray(nib.load(os.path.join(tmp, "amp.nii")).dataobj).reshape(NVEC, -1)
    # MRtrix [az el] direction files: el is the inclination from +z (a polar angle), not an
    # elevation above the xy plane. Recorded here because readers of dirgen output need it.
    az = np.arctan2(dirs[:, 1], dirs[:, 0])
    el = np.arccos(np.clip(dirs[:, 2], -1, 1))
    np.savetxt(os.path.join(tmp, "azel.txt"), np.c_[az, el], fmt="%.17g")
    run(["sh2amp", "-quiet", "-force", "-datatype", "float64",
         os.path.join(tmp, "sh.nii"), os.path.join(tmp, "azel.txt"), os.path.join(tmp, "amp2.nii")])
    azel = np.asarray(nib.load(os.path.join(tmp, "amp2.nii")).dataobj).reshape(NVEC, -1)
    assert np.allclose(xyz, azel, atol=1e-6), "MRtrix [az el] convention changed"
    return xyz


def mrtrix_amp2sh(amps, dirs, tmp):
    img = nib.Nifti1Image(amps.reshape(NVEC, 1, 1, NDIRS).astype(np.float32), np.eye(4))
    nib.save(img, os.path.join(tmp, "amp_in.nii"))
    np.savetxt(os.path.join(tmp, "dirs.txt"), dirs, fmt="%.17g")
    # amp2sh has no -datatype option: its output is float32 (fine for a 1e-5 comparison)
    run(["amp2sh", "-quiet", "-force", "-lmax", str(LMAX),
         "-directions", os.path.join(tmp, "dirs.txt"),
         os.path.join(tmp, "amp_in.nii"), os.path.join(tmp, "sh_out.nii")])
    return np.asarray(nib.load(os.path.join(tmp, "sh_out.nii")).dataobj).reshape(NVEC, NCOEF)


def closed_form_checks(dirs, mrtrix_eval, dipy_desc_eval):
    """Pins signs of the l=2 functions, incl. the Condon-Shortley phase (odd m)."""
    x, y, z = dirs.T
    k = np.sqrt(15 / np.pi)
    mr = {  # MRtrix index j = l(l+1)/2 + m, l = 2
        1: 0.5 * k * x * y,             # m=-2: sqrt2 Im Y_2^2
        2: -0.5 * k * y * z,            # m=-1: sqrt2 Im Y_2^1  (minus sign = Condon-Shortley)
        3: 0.25 * np.sqrt(5 / np.pi) * (3 * z * z - 1),
        4: -0.5 * k * x * z,            # m=+1: sqrt2 Re Y_2^1
        5: 0.25 * k * (x * x - y * y),  # m=+2: sqrt2 Re Y_2^2
    }
    for j, ref in mr.items():
        assert np.allclose(mrtrix_eval(j), ref, atol=1e-6), f"MRtrix j={j}"
        # descoteaux07 legacy: index (l, m) holds MRtrix's (l, -m)
        assert np.allclose(dipy_desc_eval(6 - j), ref, atol=1e-12), f"descoteaux07 j={6 - j}"
    assert np.allclose(mrtrix_eval(0), 0.5 / np.sqrt(np.pi), atol=1e-7)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    outdir = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "..", "Data", "sh")
    os.makedirs(outdir, exist_ok=True)
    warnings.simplefilter("ignore")  # DIPY 1.6 warns about its own legacy default

    rng = np.random.default_rng(SEED)
    dirs = make_directions(rng)
    coefs = make_coefficients(rng)
    amps = test_function(dirs, rng)
    sphere = Sphere(xyz=dirs)  # dipy: theta = polar angle from +z, phi = atan2(y, x)

    desc = sh_to_sf(coefs, sphere, sh_order=LMAX, basis_type="descoteaux07")
    tour = sh_to_sf(coefs, sphere, sh_order=LMAX, basis_type="tournier07", legacy=False)
    fit = sf_to_sh(amps, sphere, sh_order=LMAX, basis_type="descoteaux07", smooth=0.006)

    with tempfile.TemporaryDirectory() as tmp:
        mrtrix = mrtrix_sh2amp(coefs, dirs, tmp)
        amp2sh = mrtrix_amp2sh(amps, dirs, tmp)

        def mr_unit(j):
            e = np.zeros((NVEC, NCOEF)); e[0, j] = 1
            return mrtrix_sh2amp(e, dirs, tmp)[0]

        def desc_unit(j):
            e = np.zeros(NCOEF); e[j] = 1
            return sh_to_sf(e, sphere, sh_order=LMAX, basis_type="descoteaux07")

        closed_form_checks(dirs, mr_unit, desc_unit)

        # The conversion the C++ shConvert implements, checked tool against tool: mirroring
        # each band (l, m) -> (l, -m) turns descoteaux07 coefficients into MRtrix ones.
        perm = np.concatenate([l * (l + 1) // 2 - np.arange(-l, l + 1)
                               for l in range(0, LMAX + 1, 2)])
        converted = mrtrix_sh2amp(coefs[:, perm], dirs, tmp)
        assert np.abs(converted - desc).max() < 1e-6 * np.abs(desc).max(), "shConvert rule"

    # The documented identity DIPY tournier07 (legacy=False) == MRtrix3, checked on the numbers
    scale = np.abs(mrtrix).max()
    print("max |MRtrix - dipy tournier07| / max|f| =", np.abs(mrtrix - tour).max() / scale)
    # MRtrix evaluates in single precision internally (float64 output still shows ~3e-8)
    assert np.abs(mrtrix - tour).max() < 1e-6 * scale
    # MRtrix amp2sh vs DIPY tournier07 unregularised fit (same least-squares problem)
    tfit = sf_to_sh(amps, sphere, sh_order=LMAX, basis_type="tournier07", legacy=False, smooth=0)
    print("max |amp2sh - dipy tournier07 fit| =", np.abs(amp2sh - tfit).max())
    assert np.abs(amp2sh - tfit).max() < 1e-6 * np.abs(tfit).max()

    prov = (f"Generated by Testing/Python/make_sh_reference.py (seed {SEED}) with DIPY "
            f"{dipy.__version__}, nibabel {nib.__version__}, MRtrix3 sh2amp/amp2sh 3.0.3.\n")
    hdr = prov + "lmax 8, coefficient index j = l(l+1)/2 + m over even l."
    write_rows(os.path.join(outdir, "directions.txt"), dirs,
               prov + f"{NDIRS} unit directions x y z (dipy Sphere(xyz=...), MRtrix -directions)",
               "%.17g")
    write_rows(os.path.join(outdir, "coefficients.txt"), coefs,
               hdr + f"\n{NVEC} random coefficient vectors (float32-exact), one per row", "%.9g")
    write_rows(os.path.join(outdir, "dipy_descoteaux07.txt"), desc,
               hdr + "\nsh_to_sf(coefficients, sphere, 8, 'descoteaux07') [legacy=True default]",
               "%.17g")
    write_rows(os.path.join(outdir, "dipy_tournier07.txt"), tour,
               hdr + "\nsh_to_sf(coefficients, sphere, 8, 'tournier07', legacy=False)", "%.17g")
    write_rows(os.path.join(outdir, "mrtrix_sh2amp.txt"), mrtrix,
               hdr + "\nsh2amp -datatype float64 (coefficients as a 5x1x1x45 float32 NIfTI, "
               "identity affine; directions as x y z)", "%.17g")
    write_rows(os.path.join(outdir, "amplitudes.txt"), amps,
               prov + "non-band-limited test function on directions.txt (float32-exact), "
               "one row per vector", "%.9g")
    write_rows(os.path.join(outdir, "dipy_descoteaux07_fit.txt"), fit,
               hdr + "\nsf_to_sh(amplitudes, sphere, 8, 'descoteaux07', smooth=0.006): "
               "(B^T B + smooth diag(l^2 (l+1)^2))^-1 B^T", "%.17g")
    write_rows(os.path.join(outdir, "mrtrix_amp2sh.txt"), amp2sh,
               hdr + "\namp2sh -lmax 8 -directions directions.txt (amplitudes as float32 NIfTI; "
               "float32 output): unregularised least squares", "%.17g")
    print("wrote", os.path.abspath(outdir))


if __name__ == "__main__":
    main()
