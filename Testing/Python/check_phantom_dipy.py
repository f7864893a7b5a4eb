#!/usr/bin/python3
"""Independent check of the phantom's signal model against DIPY's multi-tensor simulator.

Usage: check_phantom_dipy.py EXPORT_DIR

EXPORT_DIR is what `beUnitTests --gtest_filter=Phantom.ExportForDipyCheck` writes with
BE_PHANTOM_EXPORT=EXPORT_DIR: one folder per phantom case (or a single case folder), each with
dims.txt, params.txt, signal.f32, bvals.txt, bvecs.txt (world directions), truedirs.f32,
fractions.f32 and mask.u8 (see TestPhantom.cpp). For a sample of voxels (every voxel with
two or more fibres plus a random sample of the rest) the noise-free signal is recomputed with
dipy.sims.voxel.multi_tensor from the exported ground truth alone: one tensor per present
bundle along its true direction with the configured eigenvalues and fractions, or one
isotropic tensor with backgroundDiffusivity outside the bundles. Exits 1 if the maximum
relative difference exceeds 1e-4 (float32 storage accounts for ~1e-7).
"""
import os
import sys

import numpy as np
from dipy.core.gradients import gradient_table
from dipy.sims.voxel import multi_tensor

TOLERANCE = 1e-4
RANDOM_SAMPLE = 1500


def read_params(path):
    params = {}
    with open(path) as f:
        for line in f:
            parts = line.split()
            if parts:
                params[parts[0]] = parts[1:]
    return params


def check_case(case_dir):
    nx, ny, nz, nvol = (int(v) for v in open(os.path.join(case_dir, "dims.txt")).read().split())
    nvox = nx * ny * nz
    params = read_params(os.path.join(case_dir, "params.txt"))
    if params.get("bvecsSpace", ["world"])[0] != "world":
        raise SystemExit(f"{case_dir}: expected world-space bvecs")
    s0 = float(params["S0"][0])
    evals = [float(v) for v in params["fiberEigenvalues"]]
    d_iso = float(params["backgroundDiffusivity"][0])

    signal = np.fromfile(os.path.join(case_dir, "signal.f32"), dtype="<f4").reshape(nvox, nvol)
    truedirs = np.fromfile(os.path.join(case_dir, "truedirs.f32"), dtype="<f4").reshape(nvox, 3, 3)
    fractions = np.fromfile(os.path.join(case_dir, "fractions.f32"), dtype="<f4").reshape(nvox, 3)
    mask = np.fromfile(os.path.join(case_dir, "mask.u8"), dtype=np.uint8)
    bvals = np.loadtxt(os.path.join(case_dir, "bvals.txt"), ndmin=1)
    bvecs = np.loadtxt(os.path.join(case_dir, "bvecs.txt"), ndmin=2).T
    if bvals.shape != (nvol,) or bvecs.shape != (nvol, 3) or mask.shape != (nvox,):
        raise SystemExit(f"{case_dir}: inconsistent export sizes")
    gtab = gradient_table(bvals, bvecs)

    count = np.array([bin(int(m)).count("1") for m in mask])
    rng = np.random.default_rng(0)
    multi = np.flatnonzero(count >= 2)
    rest = np.flatnonzero(count < 2)
    sample = np.concatenate([multi, rng.choice(rest, min(RANDOM_SAMPLE, rest.size), replace=False)])

    worst = 0.0
    worst_voxel = -1
    for v in sample:
        present = [b for b in range(3) if mask[v] & (1 << b)]
        if present:
            mevals = np.array([evals] * len(present))
            # Unit vectors rather than polar angles: no round trip through degrees. float32
            # storage leaves them off unit length by ~1e-7, so renormalise.
            sticks = np.array([truedirs[v, b] / np.linalg.norm(truedirs[v, b]) for b in present], dtype=float)
            fr = [100.0 * float(fractions[v, b]) for b in present]
        else:
            mevals = np.array([[d_iso, d_iso, d_iso]])
            sticks = np.array([[1.0, 0.0, 0.0]])
            fr = [100.0]
        expected, _ = multi_tensor(gtab, mevals, S0=s0, angles=sticks, fractions=fr, snr=None)
        rel = np.max(np.abs(signal[v] - expected) / np.abs(expected))
        if rel > worst:
            worst, worst_voxel = rel, v
    print(f"{os.path.basename(case_dir)}: {len(sample)} voxels ({multi.size} with 2+ fibres), "
          f"max relative difference {worst:.3g} (voxel {worst_voxel})")
    return worst


def main():
    if len(sys.argv) != 2:
        raise SystemExit(__doc__)
    root = sys.argv[1]
    if os.path.exists(os.path.join(root, "dims.txt")):
        cases = [root]
    else:
        cases = sorted(os.path.join(root, d) for d in os.listdir(root)
                       if os.path.exists(os.path.join(root, d, "dims.txt")))
    if not cases:
        raise SystemExit(f"no exported phantom under {root}")
    worst = max(check_case(c) for c in cases)
    if worst > TOLERANCE:
        print(f"FAIL: max relative difference {worst:.3g} > {TOLERANCE}")
        return 1
    print(f"OK: max relative difference {worst:.3g} <= {TOLERANCE}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
