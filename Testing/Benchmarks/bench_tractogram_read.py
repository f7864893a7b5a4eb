#!/usr/bin/python3
"""Reader speed/memory benchmark: be::readTractogram (bench_read) against nibabel.

Generates seeded random-walk tractograms (default 1M streamlines x 100 points) as .tck and
.trk in TMPDIR, times `nibabel.streamlines.load(lazy_load=False)` and `bench_read` (each in a
fresh process, after one untimed warm-up run that also fills the page cache; median of --runs),
and prints speed and peak-memory ratios. Peak memory is each process's VmHWM (ru_maxrss would
include the parent's peak, which Linux carries across fork+exec); files are generated in a
child process so this one stays small. The "raw" size is 12 bytes per point (float32 xyz).

    /usr/bin/python3 bench_tractogram_read.py [TMPDIR] --bench-read BUILD/Testing/bench_read
    /usr/bin/python3 bench_tractogram_read.py /tmp -n 100000        # quick run
"""
import argparse
import os
import statistics
import subprocess
import sys
import time

NIBABEL_CHILD = r"""
import resource, sys, time
import nibabel
t0 = time.perf_counter()
f = nibabel.streamlines.load(sys.argv[1], lazy_load=False)
n_streamlines = len(f.streamlines)
n_points = len(f.streamlines.get_data())
dt = time.perf_counter() - t0
hwm = [float(l.split()[1]) / 1024.0 for l in open("/proc/self/status") if l.startswith("VmHWM:")]
print(f"seconds={dt:.4f} streamlines={n_streamlines} points={n_points} "
      f"peak_rss_mb={resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0:.1f} hwm_mb={hwm[0]:.1f}")
"""


def random_walks(rng, count, points):
    import numpy as np

    """float32 (count, points, 3) random walks starting inside a 180 mm box."""
    start = rng.uniform(20.0, 160.0, size=(count, 1, 3)).astype(np.float32)
    steps = rng.normal(0.0, 0.5, size=(count, points, 3)).astype(np.float32)
    steps[:, 0, :] = 0
    return start + np.cumsum(steps, axis=1, dtype=np.float32)


def write_tck(path, n, points, seed, chunk=50000):
    import numpy as np
    rng = np.random.default_rng(seed)
    head = f"mrtrix tracks\ncount: {n:010d}\ndatatype: Float32LE\n"
    tail = "END\n"
    offset = len(head) + len(tail) + len("file: . \n") + 3
    while True:
        need = len(head) + len(f"file: . {offset}\n") + len(tail)
        if need == offset:
            break
        offset = need
    with open(path, "wb") as f:
        f.write((head + f"file: . {offset}\n" + tail).encode())
        for first in range(0, n, chunk):
            c = min(chunk, n - first)
            block = np.empty((c, points + 1, 3), dtype="<f4")
            block[:, :points] = random_walks(rng, c, points)
            block[:, points] = np.nan
            f.write(block.tobytes())
        f.write(np.full(3, np.inf, dtype="<f4").tobytes())


def write_trk(path, n, points, seed, chunk=50000):
    # A 1.25 mm LAS grid: vox_to_ras flips x, voxel_order matches it. Points are in voxmm.
    import numpy as np
    from nibabel.streamlines.trk import header_2_dtype

    rng = np.random.default_rng(seed + 1)
    hdr = np.zeros((), dtype=header_2_dtype.newbyteorder("<"))
    hdr["magic_number"] = b"TRACK"
    hdr["dimensions"] = (145, 174, 145)
    hdr["voxel_sizes"] = (1.25, 1.25, 1.25)
    hdr["voxel_to_rasmm"] = np.array(
        [[-1.25, 0, 0, 90], [0, 1.25, 0, -126], [0, 0, 1.25, -72], [0, 0, 0, 1]], dtype=np.float32)
    hdr["voxel_order"] = b"LAS"
    hdr["nb_streamlines"] = n
    hdr["version"] = 2
    hdr["hdr_size"] = 1000
    with open(path, "wb") as f:
        f.write(hdr.tobytes())
        for first in range(0, n, chunk):
            c = min(chunk, n - first)
            rec = np.empty((c, 1 + 3 * points), dtype="<f4")
            rec.view("<i4")[:, 0] = points
            rec[:, 1:] = random_walks(rng, c, points).reshape(c, -1)
            f.write(rec.tobytes())


def parse(line):
    return {k: float(v) for k, v in (kv.split("=") for kv in line.split())}


def run_ours(bench_read, path):
    out = subprocess.run([bench_read, path], check=True, capture_output=True, text=True).stdout
    return parse(out.strip().splitlines()[-1])


def run_nibabel(path):
    out = subprocess.run(["/usr/bin/python3", "-c", NIBABEL_CHILD, path], check=True,
                         capture_output=True, text=True).stdout
    return parse(out.strip().splitlines()[-1])


