#!/usr/bin/env pvpython
"""Streamtubes frame-time and memory benchmark against the two routes a ParaView user would
take instead, measured in one run, each route in its own pvpython process (so memory deltas
are not mixed up) on the same display, 1024x1024 by default:

  streamtubes  this plugin's "Streamtubes" representation (TubeRadius r, outline on)
  linestubes   "Surface" with Render Lines As Tubes (LineWidth = the tubes' width in pixels)
  tubefilter   ParaView's Tube filter (12 sides, radius r) shown as "Surface"

Cases (seeded, smooth bundle-like fibers in a ~100 mm box, r = 0.3 mm, about 5 px wide on
screen): "50k" = 50,000 fibers x 100 points (4.95M segments) and "1M" = 10,000 fibers x 101
points (1.0M segments). Per route: the first render (buffer upload and shader compile),
--warmup untimed frames, then frames until --frames are done or --budget seconds have passed
(at least --min-frames); the camera turns 0.5 degree per frame, and each frame waits for the
GL to finish (glFinish). Prints per-route medians and the ratios the issue asks for:
streamtubes / tubefilter frame time (<= 0.5), streamtubes / linestubes (<= 1.5) and
streamtubes / tubefilter memory (<= 0.2).

Memory is measured twice: "rss" is the growth of the process's resident memory from before
the route is shown (input fibers already generated) to after its first frame, which with
Mesa llvmpipe includes the "GPU" buffers (they live in host memory); "buffers" counts the
route's own data: for streamtubes the mapper's vertex/index buffers (GPUBufferBytes), for
linestubes the same VBO layout the stock mapper uploads (points, index pairs), for
tubefilter the Tube filter's output (host) plus the stock mapper's VBO/IBO for it.

    pvpython Testing/Benchmarks/bench_streamtubes.py --plugin BUILD/lib/paraview-5.11/plugins/BundleExplorer/BundleExplorer.so
    pvpython Testing/Benchmarks/bench_streamtubes.py --plugin ... --cases 1M --frames 5   # quick

DISPLAY must name an X server (Testing/harness/xvfb.sh start DIR; export DISPLAY=...).
"""
import argparse
import builtins
import json
import os
import statistics
import subprocess
import sys
import time

CASES = {"50k": (50000, 100), "1M": (10000, 101)}
ROUTES = ["streamtubes", "linestubes", "tubefilter"]
RADIUS = 0.3

GENERATOR = r"""
import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk, numpy_to_vtkIdTypeArray
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray
n, m, seed = {n}, {m}, {seed}
rng = np.random.default_rng(seed)
# fibers along x through a 100 mm box, bent by a few smooth random modes
s = np.linspace(0.0, 1.0, m, dtype=np.float64)[None, :]
y0 = rng.uniform(-25, 25, (n, 1)); z0 = rng.uniform(-25, 25, (n, 1))
pts = np.empty((n, m, 3), dtype=np.float32)
pts[:, :, 0] = -50.0 + 100.0 * s + rng.normal(0, 1.0, (n, 1))
pts[:, :, 1] = y0 + 12.0 * np.sin(np.pi * s * rng.uniform(0.5, 1.5, (n, 1)) + rng.uniform(0, 6.3, (n, 1)))
pts[:, :, 2] = z0 + 8.0 * np.sin(2 * np.pi * s * rng.uniform(0.3, 1.0, (n, 1)) + rng.uniform(0, 6.3, (n, 1)))
out = self.GetPolyDataOutput()
p = vtkPoints()
p.SetData(numpy_to_vtk(pts.reshape(-1, 3), deep=1))
offsets = numpy_to_vtkIdTypeArray(np.arange(0, n * m + 1, m, dtype=np.int64), deep=1)
conn = numpy_to_vtkIdTypeArray(np.arange(n * m, dtype=np.int64), deep=1)
cells = vtkCellArray()
cells.SetData(offsets, conn)
out.SetPoints(p)
out.SetLines(cells)
"""


