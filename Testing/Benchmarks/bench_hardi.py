#!/usr/bin/python3
"""HARDI model speed: be::HARDIModel (bench_hardi, N threads) against DIPY 1.6 on the same data.

bench_hardi makes a crossing phantom (default 96 x 96 x 60 voxels, 64 directions at b = 3000
plus one b0, SNR 30, bundles of radius 30 mm), times model construction + CSA fit + GFA +
peaks + ISMI over every voxel on --threads threads (best of --runs), and writes the data. DIPY
then runs, in a fresh process with one BLAS thread per process, what gives the same outputs:
CsaOdfModel(gtab, 6, smooth=0.006) and peaks_from_model(model, data, sphere, 0.5, 25,
npeaks=3, parallel=True, num_processes=--threads) (it fits every voxel; return_sh stays at its
default, True), on the same sphere as ours (the exported 1281-vertex hemisphere) or with
--dipy-sphere default on DIPY's default_sphere (362 vertices). Loading the data is not timed
on either side. Wall-clock and CPU times (all threads / processes) are both printed: on a
shared machine the CPU-time ratio is the steadier one. --dipy-voxels N times DIPY on N voxels spread over the volume and scales the
time up (DIPY's cost per voxel does not depend on the voxel); the default is the whole volume.

    /usr/bin/python3 bench_hardi.py [TMPDIR] --bench-hardi BUILD/Testing/bench_hardi
    /usr/bin/python3 bench_hardi.py /tmp --bench-hardi ... --dipy-voxels 50000   # quicker
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile

DIPY_CHILD = r"""
import resource, sys, time
import numpy as np
from dipy.core.gradients import gradient_table
from dipy.core.sphere import Sphere
from dipy.data import default_sphere
from dipy.direction.peaks import peaks_from_model
from dipy.reconst.shm import CsaOdfModel
d, which, nsub, nproc = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
nx, ny, nz, nt = (int(v) for v in open(d + "/dims.txt").read().split())
data = np.fromfile(d + "/signal.f32", dtype="<f4").reshape(nx * ny * nz, nt)
ours_gfa = np.fromfile(d + "/gfa.f32", dtype="<f4")
if 0 < nsub < data.shape[0]:
    idx = np.linspace(0, data.shape[0] - 1, nsub).astype(np.int64)
else:
    idx = np.arange(data.shape[0])
sub = np.ascontiguousarray(data[idx])
gtab = gradient_table(np.loadtxt(d + "/bvals.txt"), np.loadtxt(d + "/bvecs.txt").T)
if which == "same":
    sphere = Sphere(xyz=np.loadtxt(d + "/sphere_vertices.txt"), faces=np.loadtxt(d + "/sphere_faces.txt", dtype=np.int64),
                    edges=np.loadtxt(d + "/sphere_edges.txt", dtype=np.int64).astype(np.uint16))
else:
    sphere = default_sphere
def cpu():
    s, c = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return s.ru_utime + s.ru_stime + c.ru_utime + c.ru_stime
t0, c0 = time.perf_counter(), cpu()
model = CsaOdfModel(gtab, 6, smooth=0.006)
pam = peaks_from_model(model, sub, sphere, 0.5, 25, npeaks=3, parallel=nproc > 1, num_processes=nproc)
dt, dc = time.perf_counter() - t0, cpu() - c0  # the pool's workers have been joined: their CPU counts
gfa = CsaOdfModel(gtab, 6, smooth=0.006).fit(sub).gfa
print(f"seconds={dt:.4f} cpu_seconds={dc:.4f} voxels={len(idx)} total={data.shape[0]} sphere_vertices={len(sphere.vertices)} "
      f"gfa_max_diff={np.abs(gfa - ours_gfa[idx]).max():.3g}")