def peak_mb(r):
    return r.get("hwm_mb", r["peak_rss_mb"])


def median_of(label, fn, runs):
    fn()  # warm-up: page cache, dynamic loading; not timed
    results = [fn() for _ in range(runs)]
    secs = statistics.median(r["seconds"] for r in results)
    print(f"  {label}: " + ", ".join(f"{r['seconds']:.3f} s / {peak_mb(r):.0f} MB" for r in results), file=sys.stderr)
    return secs, max(peak_mb(r) for r in results), results[0]


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("tmpdir", nargs="?", default="/tmp")
    ap.add_argument("-n", "--streamlines", type=int, default=1_000_000)
    ap.add_argument("-p", "--points", type=int, default=100)
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--seed", type=int, default=12345)
    ap.add_argument("--formats", default="tck,trk")
    ap.add_argument("--bench-read", default=os.environ.get("BENCH_READ", ""),
                    help="path to the bench_read executable (default: $BENCH_READ)")
    ap.add_argument("--keep", action="store_true",
                    help="keep the generated files (and reuse existing ones of the same size)")
    ap.add_argument("--json", default="", help="also write the measured rows to this file (see bejson.py)")
    ap.add_argument("--generate", nargs=2, metavar=("FORMAT", "PATH"), help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.generate:  # child mode: write one file and exit
        fmt, path = args.generate
        (write_tck if fmt == "tck" else write_trk)(path, args.streamlines, args.points, args.seed)
        return
    if not args.bench_read or not os.access(args.bench_read, os.X_OK):
        sys.exit("bench_read not found: pass --bench-read BUILD/Testing/bench_read (built from "
                 + os.path.join(here, "bench_read.cpp") + ")")

    raw_mb = args.streamlines * args.points * 12 / 2**20
    rows = []
    for fmt in args.formats.split(","):
        path = os.path.join(args.tmpdir, f"bench_{args.streamlines}x{args.points}.{fmt}")
        t0 = time.perf_counter()
        if not (args.keep and os.path.exists(path)):
            subprocess.run(["/usr/bin/python3", os.path.abspath(__file__), "--generate", fmt, path,
                            "-n", str(args.streamlines), "-p", str(args.points), "--seed", str(args.seed)],
                           check=True)
        print(f"ready: {path} ({os.path.getsize(path) / 2**20:.0f} MiB) in "
              f"{time.perf_counter() - t0:.1f} s", file=sys.stderr)
        ours_s, ours_mb, ours = median_of(f"ours {fmt}", lambda: run_ours(args.bench_read, path), args.runs)
        nib_s, nib_mb, nib = median_of(f"nibabel {fmt}", lambda: run_nibabel(path), args.runs)
        for name, r in (("ours", ours), ("nibabel", nib)):
            if int(r["streamlines"]) != args.streamlines or int(r["points"]) != args.streamlines * args.points:
                sys.exit(f"{name} read {r['streamlines']:.0f} streamlines / {r['points']:.0f} points from {path}")
        rows.append((fmt, ours_s, nib_s, nib_s / ours_s, ours_mb, nib_mb, raw_mb, ours_mb / raw_mb))
        if not args.keep:
            os.remove(path)

    print(f"\n{args.streamlines} streamlines x {args.points} points, median of {args.runs} runs "
          f"after a warm-up run, peak memory (VmHWM) = max over runs")
    head = ("format", "ours s", "nibabel s", "speed ratio", "our peak MB", "nibabel peak MB", "raw point MB",
            "memory ratio")
    print("| " + " | ".join(head) + " |")
    print("|" + "|".join("---" for _ in head) + "|")
    for r in rows:
        print(f"| {r[0]} | {r[1]:.3f} | {r[2]:.3f} | {r[3]:.1f}x | {r[4]:.0f} | {r[5]:.0f} | {r[6]:.0f} | {r[7]:.3f} |")
    if args.json:
        sys.path.insert(0, here)
        import bejson
        # targets of issue 1: >= 10x nibabel's load, peak memory <= 1.3x the raw points
        bejson.write(args.json, "bench_tractogram_read", [bejson.row(
            f"`.{r[0]}` read, {args.streamlines:,} x {args.points} points",
            bejson.side("be::readTractogram", seconds=r[1], peak_mb=r[4]),
            [bejson.side("nibabel.streamlines.load", seconds=r[2], peak_mb=r[5])],
            [bejson.ratio("vs nibabel", r[3], "x faster", ">=", 10),
             bejson.ratio("peak memory / raw points", r[7], "x", "<=", 1.3)],
            f"median of {args.runs} after a warm-up; raw points {r[6]:.0f} MB") for r in rows])


if __name__ == "__main__":
    main()
