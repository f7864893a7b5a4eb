#!/usr/bin/python3
"""CSD speed: be::HARDIModel with CSD (bench_hardi --model csd, N threads) against MRtrix3
`dwi2fod csd -nthreads N` and DIPY 1.6 ConstrainedSphericalDeconvModel + peaks_from_model, on
the same data.

bench_hardi makes the crossing phantom (default 96 x 96 x 60 voxels, 64 directions at b = 3000
plus one b0, SNR 30, bundles of radius 30 mm), estimates the response (timed separately) and
times CSD (order 8) + CSA GFA + peaks + ISMI over every voxel (best of --runs). MRtrix gets the
same signal as NIfTI with its gradient table (-grad), its own response from `dwi2response fa`
(not timed) and is timed for `dwi2fod csd -lmax 8 -nthreads N` over every voxel (best of
--runs) and, separately, `sh2peaks -num 3 -nthreads N` on its FOD. DIPY runs in a fresh
process (one BLAS thread) with its own `auto_response_ssst` (not timed) and is timed for
ConstrainedSphericalDeconvModel(gtab, response, sh_order=8) + peaks_from_model(model, data,
default_sphere, 0.5, 25, npeaks=3, parallel, N processes) on --dipy-voxels voxels spread evenly
over the volume, scaled to the whole volume (DIPY's CSD takes hours for all 553k voxels).
Wall-clock and CPU seconds (all threads/processes) are printed; on a shared machine CPU time
is the steadier one.

    /usr/bin/python3 bench_csd.py [TMPDIR] --bench-hardi BUILD/bin/bench_hardi
"""
import argparse
import os
import re
import resource
import shutil
import subprocess
import sys
import tempfile
import time

import nibabel as nib
import numpy as np

DIPY_CHILD = r"""
import resource, sys, time, warnings
import numpy as np
from dipy.core.gradients import gradient_table
from dipy.data import default_sphere
from dipy.direction.peaks import peaks_from_model
from dipy.reconst.csdeconv import ConstrainedSphericalDeconvModel, auto_response_ssst
warnings.simplefilter("ignore")
d, nsub, nproc = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
nx, ny, nz, nt = (int(v) for v in open(d + "/dims.txt").read().split())
data = np.fromfile(d + "/signal.f32", dtype="<f4").reshape(nx * ny * nz, nt)
gtab = gradient_table(np.loadtxt(d + "/bvals.txt"), np.loadtxt(d + "/bvecs.txt").T)
vol = data.reshape(nz, ny, nx, nt).transpose(2, 1, 0, 3)
resp, _ = auto_response_ssst(gtab, vol, roi_radii=max(nx, ny, nz), fa_thr=0.7)
idx = np.linspace(0, data.shape[0] - 1, nsub).astype(np.int64) if 0 < nsub < data.shape[0] else np.arange(data.shape[0])
sub = np.ascontiguousarray(data[idx])
def cpu():
    s, c = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return s.ru_utime + s.ru_stime + c.ru_utime + c.ru_stime
t0, c0 = time.perf_counter(), cpu()
model = ConstrainedSphericalDeconvModel(gtab, resp, sh_order=8)
pam = peaks_from_model(model, sub, default_sphere, 0.5, 25, npeaks=3, parallel=nproc > 1, num_processes=nproc)
print(f"seconds={time.perf_counter() - t0:.4f} cpu_seconds={cpu() - c0:.4f} voxels={len(idx)} total={data.shape[0]}")
"""


def parse(line):
    return {k: v for k, v in re.findall(r"(\w+)=(\S+)", line)}


def children_cpu():
    c = resource.getrusage(resource.RUSAGE_CHILDREN)
    return c.ru_utime + c.ru_stime