def rss_mb():
    for line in open("/proc/self/status"):
        if line.startswith("VmRSS:"):
            return float(line.split()[1]) / 1024.0
    return 0.0


def worker(args):
    from paraview.simple import (LoadPlugin, ProgrammableSource, CreateRenderView, Show,
                                 Tube, Render, GetActiveCamera, Delete, GetViews)
    LoadPlugin(args.plugin, remote=False, ns={})
    n, m = CASES[args.case]
    src = ProgrammableSource()
    src.OutputDataSetType = "vtkPolyData"
    src.Script = GENERATOR.format(n=n, m=m, seed=args.seed)
    src.UpdatePipeline()

    view = CreateRenderView()
    view.ViewSize = [args.size, args.size]
    view.OrientationAxesVisibility = 0
    try:
        view.UseColorPaletteForBackground = 0
    except AttributeError:
        pass
    view.Background = [0.1, 0.1, 0.12]
    view.CameraPosition = [60, -140, 90]
    view.CameraFocalPoint = [0, 0, 0]
    view.CameraViewUp = [0, 0, 1]
    view.CameraViewAngle = 30
    # tube width in pixels at the focal distance, for Render Lines As Tubes
    import math
    dist = math.sqrt(60 ** 2 + 140 ** 2 + 90 ** 2)
    px_per_mm = args.size / (2 * dist * math.tan(math.radians(15)))
    line_width = builtins.max(1.0, 2 * RADIUS * px_per_mm)

    rss0 = rss_mb()
    build_s = 0.0
    buffers = 0.0
    if args.route == "streamtubes":
        d = Show(src, view)
        d.SetRepresentationType("Streamtubes")
        d.TubeRadius = RADIUS
        d.OutlineWidth = 0.15
    elif args.route == "linestubes":
        d = Show(src, view)
        d.SetRepresentationType("Surface")
        d.RenderLinesAsTubes = 1
        d.LineWidth = line_width
    else:
        t = Tube(Input=src)
        t.NumberofSides = 12
        t.Radius = RADIUS
        t0 = time.perf_counter()
        t.UpdatePipeline()
        build_s = time.perf_counter() - t0
        d = Show(t, view)
        d.SetRepresentationType("Surface")
    d.Specular = 0.3
    d.ColorArrayName = [None, ""]
    rw = view.GetRenderWindow()

    def frame():
        t0 = time.perf_counter()
        Render(view)
        rw.WaitForCompletion()
        return time.perf_counter() - t0

    first = frame()
    rss1 = rss_mb()
    # the routes' own buffers
    if args.route == "streamtubes":
        d.UpdatePropertyInformation()
        buffers = d.GetProperty("GPUBufferBytes").GetElement(0)
    elif args.route == "linestubes":
        pd = src.GetClientSideObject().GetOutputDataObject(0)
        npts = pd.GetNumberOfPoints()
        nseg = pd.GetLines().GetNumberOfConnectivityIds() - pd.GetNumberOfLines()
        buffers = npts * 12 + nseg * 2 * 4
    else:
        pd = t.GetClientSideObject().GetOutputDataObject(0)
        npts = pd.GetNumberOfPoints()
        strips = pd.GetStrips()
        ntri = strips.GetNumberOfConnectivityIds() - 2 * strips.GetNumberOfCells()
        polys = pd.GetPolys()
        ntri += polys.GetNumberOfConnectivityIds() - 2 * polys.GetNumberOfCells()
        gl = npts * (12 + 12) + ntri * 3 * 4  # positions, normals, triangle indices
        buffers = pd.GetActualMemorySize() * 1024.0 + gl

    cam = GetActiveCamera()
    for _ in range(args.warmup):
        cam.Azimuth(0.5)
        frame()
    times = []
    start = time.perf_counter()
    while len(times) < args.frames and (len(times) < args.min_frames or
                                         time.perf_counter() - start < args.budget):
        cam.Azimuth(0.5)
        times.append(frame())
    result = dict(case=args.case, route=args.route, fibers=n, points=m, segments=n * (m - 1),
                  build_s=build_s, first_s=first, frames=len(times),
                  median_s=statistics.median(times), min_s=builtins.min(times),
                  rss_mb=rss1 - rss0, buffers_mb=buffers / 2 ** 20, line_width_px=line_width)
    for v in list(GetViews()):
        Delete(v)
    print("RESULT " + json.dumps(result), flush=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--plugin", default=os.environ.get("BE_PLUGIN", ""))
    ap.add_argument("--cases", default="50k,1M")
    ap.add_argument("--routes", default=",".join(ROUTES))
    ap.add_argument("--size", type=int, default=1024)
    ap.add_argument("--warmup", type=int, default=1)
    ap.add_argument("--frames", type=int, default=15)
    ap.add_argument("--min-frames", type=int, default=3)
    ap.add_argument("--budget", type=float, default=30.0, help="seconds of timed frames per route")
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--pvpython", default="pvpython")
    ap.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--case", help=argparse.SUPPRESS)
    ap.add_argument("--route", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.worker:
        worker(args)
        return
    if not args.plugin or not os.path.exists(args.plugin):
        sys.exit("--plugin (or BE_PLUGIN) must name the built BundleExplorer.so")

    results = {}
    for case in args.cases.split(","):
        for route in args.routes.split(","):
            cmd = [args.pvpython, "--force-offscreen-rendering", os.path.abspath(__file__), "--worker",
                   "--plugin", args.plugin, "--case", case, "--route", route, "--size", str(args.size),
                   "--warmup", str(args.warmup), "--frames", str(args.frames),
                   "--min-frames", str(args.min_frames), "--budget", str(args.budget),
                   "--seed", str(args.seed)]
            t0 = time.perf_counter()
            proc = subprocess.run(cmd, capture_output=True, text=True)
            lines = [l for l in proc.stdout.splitlines() if l.startswith("RESULT ")]
            if proc.returncode != 0 or not lines:
                print(proc.stdout[-2000:], proc.stderr[-2000:], file=sys.stderr)
                sys.exit("worker %s/%s failed (rc %d)" % (case, route, proc.returncode))
            r = json.loads(lines[-1][len("RESULT "):])
            results[(case, route)] = r
            print("%-4s %-12s frames %2d  median %8.1f ms  (min %8.1f, first %8.1f, build %6.1f s)"
                  "  rss +%7.0f MB  buffers %7.0f MB   [%.0f s]"
                  % (case, route, r["frames"], 1e3 * r["median_s"], 1e3 * r["min_s"],
                     1e3 * r["first_s"], r["build_s"], r["rss_mb"], r["buffers_mb"],
                     time.perf_counter() - t0), flush=True)

    print()
    ok = True
    for case in args.cases.split(","):
        st = results.get((case, "streamtubes"))
        lt = results.get((case, "linestubes"))
        tf = results.get((case, "tubefilter"))
        if not st:
            continue
        print("%s (%d fibers x %d points, %d segments, %dx%d):"
              % (case, st["fibers"], st["points"], st["segments"], args.size, args.size))
        if tf:
            rt = st["median_s"] / tf["median_s"]
            rm = st["rss_mb"] / tf["rss_mb"] if tf["rss_mb"] > 0 else float("nan")
            rb = st["buffers_mb"] / tf["buffers_mb"]
            print("  frame time streamtubes / tube filter       %.3f  (<= 0.5: %s)" % (rt, rt <= 0.5))
            print("  memory     streamtubes / tube filter  rss  %.3f  (<= 0.2: %s)" % (rm, rm <= 0.2))
            print("  memory     streamtubes / tube filter  data %.3f  (<= 0.2: %s)" % (rb, rb <= 0.2))
            ok = ok and rt <= 0.5 and rm <= 0.2 and rb <= 0.2
        if lt:
            rl = st["median_s"] / lt["median_s"]
            print("  frame time streamtubes / lines as tubes    %.3f  (<= 1.5: %s)" % (rl, rl <= 1.5))
            ok = ok and rl <= 1.5
    print("all targets met" if ok else "SOME TARGETS MISSED")


if __name__ == "__main__":
    main()
