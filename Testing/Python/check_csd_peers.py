#!/usr/bin/python3
"""CSD (be::HARDIModel with csd, be::estimateResponse) beside MRtrix3 and DIPY on the same data.

Usage: check_csd_peers.py EXPORT_CSD_EXE OUTDIR

1. Simulates, with DIPY's multi_tensor (Rician noise, SNR 60, b = 3000, 64 directions + 1 b0, seeded), a
   volume of single-fibre voxels and 45- and 60-degree crossings in random orientations, and
   writes it as NIfTI + bvals/bvecs (OUTDIR/import) and as raw input for export_csd.
2. Runs export_csd OUTDIR: the built-in phantom's 45/60-degree crossings (noise-free and SNR 30)
   and the DIPY volume, fitted by this library (response estimated, CSD order 8, peaks).
3. Per case, on the same data: MRtrix3 `dwi2response fa` (-number 300, all-ones mask),
   `dwi2fod csd` (lmax 8) and `sh2peaks`; DIPY `auto_response_ssst` (fa_thr 0.7, whole volume),
   `ConstrainedSphericalDeconvModel` (sh_order 8) and `peaks_from_model` on the crossing voxels.
   Peaks of all three are counted with the same rule: amplitude >= 0.5 of the largest, at most
   3, 25 degrees apart.

Checked (exit 1 if not):
  response   ours vs MRtrix (its shell row divided by the mean b0 of the voxels it used):
             || r_ours - r_mrtrix || / || r_mrtrix || <= 0.05 in every case; vs DIPY (its
             tensor response as zonal SH) the same bound without noise only: a tensor fit
             cannot carry the Rician noise floor that the measured signal (ours, MRtrix) has,
             so DIPY's differs by ~10% at SNR 30 (printed).
  crossings  crossing voxels (two bundles, each fraction >= 0.3; DIPY volume: all crossing
             voxels): two peaks, each within 5 degrees of a true direction, in >= 90% without
             noise and at SNR 60 (phantom and DIPY volume); at SNR 30 (where no tool reaches 90% on 45 degrees) ours >=
             the better of MRtrix and DIPY - 0.05.
"""
import os
import subprocess
import sys

import nibabel as nib
import numpy as np

RESP_TOL = 0.05
SIM_SNR = 60.0
TWO_PEAK_MIN = 0.90
failures = []


def check(ok, msg):
    print(("  ok    " if ok else "  FAIL  ") + msg, flush=True)
    if not ok:
        failures.append(msg)


