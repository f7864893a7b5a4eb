#!/usr/bin/python3
"""The HARDI model (be::HARDIModel) against DIPY 1.6 on the same phantom data.

Usage: check_hardi_dipy.py EXPORT_DIR

EXPORT_DIR is what `export_hardi EXPORT_DIR` writes: one folder per case (crossing phantom,
b = 3000, 60 directions + 1 b0; 90 degrees at SNR 10, 20, 30 and 60 degrees at SNR 30) with
the signal, gradients, ground truth, the hemisphere mesh the model used and the model's
outputs (see Testing/Unit/export_hardi.cpp). For each case DIPY runs
CsaOdfModel(gtab, sh_order, smooth=lambda) on the whole volume and peaks_from_model(...) with
the same sphere (vertices and edges as exported), relative_peak_threshold, min_separation_angle
and npeaks on the fibre voxels, and these are checked:

  SH         our coefficients (MRtrix basis) == DIPY's (descoteaux07: (l, m) <-> (l, -m)),
             max abs difference <= 1e-4
  GFA        vs CsaOdfFit.gfa over all voxels: Pearson r >= 0.99, median |diff| <= 0.02
  peaks      single-fibre voxels: median angle between our first peak and DIPY's <= 2 deg;
             crossing voxels (2 fibres): same number of peaks in >= 95%
  discrete   our peaks with refinePeaks = false vs DIPY's: same count and first direction in
             >= 99% of fibre voxels (the search itself is DIPY's)
  ISMI       vs ground truth (0 outside the bundles, 1 one bundle, 2 two), all voxels:
             >= 95% right at SNR 30; the accuracy at SNR 10 and 20 is printed

Also printed, not checked: angles to the true fibre directions for both, DIPY with its own
default_sphere (362 vertices), GFA of DIPY's sampled ODF (peaks_from_model's gfa).
Exits 1 if any check fails.
"""
import os
import sys

import numpy as np
from dipy.core.gradients import gradient_table
from dipy.core.sphere import Sphere
from dipy.data import default_sphere
from dipy.direction.peaks import peaks_from_model
from dipy.reconst.shm import CsaOdfModel

GFA_MIN_R = 0.99
GFA_MAX_MEDIAN_DIFF = 0.02
PEAK_MAX_MEDIAN_DEG = 2.0
CROSSING_MIN_SAME_COUNT = 0.95
DISCRETE_MIN_AGREEMENT = 0.99
ISMI_MIN_ACCURACY_SNR30 = 0.95
SH_MAX_DIFF = 1e-4


def read_params(path):
    params = {}
    with open(path) as f:
        for line in f:
            parts = line.split()
            if parts:
                params[parts[0]] = parts[1:]
    return params


def axial_angle_deg(a, b):
    a = np.asarray(a, dtype=float)  # float32 rounding alone would be ~0.03 degrees near 0
    b = np.asarray(b, dtype=float)
    na = np.linalg.norm(a, axis=-1)
    nb = np.linalg.norm(b, axis=-1)
    c = np.abs((a * b).sum(-1)) / np.maximum(na * nb, 1e-30)
    return np.degrees(np.arccos(np.clip(c, 0.0, 1.0)))


