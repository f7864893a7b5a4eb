#!/usr/bin/env pvpython
"""Wall and CPU time per frame of one route of bench_streamtubes.py's scene, for A/B
comparisons of two builds of the plugin on a machine shared with other jobs.

The CPU time is the process's (getrusage RUSAGE_SELF: user + system of every thread, so it
includes Mesa llvmpipe's rasterizer threads). Other jobs on the machine stretch the wall
clock a lot (2x on the 2 shared cores) but the CPU time much less, so alternate runs of the
two builds and compare CPU medians. Prints one line:

    CPUAB <plugin> <route> <case> wall med .. min .. ms | cpu med .. min .. ms

    pvpython Testing/Benchmarks/cpu_streamtubes.py --plugin /copy/of/build_a/BundleExplorer.so
    pvpython Testing/Benchmarks/cpu_streamtubes.py --plugin /copy/of/build_b/BundleExplorer.so

DISPLAY must name an X server, as for bench_streamtubes.py.
"""
import argparse
import os
import resource
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bench_streamtubes as bench  # noqa: E402  (the same scene, camera and route setup)


def cpu_s():
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--plugin", required=True)
    ap.add_argument("--case", default="1M", choices=sorted(bench.CASES))
    ap.add_argument("--route", default="streamtubes", choices=bench.ROUTES + ["exactdepth"])
    ap.add_argument("--frames", type=int, default=6)
    ap.add_argument("--warmup", type=int, default=2)
    ap.add_argument("--radius", type=float, default=bench.RADIUS)
    ap.add_argument("--size", type=int, default=1024)
    ap.add_argument("--seed", type=int, default=7)
    args = ap.parse_args()

    from paraview.simple import GetActiveCamera, Delete, GetViews
    view, displays, _ = bench.setup(args, [args.route])
    displays[args.route].Visibility = 1
    for _ in range(1 + args.warmup):  # upload and compile, then warm-up
        bench.timed_frame(view)
    cam = GetActiveCamera()
    wall, cpu = [], []
    for _ in range(args.frames):
        cam.Azimuth(0.5)
        c0 = cpu_s()
        wall.append(bench.timed_frame(view))
        cpu.append(cpu_s() - c0)
    print("CPUAB %s %s %s wall med %.0f min %.0f ms | cpu med %.0f min %.0f ms" % (
        args.plugin, args.route, args.case, 1e3 * statistics.median(wall), 1e3 * min(wall),
        1e3 * statistics.median(cpu), 1e3 * min(cpu)), flush=True)
    for v in list(GetViews()):
        Delete(v)


if __name__ == "__main__":
    main()
