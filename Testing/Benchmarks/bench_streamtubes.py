#!/usr/bin/env pvpython
"""Streamtubes frame-time and memory benchmark against the two routes a ParaView user would
take instead, measured in one run, each route in its own pvpython process (so memory deltas
are not mixed up) on the same display, 1024x1024 by default:

  streamtubes  this plugin's "Streamtubes" representation (TubeRadius r, outline on)
  linestubes   "Surface" with Render Lines As Tubes (LineWidth = the tubes' width in pixels)
  tubefilter   ParaView's Tube filter (12 sides, radius r) shown as "Surface"
  exactdepth   (only when named in --routes) "Streamtubes" with DepthMode "Exact": the ray
               cast's depth per fragment (the streamtubes route keeps the default, Automatic,
               which folds tubes this thin)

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

CASES = {"50k": (50000, 100), "1M": (10000, 101),
         "tiny": (300, 21)}  # tiny: only for run_all.py --quick (a check that it runs, not a figure)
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


def mem_available_mb():
    for line in open("/proc/meminfo"):
        if line.startswith("MemAvailable:"):
            return float(line.split()[1]) / 1024.0
    return 0.0


# Resident memory the Tube route needed per million tube points in the 1M case (12.1M: +1.7 GB),
# to refuse runs this machine cannot hold instead of swapping or being killed.
TUBE_MB_PER_MPOINT = 150.0


def tube_points(case):
    n, m = CASES[case]
    return n * m * 12


def set_camera(view):
    view.CameraPosition = [60, -140, 90]
    view.CameraFocalPoint = [0, 0, 0]
    view.CameraViewUp = [0, 0, 1]
    view.CameraViewAngle = 30


def setup(args, routes):
    """The case's fibers and one view with a display per route (all hidden)."""
    import math
    from paraview.simple import (LoadPlugin, ProgrammableSource, CreateRenderView, Show,
                                 Tube, PassArrays)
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
    set_camera(view)
    # the tubes' width in pixels at the focal distance, for Render Lines As Tubes
    dist = math.sqrt(60 ** 2 + 140 ** 2 + 90 ** 2)
    px_per_mm = args.size / (2 * dist * math.tan(math.radians(15)))
    line_width = builtins.max(1.0, 2 * args.radius * px_per_mm)

    displays = {}
    info = dict(line_width_px=line_width, build_s=0.0, rss0=rss_mb())
    for route in routes:
        if route in ("streamtubes", "exactdepth"):
            # each route shows its own pipeline object (Show returns the same display for
            # the same source and view)
            d = Show(PassArrays(Input=src), view)
            d.SetRepresentationType("Streamtubes")
            d.TubeRadius = args.radius
            d.OutlineWidth = 0.15
            if route == "exactdepth":
                d.DepthMode = "Exact"
        elif route == "linestubes":
            d = Show(PassArrays(Input=src), view)
            d.SetRepresentationType("Surface")
            d.RenderLinesAsTubes = 1
            d.LineWidth = line_width
        else:
            t = Tube(Input=src)
            t.NumberofSides = 12
            t.Radius = args.radius
            t0 = time.perf_counter()
            t.UpdatePipeline()
            info["build_s"] = time.perf_counter() - t0
            info["tube"] = t
            d = Show(t, view)
            d.SetRepresentationType("Surface")
        d.ColorArrayName = [None, ""]  # solid color, ParaView's other defaults
        d.Visibility = 0
        displays[route] = d
    info["src"] = src
    return view, displays, info


def timed_frame(view):
    from paraview.simple import Render
    t0 = time.perf_counter()
    Render(view)
    view.GetRenderWindow().WaitForCompletion()
    return time.perf_counter() - t0