def mrtrix_from_descoteaux(order):
    """Column index into a descoteaux07 (legacy) vector for each MRtrix coefficient."""
    return [l * (l + 1) // 2 - m for l in range(0, order + 1, 2) for m in range(-l, l + 1)]


def check_case(case):
    name = os.path.basename(case)
    nx, ny, nz, nvol = (int(v) for v in open(os.path.join(case, "dims.txt")).read().split())
    nvox = nx * ny * nz
    p = read_params(os.path.join(case, "params.txt"))
    order = int(p["shOrder"][0])
    lam = float(p["lambda"][0])
    rel = float(p["relativePeakThreshold"][0])
    minsep = float(p["minSeparationAngle"][0])
    npeaks = int(p["maxPeaks"][0])
    snr = float(p["snr"][0])
    ncoef = (order + 1) * (order + 2) // 2

    def raw(fname, dtype, *shape):
        return np.fromfile(os.path.join(case, fname), dtype=dtype).reshape(nvox, *shape) if shape else \
            np.fromfile(os.path.join(case, fname), dtype=dtype)

    signal = raw("signal.f32", "<f4", nvol)
    fibres = raw("fibercount.u8", np.uint8)
    truedirs = raw("truedirs.f32", "<f4", 3, 3)
    sh = raw("sh.f32", "<f4", ncoef)
    gfa = raw("gfa.f32", "<f4")
    peaks = raw("peaks.f32", "<f4", 3, 3)
    count = raw("peakcount.u8", np.uint8)
    ismi = raw("ismi.u8", np.uint8)
    peaks_d = raw("peaks_discrete.f32", "<f4", 3, 3)
    count_d = raw("peakcount_discrete.u8", np.uint8)
    bvals = np.loadtxt(os.path.join(case, "bvals.txt"), ndmin=1)
    bvecs = np.loadtxt(os.path.join(case, "bvecs.txt"), ndmin=2).T
    gtab = gradient_table(bvals, bvecs, b0_threshold=float(p["b0Threshold"][0]))
    verts = np.loadtxt(os.path.join(case, "sphere_vertices.txt"), ndmin=2)
    edges = np.loadtxt(os.path.join(case, "sphere_edges.txt"), ndmin=2, dtype=np.int64).astype(np.uint16)
    faces = np.loadtxt(os.path.join(case, "sphere_faces.txt"), ndmin=2, dtype=np.int64)
    sphere = Sphere(xyz=verts, faces=faces, edges=edges)

    model = CsaOdfModel(gtab, order, smooth=lam)
    fit = model.fit(signal)
    failures = []
    out = [f"{name}: SNR {snr:g}, angle {float(p['crossingAngle'][0]):g}, order {order}, lambda {lam:g}, "
           f"{len(verts)}-vertex sphere"]

    sh_diff = float(np.abs(fit.shm_coeff[:, mrtrix_from_descoteaux(order)] - sh).max())
    out.append(f"  SH    max |ours - DIPY| = {sh_diff:.3g}")
    if not sh_diff <= SH_MAX_DIFF:
        failures.append(f"SH difference {sh_diff:.3g} > {SH_MAX_DIFF}")

    dg = np.asarray(fit.gfa, dtype=float)
    r = float(np.corrcoef(gfa, dg)[0, 1])
    med = float(np.median(np.abs(gfa - dg)))
    out.append(f"  GFA   Pearson r = {r:.6f}, median |diff| = {med:.3g}, max |diff| = {np.abs(gfa - dg).max():.3g}")
    if not (r >= GFA_MIN_R and med <= GFA_MAX_MEDIAN_DIFF):
        failures.append(f"GFA r {r:.4f} (>= {GFA_MIN_R}), median diff {med:.3g} (<= {GFA_MAX_MEDIAN_DIFF})")

    single = np.flatnonzero(fibres == 1)
    cross = np.flatnonzero(fibres == 2)
    sel = np.concatenate([single, cross])
    ns = single.size
    pam = peaks_from_model(model, signal[sel], sphere, rel, minsep, npeaks=npeaks, return_sh=False)
    dcount = (pam.peak_indices >= 0).sum(-1)
    truth = truedirs[single][np.arange(ns), np.argmax(np.linalg.norm(truedirs[single], axis=-1), axis=1)]

    a = axial_angle_deg(peaks[single, 0], pam.peak_dirs[:ns, 0])
    same = float((count[cross] == dcount[ns:]).mean()) if cross.size else 1.0
    out.append(f"  peaks single ({ns}): median angle ours-DIPY {np.median(a):.2f} deg (95th pct "
               f"{np.percentile(a, 95):.2f}); to truth: ours {np.median(axial_angle_deg(peaks[single, 0], truth)):.2f}, "
               f"DIPY {np.median(axial_angle_deg(pam.peak_dirs[:ns, 0], truth)):.2f}")
    out.append(f"  peaks crossing ({cross.size}): same count {100 * same:.2f}%; counts ours "
               f"{np.bincount(count[cross], minlength=4).tolist()}, DIPY {np.bincount(dcount[ns:], minlength=4).tolist()}")
    if not np.median(a) <= PEAK_MAX_MEDIAN_DEG:
        failures.append(f"single-fibre median angle {np.median(a):.2f} > {PEAK_MAX_MEDIAN_DEG}")
    if not same >= CROSSING_MIN_SAME_COUNT:
        failures.append(f"crossing same peak count {100 * same:.2f}% < {100 * CROSSING_MIN_SAME_COUNT}%")

    # The unrefined search is DIPY's algorithm: same peaks on the same sphere.
    same_d = count_d[sel] == dcount
    first_d = axial_angle_deg(peaks_d[sel, 0], pam.peak_dirs[:, 0]) < 1e-3  # float32 storage: ~1e-5 deg
    agree = float((same_d & first_d).mean())
    out.append(f"  discrete (refinePeaks off): same count and first peak as DIPY in {100 * agree:.3f}% of {sel.size}")
    if not agree >= DISCRETE_MIN_AGREEMENT:
        failures.append(f"discrete peaks agree in {100 * agree:.3f}% < {100 * DISCRETE_MIN_AGREEMENT}%")

    pam_def = peaks_from_model(model, signal[single], default_sphere, rel, minsep, npeaks=npeaks, return_sh=False)
    out.append(f"  (DIPY default_sphere, {len(default_sphere.vertices)} vertices: median angle ours-DIPY "
               f"{np.median(axial_angle_deg(peaks[single, 0], pam_def.peak_dirs[:, 0])):.2f} deg, DIPY to truth "
               f"{np.median(axial_angle_deg(pam_def.peak_dirs[:, 0], truth)):.2f}; GFA of DIPY's sampled ODF vs ours: "
               f"median |diff| {np.median(np.abs(pam.gfa - gfa[sel])):.3g})")

    want = np.minimum(fibres, 2)
    acc = float((ismi == want).mean())
    per = [float((ismi[want == k] == k).mean()) if (want == k).any() else float("nan") for k in range(3)]
    out.append(f"  ISMI  accuracy {100 * acc:.2f}% (isotropic {100 * per[0]:.2f}%, single {100 * per[1]:.2f}%, "
               f"multiple {100 * per[2]:.2f}%; {np.bincount(want, minlength=3).tolist()} voxels)")
    if snr >= 30 and not acc >= ISMI_MIN_ACCURACY_SNR30:
        failures.append(f"ISMI accuracy {100 * acc:.2f}% < {100 * ISMI_MIN_ACCURACY_SNR30}% at SNR {snr:g}")
    print("\n".join(out))
    for f in failures:
        print(f"  FAIL: {f}")
    return failures, (snr, float(p["crossingAngle"][0]), acc)


def main():
    if len(sys.argv) != 2:
        raise SystemExit(__doc__)
    root = sys.argv[1]
    cases = [root] if os.path.exists(os.path.join(root, "dims.txt")) else sorted(
        os.path.join(root, d) for d in os.listdir(root) if os.path.exists(os.path.join(root, d, "dims.txt")))
    if not cases:
        raise SystemExit(f"no export_hardi output under {root}")
    failures = []
    summary = []
    for c in cases:
        f, s = check_case(c)
        failures += [f"{os.path.basename(c)}: {x}" for x in f]
        summary.append(s)
    print("ISMI accuracy by SNR: " + ", ".join(f"{a:g} deg SNR {snr:g}: {100 * acc:.2f}%"
                                               for snr, a, acc in sorted(summary, key=lambda s: (-s[1], s[0]))))
    if failures:
        print(f"FAIL: {len(failures)} check(s) failed")
        return 1
    print(f"OK: {len(cases)} cases match DIPY")
    return 0


if __name__ == "__main__":
    sys.exit(main())