def timed(cmd):
    t0, c0 = time.perf_counter(), children_cpu()
    subprocess.run(cmd, shell=True, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - t0, children_cpu() - c0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("tmpdir", nargs="?", default=tempfile.gettempdir())
    ap.add_argument("--bench-hardi", required=True)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--dims", type=int, nargs=3, default=[96, 96, 60])
    ap.add_argument("--directions", type=int, default=64)
    ap.add_argument("--dipy-voxels", type=int, default=4000)
    ap.add_argument("--json", default="", help="also write the measured row to this file (see bejson.py)")
    args = ap.parse_args()
    d = os.path.join(args.tmpdir, f"bench_csd_{os.getpid()}")
    cmd = [args.bench_hardi, "--model", "csd", "--dims", *map(str, args.dims), "--directions", str(args.directions),
           "--threads", str(args.threads), "--runs", str(args.runs), "--write", d]
    print("running:", " ".join(cmd), flush=True)
    ours = parse(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)
    t_ours, c_ours = float(ours["seconds"]), float(ours["cpu_seconds"])
    print(f"be::HARDIModel CSD fit + peaks: {t_ours:.2f} s wall (best of {args.runs}, median {float(ours['median']):.2f}), "
          f"{c_ours:.2f} s CPU, {ours['voxels']} voxels, {args.threads} threads; response estimate "
          f"{float(ours['response_seconds']):.2f} s (1 thread, not included)", flush=True)

    nx, ny, nz, nt = (int(v) for v in open(os.path.join(d, "dims.txt")).read().split())
    sig = np.fromfile(os.path.join(d, "signal.f32"), "<f4").reshape(nz, ny, nx, nt).transpose(2, 1, 0, 3)
    bvals = np.loadtxt(os.path.join(d, "bvals.txt")).ravel()
    bvecs = np.loadtxt(os.path.join(d, "bvecs.txt")).T
    P = lambda f: os.path.join(d, f)
    nib.save(nib.Nifti1Image(np.ascontiguousarray(sig), np.diag([2.0, 2.0, 2.0, 1.0])), P("dwi.nii"))
    nib.save(nib.Nifti1Image(np.ones((nx, ny, nz), np.uint8), np.diag([2.0, 2.0, 2.0, 1.0])), P("all.nii"))
    np.savetxt(P("grad.b"), np.column_stack([bvecs, bvals]), fmt="%.9f")
    q = f" -quiet -force -nthreads {args.threads}"
    timed(f"dwi2response fa {P('dwi.nii')} {P('resp.txt')} -grad {P('grad.b')} -mask {P('all.nii')} -lmax 8 -scratch {d}{q}")
    mr = [timed(f"dwi2fod csd {P('dwi.nii')} {P('resp.txt')} {P('fod.mif')} -grad {P('grad.b')} -lmax 8{q}")
          for _ in range(args.runs)]
    t_mr, c_mr = min(t for t, _ in mr), min(c for _, c in mr)
    med_mr = sorted(t for t, _ in mr)[len(mr) // 2]
    t_pk, c_pk = timed(f"sh2peaks {P('fod.mif')} {P('peaks.mif')} -num 3{q}")
    print(f"MRtrix dwi2fod csd -nthreads {args.threads}: {t_mr:.2f} s wall (best of {args.runs}, median {med_mr:.2f}), {c_mr:.2f} s CPU; "
          f"sh2peaks -num 3: {t_pk:.2f} s wall, {c_pk:.2f} s CPU", flush=True)

    env = dict(os.environ, OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1", MKL_NUM_THREADS="1")
    res = subprocess.run([sys.executable, "-c", DIPY_CHILD, d, str(args.dipy_voxels), str(args.threads)],
                         check=True, capture_output=True, text=True, env=env)
    dp = parse(res.stdout.strip().splitlines()[-1])
    scale = int(dp["total"]) / int(dp["voxels"])
    t_dp, c_dp = float(dp["seconds"]) * scale, float(dp["cpu_seconds"]) * scale
    print(f"DIPY CSD + peaks_from_model ({args.threads} processes): {t_dp:.1f} s wall, {c_dp:.1f} s CPU for "
          f"{dp['total']} voxels (measured {float(dp['seconds']):.2f} s on {dp['voxels']} voxels, scaled)")
    print(f"ratio MRtrix dwi2fod / ours (fit + peaks): {t_mr / t_ours:.2f} wall, {c_mr / c_ours:.2f} CPU; "
          f"MRtrix dwi2fod + sh2peaks / ours: {(t_mr + t_pk) / t_ours:.2f} wall, {(c_mr + c_pk) / c_ours:.2f} CPU")
    print(f"ratio DIPY / ours: {t_dp / t_ours:.1f} wall, {c_dp / c_ours:.1f} CPU")
    try:
        print(f"load average: {open('/proc/loadavg').read().split()[:3]}")
    except OSError:
        pass
    if args.json:
        sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
        import bejson
        dims = "x".join(map(str, args.dims))
        bejson.write(args.json, "bench_csd", [bejson.row(
            f"CSD fit + peaks, {dims}, {args.directions} dirs",
            bejson.side("be::HARDIModel CSD", seconds=t_ours, cpu_seconds=c_ours,
                        detail=f"{args.threads} threads, best of {args.runs}"),
            [bejson.side(f"MRtrix dwi2fod csd -nthreads {args.threads} (no peaks)", seconds=t_mr, cpu_seconds=c_mr,
                         detail=f"best of {args.runs}; sh2peaks {t_pk:.2f} s more"),
             bejson.side("DIPY CSD + peaks_from_model", seconds=t_dp, cpu_seconds=c_dp,
                         detail=f"scaled from {dp['voxels']} voxels")],
            # issue 7: at least as fast as MRtrix dwi2fod, >= 5x faster than DIPY
            [bejson.ratio("vs MRtrix", t_mr / t_ours, "x faster", ">=", 1),
             bejson.ratio("CPU vs MRtrix", c_mr / c_ours, "x"),
             bejson.ratio("vs DIPY", t_dp / t_ours, "x faster", ">=", 5)])])
    shutil.rmtree(d, ignore_errors=True)  # the folder too (it was left behind, empty)
    return 0


if __name__ == "__main__":
    sys.exit(main())