def worker_time(args):
    """Frame times of all routes in one process, frames interleaved round-robin, so that the
    machine's load (shared, 2 cores) weighs on every route alike."""
    from paraview.simple import GetActiveCamera, Delete, GetViews
    routes = args.routes.split(",")
    view, displays, info = setup(args, routes)
    first = {}
    for route in routes:  # first frames: buffer upload, shader compile
        displays[route].Visibility = 1
        first[route] = timed_frame(view)
        displays[route].Visibility = 0
    cam = GetActiveCamera()
    times = {r: [] for r in routes}
    start = time.perf_counter()
    rounds = 0
    while rounds < args.warmup + args.frames:
        cam.Azimuth(0.5)
        for route in routes:
            displays[route].Visibility = 1
            dt = timed_frame(view)
            displays[route].Visibility = 0
            if rounds >= args.warmup:
                times[route].append(dt)
        rounds += 1
        if rounds >= args.warmup + args.min_frames and time.perf_counter() - start > args.budget:
            break
    n, m = CASES[args.case]
    out = dict(case=args.case, fibers=n, points=m, segments=n * (m - 1), build_s=info["build_s"],
               line_width_px=info["line_width_px"], routes={})
    for route in routes:
        t = times[route]
        out["routes"][route] = dict(frames=len(t), median_s=statistics.median(t),
                                    min_s=builtins.min(t), max_s=builtins.max(t),
                                    first_s=first[route])
    for v in list(GetViews()):
        Delete(v)
    print("RESULT " + json.dumps(out), flush=True)


def worker_memory(args):
    """Resident-memory growth of showing one route (to after its first two frames), and the
    route's own buffers."""
    from paraview.simple import Delete, GetViews
    view, displays, info = setup(args, [])
    timed_frame(view)  # the GL context, llvmpipe's threads and JIT are nobody's route
    rss0 = rss_mb()
    from paraview.simple import Show, Tube, PassArrays
    src = info["src"]
    if args.route in ("streamtubes", "exactdepth"):
        d = Show(PassArrays(Input=src), view)
        d.SetRepresentationType("Streamtubes")
        d.TubeRadius = args.radius
        if args.route == "exactdepth":
            d.DepthMode = "Exact"
    elif args.route == "linestubes":
        d = Show(PassArrays(Input=src), view)
        d.SetRepresentationType("Surface")
        d.RenderLinesAsTubes = 1
        d.LineWidth = info["line_width_px"]
    else:
        t = Tube(Input=src)
        t.NumberofSides = 12
        t.Radius = args.radius
        t.UpdatePipeline()
        d = Show(t, view)
        d.SetRepresentationType("Surface")
    d.ColorArrayName = [None, ""]
    if args.route == "streamtubes":
        # Show() of this view's first display reset its camera to the data, closer than the
        # timed view: there Automatic would take exact depth, while the timed view folds these
        # tubes, so the memory is measured for the fold. (With the timed camera instead, every
        # route's RSS grows far more, llvmpipe's scene memory: 1M case +1005 / +699 / +3209 MB
        # for Streamtubes / Lines As Tubes / Tube filter; the buffers do not change.)
        d.DepthMode = "Folded Strip"
    timed_frame(view)
    timed_frame(view)
    rss1 = rss_mb()
    if args.route in ("streamtubes", "exactdepth"):
        d.UpdatePropertyInformation()
        buffers = d.GetProperty("GPUBufferBytes").GetElement(0)
    elif args.route == "linestubes":
        pd = src.GetClientSideObject().GetOutputDataObject(0)
        nseg = pd.GetLines().GetNumberOfConnectivityIds() - pd.GetNumberOfLines()
        buffers = pd.GetNumberOfPoints() * 12 + nseg * 2 * 4  # positions, index pairs
    else:
        pd = t.GetClientSideObject().GetOutputDataObject(0)
        strips = pd.GetStrips()
        polys = pd.GetPolys()
        ntri = (strips.GetNumberOfConnectivityIds() - 2 * strips.GetNumberOfCells() +
                polys.GetNumberOfConnectivityIds() - 2 * polys.GetNumberOfCells())
        gl = pd.GetNumberOfPoints() * (12 + 12) + ntri * 3 * 4  # positions, normals, indices
        buffers = pd.GetActualMemorySize() * 1024.0 + gl      # + the filter's output
    for v in list(GetViews()):
        Delete(v)
    print("RESULT " + json.dumps(dict(case=args.case, route=args.route, rss_mb=rss1 - rss0,
                                      buffers_mb=buffers / 2 ** 20)), flush=True)