"""


def parse(line):
    return {k: v for k, v in re.findall(r"(\w+)=(\S+)", line)}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("tmpdir", nargs="?", default=tempfile.gettempdir())
    ap.add_argument("--bench-hardi", required=True, help="path of the bench_hardi executable")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--dims", type=int, nargs=3, default=[96, 96, 60])
    ap.add_argument("--directions", type=int, default=64)
    ap.add_argument("--dipy-voxels", type=int, default=0, help="time DIPY on this many voxels (0: all)")
    ap.add_argument("--dipy-sphere", choices=["same", "default"], default="same")
    ap.add_argument("--keep", action="store_true", help="keep the generated data")
    ap.add_argument("--json", default="", help="also write the measured row to this file (see bejson.py)")
    args = ap.parse_args()

    data_dir = os.path.join(args.tmpdir, f"bench_hardi_{os.getpid()}")
    cmd = [args.bench_hardi, "--dims", *map(str, args.dims), "--directions", str(args.directions),
           "--threads", str(args.threads), "--runs", str(args.runs), "--write", data_dir]
    print("running:", " ".join(cmd), flush=True)
    ours = parse(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)
    t_ours = float(ours["seconds"])
    print(f"be::HARDIModel: {t_ours:.3f} s for {ours['voxels']} voxels on {args.threads} threads "
          f"(best of {args.runs}, median {float(ours['median']):.3f} s), {ours['sphere_vertices']}-vertex sphere", flush=True)

    env = dict(os.environ, OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1", MKL_NUM_THREADS="1")
    res = subprocess.run([sys.executable, "-c", DIPY_CHILD, data_dir, args.dipy_sphere, str(args.dipy_voxels),
                          str(args.threads)], check=True, capture_output=True, text=True, env=env)
    dipy = parse(res.stdout.strip().splitlines()[-1])
    scale = int(dipy["total"]) / int(dipy["voxels"])
    t_dipy = float(dipy["seconds"]) * scale
    c_dipy = float(dipy["cpu_seconds"]) * scale
    scaled = "" if dipy["voxels"] == dipy["total"] else f" (measured {float(dipy['seconds']):.2f} s on {dipy['voxels']} voxels, scaled)"
    print(f"DIPY CsaOdfModel + peaks_from_model: {t_dipy:.3f} s for {dipy['total']} voxels on {args.threads} "
          f"processes, {dipy['sphere_vertices']}-vertex sphere{scaled}; GFA max |diff| vs ours {dipy['gfa_max_diff']}")
    print(f"ratio DIPY / ours = {t_dipy / t_ours:.2f} (wall clock); CPU time: DIPY {c_dipy:.2f} s, ours "
          f"{float(ours['cpu_seconds']):.2f} s, ratio {c_dipy / float(ours['cpu_seconds']):.2f}")
    try:
        print(f"load average: {open('/proc/loadavg').read().split()[:3]}")
    except OSError:
        pass
    if args.json:
        sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
        import bejson
        c_ours = float(ours["cpu_seconds"])
        dims = "x".join(map(str, args.dims))
        bejson.write(args.json, "bench_hardi", [bejson.row(
            f"CSA fit + peaks + ISMI, {dims}, {args.directions} dirs",
            bejson.side("be::HARDIModel", seconds=t_ours, cpu_seconds=c_ours,
                        detail=f"{args.threads} threads, best of {args.runs}"),
            [bejson.side("DIPY CsaOdfModel + peaks_from_model", seconds=t_dipy, cpu_seconds=c_dipy,
                         detail=f"{args.threads} processes" + (", scaled from %s voxels" % dipy["voxels"] if scaled else ""))],
            # issue 2: >= 5x faster than DIPY
            [bejson.ratio("vs DIPY", t_dipy / t_ours, "x faster", ">=", 5),
             bejson.ratio("CPU vs DIPY", c_dipy / c_ours, "x")],
            f"GFA max |diff| vs DIPY {dipy['gfa_max_diff']}")])
    if not args.keep:
        for f in os.listdir(data_dir):
            os.remove(os.path.join(data_dir, f))
        os.rmdir(data_dir)
    return 0


if __name__ == "__main__":
    sys.exit(main())