def sh(cmd):
    subprocess.run(cmd, shell=True, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def zonal_from_tensor(b, l1, l2, lmax=8):
    x, w = np.polynomial.legendre.leggauss(64)
    e = np.exp(-b * (l1 * x * x + l2 * (1 - x * x)))
    out = []
    for l in range(0, lmax + 1, 2):
        p = np.polynomial.legendre.Legendre.basis(l)(x)
        out.append(2 * np.pi * np.sum(w * e * np.sqrt((2 * l + 1) / (4 * np.pi)) * p))
    return np.array(out)


def simulate_dipy(root):
    from dipy.core.gradients import gradient_table
    from dipy.core.sphere import disperse_charges, HemiSphere
    from dipy.sims.voxel import multi_tensor
    rng = np.random.default_rng(11)
    theta = np.pi * rng.random(64)
    phi = 2 * np.pi * rng.random(64)
    hs, _ = disperse_charges(HemiSphere(theta=theta, phi=phi), 5000)
    bvecs = np.vstack([[0, 0, 0], hs.vertices])
    bvals = np.hstack([0, np.full(64, 3000.0)])
    gtab = gradient_table(bvals, bvecs)
    nx, ny, nz = 20, 10, 10
    n = nx * ny * nz
    evals = np.array([[1.7e-3, 0.3e-3, 0.3e-3]] * 2)
    data = np.zeros((n, len(bvals)), np.float32)
    truth = np.zeros((n, 2, 3))
    kind = np.zeros(n, np.int32)  # 0 single, 45, 60
    for v in range(n):
        a = rng.normal(size=3)
        a /= np.linalg.norm(a)
        k = 0 if v < n // 2 else (45 if v < 3 * n // 4 else 60)
        # a second axis at k degrees from the first, random around it
        t = rng.normal(size=3)
        t -= a * t.dot(a)
        t /= np.linalg.norm(t)
        b = np.cos(np.radians(k)) * a + np.sin(np.radians(k)) * t
        if k == 0:
            fr = [100, 0]
        else:
            fr = [50, 50]
        ang = [np.degrees([np.arccos(np.clip(u[2], -1, 1)), np.arctan2(u[1], u[0])]) for u in (a, b)]
        s, _ = multi_tensor(gtab, evals, S0=100, angles=ang, fractions=fr, snr=None)
        # Rician noise from the seeded generator (DIPY 1.6's multi_tensor draws from the global one)
        sigma = 100.0 / SIM_SNR
        s = np.hypot(s + sigma * rng.normal(size=s.shape), sigma * rng.normal(size=s.shape))
        data[v] = s
        truth[v] = [a, b]
        kind[v] = k
    d = os.path.join(root, "import")
    os.makedirs(d, exist_ok=True)
    vol = data.reshape(nz, ny, nx, -1).transpose(2, 1, 0, 3)  # x fastest in the raw file
    nib.save(nib.Nifti1Image(vol, np.diag([2.0, 2.0, 2.0, 1.0])), os.path.join(d, "dwi.nii"))
    np.savetxt(os.path.join(d, "bvals.txt"), bvals[None], fmt="%g")
    np.savetxt(os.path.join(d, "bvecs.txt"), bvecs.T, fmt="%.9f")
    data.tofile(os.path.join(d, "signal.f32"))
    with open(os.path.join(d, "dims.txt"), "w") as f:
        f.write("%d %d %d %d\n" % (nx, ny, nz, len(bvals)))
    np.save(os.path.join(d, "truth.npy"), truth)
    np.save(os.path.join(d, "kind.npy"), kind)


def peak_rule(dirs, amps, rel=0.5, sep=25.0, n=3):
    """dirs (k,3), amps (k,): the peaks kept by the shared rule, sorted by amplitude."""
    order = np.argsort(-amps)
    kept = []
    for i in order:
        if not np.isfinite(amps[i]) or amps[i] <= 0 or amps[i] < rel * amps[order[0]]:
            continue
        u = dirs[i] / np.linalg.norm(dirs[i])
        if all(abs(u.dot(k)) < np.cos(np.radians(sep)) for k in kept):
            kept.append(u)
        if len(kept) == n:
            break
    return kept


def two_peak_share(peaks_per_voxel, truth):
    good = 0
    for kept, t in zip(peaks_per_voxel, truth):
        if len(kept) < 2:
            continue
        ok = True
        for u in t:
            best = min(np.degrees(np.arccos(min(1.0, abs(u.dot(k))))) for k in kept)
            ok = ok and best <= 5.0
        good += ok
    return good / max(1, len(truth))


def median_error(peaks_per_voxel, truth):
    errs = []
    for kept, t in zip(peaks_per_voxel, truth):
        for u in t:
            if kept:
                errs.append(min(np.degrees(np.arccos(min(1.0, abs(u.dot(k))))) for k in kept))
    return float(np.median(errs)) if errs else float("nan")


def run_case(case, name):
    nx, ny, nz, nt = (int(v) for v in open(os.path.join(case, "dims.txt")).read().split())
    nvox = nx * ny * nz
    bvals = np.loadtxt(os.path.join(case, "bvals.txt")).ravel()
    bvecs = np.loadtxt(os.path.join(case, "bvecs.txt"))
    bvecs = bvecs.T if bvecs.shape[0] == 3 else bvecs
    sig = np.fromfile(os.path.join(case, "signal.f32"), np.float32).reshape(nvox, nt)
    vol = sig.reshape(nz, ny, nx, nt).transpose(2, 1, 0, 3)
    shell = bvals.max()
    if name == "import":
        truth_all = np.load(os.path.join(case, "truth.npy"))
        kind = np.load(os.path.join(case, "kind.npy"))
        cross = np.nonzero(kind > 0)[0]
        truth = truth_all[cross]
    else:
        td = np.fromfile(os.path.join(case, "truedirs.f32"), np.float32).reshape(nvox, 3, 3)
        fr = np.fromfile(os.path.join(case, "fractions.f32"), np.float32).reshape(nvox, 3)
        cross = np.nonzero((fr[:, 0] >= 0.3) & (fr[:, 1] >= 0.3))[0]
        truth = td[cross, :2].astype(float)
    # ours
    lines = open(os.path.join(case, "response.txt")).read().split("\n")
    r_ours = np.array([float(v) for v in lines[0].split()])
    pk = np.fromfile(os.path.join(case, "peaks.f32"), np.float32).reshape(nvox, 3, 3).astype(float)
    pc = np.fromfile(os.path.join(case, "peakcount.u8"), np.uint8)
    ours = [[pk[v, q] for q in range(pc[v])] for v in cross]
    # MRtrix
    tmp = os.path.join(case, "mrtrix")
    os.makedirs(tmp, exist_ok=True)
    P = lambda f: os.path.join(tmp, f)
    nib.save(nib.Nifti1Image(vol, np.diag([2.0, 2.0, 2.0, 1.0])), P("dwi.nii"))
    nib.save(nib.Nifti1Image(np.ones((nx, ny, nz), np.uint8), np.diag([2.0, 2.0, 2.0, 1.0])), P("mask.nii"))
    np.savetxt(P("grad.b"), np.column_stack([bvecs, bvals]), fmt="%.9f")
    q = " -quiet -force -nthreads 2"
    sh("dwi2response fa %s %s -grad %s -mask %s -lmax 8 -number 300 -voxels %s -scratch %s%s"
       % (P("dwi.nii"), P("resp.txt"), P("grad.b"), P("mask.nii"), P("voxels.nii"), tmp, q))
    rows = [np.array([float(x) for x in l.split()]) for l in open(P("resp.txt")) if l.strip() and not l.startswith("#")]
    used = np.asarray(nib.load(P("voxels.nii")).dataobj) > 0
    s0 = vol[..., bvals <= 50][used].mean()
    r_mr = rows[-1] / s0
    with open(P("resp_shell.txt"), "w") as f:
        f.write(" ".join("%.9g" % v for v in rows[-1]) + "\n")
    # FOD and peaks only where they are scored (the crossing voxels), to keep the test short.
    cm = np.zeros(nvox, np.uint8)
    cm[cross] = 1
    nib.save(nib.Nifti1Image(cm.reshape(nz, ny, nx).transpose(2, 1, 0), np.diag([2.0, 2.0, 2.0, 1.0])), P("cross.nii"))
    sh("dwi2fod csd %s %s %s -grad %s -shells %g -lmax 8 -mask %s%s"
       % (P("dwi.nii"), P("resp_shell.txt"), P("fod.mif"), P("grad.b"), shell, P("cross.nii"), q))
    sh("sh2peaks %s %s -num 3 -mask %s%s" % (P("fod.mif"), P("peaks.nii"), P("cross.nii"), q))
    mp = np.asarray(nib.load(P("peaks.nii")).dataobj, dtype=float).transpose(2, 1, 0, 3).reshape(nvox, 3, 3)
    mr = []
    for v in cross:
        a = np.linalg.norm(mp[v], axis=1)
        a = np.where(np.isfinite(a), a, 0)
        mr.append(peak_rule(np.nan_to_num(mp[v]), a))
    # DIPY
    from dipy.core.gradients import gradient_table
    from dipy.data import default_sphere
    from dipy.direction.peaks import peaks_from_model
    from dipy.reconst.csdeconv import ConstrainedSphericalDeconvModel, auto_response_ssst
    gtab = gradient_table(bvals, bvecs)
    resp, ratio = auto_response_ssst(gtab, vol, roi_radii=max(nx, ny, nz), fa_thr=0.7)
    ev, dS0 = resp
    r_dp = zonal_from_tensor(shell, ev[0], ev[1])
    model = ConstrainedSphericalDeconvModel(gtab, resp, sh_order=8)
    pfm = peaks_from_model(model, sig[cross][:, None, None, :], default_sphere, relative_peak_threshold=0.5,
                           min_separation_angle=25, npeaks=3, return_sh=False, parallel=False)
    dpd = pfm.peak_dirs.reshape(len(cross), 3, 3)
    dpv = pfm.peak_values.reshape(len(cross), 3)
    dp = [peak_rule(dpd[i], dpv[i]) for i in range(len(cross))]

    print("%s: %d crossing voxels" % (name, len(cross)))
    print("  response (zonal SH of S/S0, l=0..8): ours  %s" % np.array2string(r_ours, precision=4))
    print("                                       MRtrix %s" % np.array2string(r_mr, precision=4))
    print("                                       DIPY   %s (evals %.3g %.3g, FA>0.7)" % (np.array2string(r_dp, precision=4), ev[0], ev[1]))
    dm = np.linalg.norm(r_ours - r_mr) / np.linalg.norm(r_mr)
    dd = np.linalg.norm(r_ours - r_dp) / np.linalg.norm(r_dp)
    so, sm, sd = two_peak_share(ours, truth), two_peak_share(mr, truth), two_peak_share(dp, truth)
    print("  two peaks within 5 deg of truth: ours %.3f, MRtrix dwi2fod+sh2peaks %.3f, DIPY CSD %.3f" % (so, sm, sd))
    print("  mean peak count: ours %.2f, MRtrix %.2f, DIPY %.2f; median angle error (matched): ours %.2f, MRtrix %.2f, DIPY %.2f deg"
          % (np.mean([len(k) for k in ours]), np.mean([len(k) for k in mr]), np.mean([len(k) for k in dp]),
             median_error(ours, truth), median_error(mr, truth), median_error(dp, truth)))
    if name == "import":
        kc = np.load(os.path.join(case, "kind.npy"))[cross]
        for k in (45, 60):
            sel = np.nonzero(kc == k)[0]
            print("  DIPY volume, %d degrees: ours %.3f, MRtrix %.3f, DIPY %.3f" % (k,
                  two_peak_share([ours[i] for i in sel], truth[sel]), two_peak_share([mr[i] for i in sel], truth[sel]),
                  two_peak_share([dp[i] for i in sel], truth[sel])))
        check(so >= max(sm, sd) - 0.05, "%s: two-peak share %.3f vs best peer %.3f" % (name, so, max(sm, sd)))
    check(dm <= RESP_TOL, "%s: response vs MRtrix dwi2response fa: relative difference %.4f" % (name, dm))
    if name.endswith("_snr0"):
        check(dd <= RESP_TOL, "%s: response vs DIPY auto_response_ssst: relative difference %.4f" % (name, dd))
    else:
        print("  info  %s: response vs DIPY auto_response_ssst: relative difference %.4f" % (name, dd))
    if "snr30" in name:
        check(so >= max(sm, sd) - 0.05, "%s: two-peak share %.3f vs best peer %.3f" % (name, so, max(sm, sd)))
    else:
        check(so >= TWO_PEAK_MIN, "%s: two-peak share %.3f >= %.2f" % (name, so, TWO_PEAK_MIN))


def main():
    import shutil
    if not all(shutil.which(t) for t in ("dwi2response", "dwi2fod", "sh2peaks")):
        print("MRtrix3 (dwi2response, dwi2fod, sh2peaks) not on PATH: skipped")
        return 77
    exe, root = sys.argv[1], sys.argv[2]
    os.makedirs(root, exist_ok=True)
    simulate_dipy(root)
    subprocess.run([exe, root], check=True)
    for name in sorted(os.listdir(root)):
        d = os.path.join(root, name)
        if os.path.isfile(os.path.join(d, "response.txt")):
            run_case(d, name)
    print("FAILED: %d check(s)" % len(failures) if failures else "all checks passed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