def run_worker(args, mode, case, route=None):
    cmd = [args.pvpython, "--force-offscreen-rendering", os.path.abspath(__file__), "--worker", mode,
           "--plugin", args.plugin, "--case", case, "--routes", args.routes, "--size", str(args.size),
           "--warmup", str(args.warmup), "--frames", str(args.frames), "--radius", str(args.radius),
           "--min-frames", str(args.min_frames), "--budget", str(args.budget), "--seed", str(args.seed)]
    if route:
        cmd += ["--route", route]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    lines = [l for l in proc.stdout.splitlines() if l.startswith("RESULT ")]
    if proc.returncode != 0 or not lines:
        print(proc.stdout[-3000:], proc.stderr[-3000:], file=sys.stderr)
        sys.exit("worker %s %s/%s failed (rc %d)" % (mode, case, route, proc.returncode))
    return json.loads(lines[-1][len("RESULT "):])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--plugin", default=os.environ.get("BE_PLUGIN", ""))
    ap.add_argument("--cases", default="50k,1M")
    ap.add_argument("--routes", default=",".join(ROUTES))
    ap.add_argument("--size", type=int, default=1024)
    ap.add_argument("--radius", type=float, default=RADIUS, help="tube radius, mm")
    ap.add_argument("--warmup", type=int, default=1, help="untimed rounds")
    ap.add_argument("--frames", type=int, default=15, help="timed rounds (at most)")
    ap.add_argument("--min-frames", type=int, default=3)
    ap.add_argument("--budget", type=float, default=90.0, help="seconds of timed rounds per case")
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--pvpython", default="pvpython")
    ap.add_argument("--json", default="", help="also write the measured rows to this file (see bejson.py)")
    ap.add_argument("--worker", choices=["time", "memory"], help=argparse.SUPPRESS)
    ap.add_argument("--case", help=argparse.SUPPRESS)
    ap.add_argument("--route", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.worker == "time":
        worker_time(args)
        return
    if args.worker == "memory":
        worker_memory(args)
        return
    if not args.plugin or not os.path.exists(args.plugin):
        sys.exit("--plugin (or BE_PLUGIN) must name the built BundleExplorer.so")

    print("%dx%d, tube radius %.2f mm; each case: frame times interleaved in one process, then "
          "each route's memory in its own process" % (args.size, args.size, args.radius), flush=True)
    ok = True
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import bejson
    json_rows = []
    for case in args.cases.split(","):
        routes = args.routes.split(",")
        if "tubefilter" in routes:
            need = tube_points(case) / 1e6 * TUBE_MB_PER_MPOINT * 1.3
            have = mem_available_mb()
            if need > have:
                print("%s: tube filter route skipped: it needs about %.0f MB, %.0f MB available"
                      % (case, need, have), flush=True)
                routes.remove("tubefilter")
        sub = argparse.Namespace(**vars(args))
        sub.routes = ",".join(routes)
        t0 = time.perf_counter()
        timing = run_worker(sub, "time", case)
        memory = {r: run_worker(sub, "memory", case, r) for r in routes}
        print("%s: %d fibers x %d points, %d segments (Render Lines As Tubes width %.1f px; "
              "tube filter build %.1f s) [%.0f s]"
              % (case, timing["fibers"], timing["points"], timing["segments"],
                 timing["line_width_px"], timing["build_s"], time.perf_counter() - t0))
        for r in routes:
            t = timing["routes"][r]
            mem = memory[r]
            print("  %-12s median %8.1f ms of %2d frames (min %8.1f, max %8.1f, first %8.1f)"
                  "  rss +%7.0f MB  buffers %7.0f MB"
                  % (r, 1e3 * t["median_s"], t["frames"], 1e3 * t["min_s"], 1e3 * t["max_s"],
                     1e3 * t["first_s"], mem["rss_mb"], mem["buffers_mb"]))
        st = timing["routes"].get("streamtubes")
        labels = {"streamtubes": "Streamtubes", "linestubes": "Render Lines As Tubes",
                  "tubefilter": "Tube filter (12 sides)", "exactdepth": "Streamtubes, DepthMode Exactepth"}
        sides = {r: bejson.side(labels[r], seconds=timing["routes"][r]["median_s"], peak_mb=memory[r]["rss_mb"],
                                buffers_mb=memory[r]["buffers_mb"],
                                detail="median of %d frames" % timing["routes"][r]["frames"]) for r in routes}
        json_ratios = []
        if st and "tubefilter" in routes:
            # issue 6: frame time <= 0.5x the Tube filter, <= 1.5x Lines As Tubes; memory <= 0.2x Tube
            tf = timing["routes"]["tubefilter"]
            json_ratios += [
                bejson.ratio("frame / Tube", st["median_s"] / tf["median_s"], "x", "<=", 0.5),
                bejson.ratio("RSS / Tube", memory["streamtubes"]["rss_mb"] / memory["tubefilter"]["rss_mb"], "x", "<=", 0.2),
                bejson.ratio("buffers / Tube", memory["streamtubes"]["buffers_mb"] / memory["tubefilter"]["buffers_mb"],
                             "x", "<=", 0.2)]
        if st and "linestubes" in routes:
            json_ratios.append(bejson.ratio("frame / Lines As Tubes",
                                            st["median_s"] / timing["routes"]["linestubes"]["median_s"], "x", "<=", 1.5))
        if st:
            json_rows.append(bejson.row(
                "Streamtubes, %s segments (%s x %d points), %d²" % (
                    "%.3gM" % (timing["segments"] / 1e6) if timing["segments"] >= 100000 else timing["segments"],
                    "%dk" % (timing["fibers"] // 1000) if timing["fibers"] >= 1000 else timing["fibers"],
                    timing["points"], args.size),
                sides["streamtubes"], [sides[r] for r in routes if r != "streamtubes"], json_ratios,
                "s/frame; memory: RSS growth" + ("" if "tubefilter" in routes else "; Tube filter route skipped (memory)")))
        if not st or not ({"tubefilter", "linestubes"} & set(routes)):
            ok = False  # nothing to compare against: no target can be claimed
            continue
        if "tubefilter" in routes:
            tf = timing["routes"]["tubefilter"]
            rt = st["median_s"] / tf["median_s"]
            rm = memory["streamtubes"]["rss_mb"] / memory["tubefilter"]["rss_mb"]
            rb = memory["streamtubes"]["buffers_mb"] / memory["tubefilter"]["buffers_mb"]
            print("  frame time  streamtubes / tube filter      %.3f  (target <= 0.5: %s)" % (rt, rt <= 0.5))
            print("  memory rss  streamtubes / tube filter      %.3f  (target <= 0.2: %s)" % (rm, rm <= 0.2))
            print("  buffers     streamtubes / tube filter      %.3f  (target <= 0.2: %s)" % (rb, rb <= 0.2))
            ok = ok and rt <= 0.5 and rm <= 0.2 and rb <= 0.2
        if "exactdepth" in routes:
            print("  frame time  exact depth / streamtubes      %.3f  (DepthMode Exact / default; no target)"
                  % (timing["routes"]["exactdepth"]["median_s"] / st["median_s"]))
        if "linestubes" in routes:
            rl = st["median_s"] / timing["routes"]["linestubes"]["median_s"]
            print("  frame time  streamtubes / lines as tubes   %.3f  (target <= 1.5: %s)" % (rl, rl <= 1.5))
            ok = ok and rl <= 1.5
    print("all targets met" if ok else "SOME TARGETS MISSED (or not measured)")
    bejson.write(args.json, "bench_streamtubes", json_rows)


if __name__ == "__main__":
    main()
