#!/usr/bin/env pvpython
"""Fiber Hull frame time against ParaView's plain Surface representation of the same hull and
fibers, measured in the same process, rounds interleaved (every configuration renders a frame,
then the next round), medians over the rounds. The camera turns by one degree before every
frame, so each frame really renders (no cached image).

Scene: the phantom (--fibers fibers), the hull of bundle 0 with its Overlap against bundle 1,
both bundles as lines (--fibers-as streamtubes: as the plugin's Streamtubes, the paper's
focus-and-context scene; lines, the default, leave the hull's share of the frame largest);
window --size (default 1024 x 1024, the paper's resolution).
Configurations: Surface; Fiber Hull without silhouettes; Fiber Hull with silhouettes (1.5 px)
(for the uncut and the marker-cut hull also with the silhouettes' own hull depth pass,
BE_SILHOUETTE_DEPTH_PASS=1, instead of the hull's own draw) and each cutaway mode (the
view-centre and view-vector cuts also with FarWallOnly off: no far-wall depth pass) (the partly transparent ones take the blended route: the hull is the
only translucent object), the translucent ones also with DitheredTransparency and two with
AlwaysDepthPeel (ParaView's depth peeling); translucent Surface for scale (what depth
peeling costs ParaView's own representation) and the hull hidden (what the rest of the frame
costs); the ratio to Surface is printed for each. --pass-times prints, instead, what each of
the plugin's own passes costs per configuration.

    pvpython Testing/Benchmarks/bench_fiber_hull.py --plugin BUILD/lib/paraview-5.11/plugins/BundleExplorer/BundleExplorer.so
"""
import argparse
import os
import statistics
import time

from paraview.simple import *

ap = argparse.ArgumentParser()
ap.add_argument("--plugin", required=True)
ap.add_argument("--fibers", type=int, default=400)
ap.add_argument("--size", type=int, nargs=2, default=[1024, 1024])
ap.add_argument("--rounds", type=int, default=15)
ap.add_argument("--fibers-as", choices=["lines", "streamtubes"], default="lines")
ap.add_argument("--json", default="", help="also write the measured row to this file (see bejson.py)")
ap.add_argument("--pass-times", action="store_true",
                help="instead of frame times: what each of the plugin's own passes costs, per "
                     "configuration (BE_SILHOUETTE_TIMING: glFinish() around each pass, so the "
                     "frames stall; medians over the rounds)")
args = ap.parse_args()
if args.pass_times:
    os.environ["BE_SILHOUETTE_TIMING"] = "1"  # (read once, at the first frame)
LoadPlugin(args.plugin, remote=False, ns=globals())

ph = HARDIPhantom(NumberOfFibers=args.fibers)
fibers = OutputPort(ph, 1)
b0 = Threshold(Input=fibers, Scalars=["CELLS", "Bundle"], LowerThreshold=0, UpperThreshold=0)
b1 = Threshold(Input=fibers, Scalars=["CELLS", "Bundle"], LowerThreshold=1, UpperThreshold=1)
marked = BundleIntersection(Input=FiberHull(Input=b0), Bundle=b1)
marked.UpdatePipeline()
info = marked.GetDataInformation()
b = info.GetBounds()
center = [(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2]

view = CreateRenderView()
view.ViewSize = args.size
view.OrientationAxesVisibility = 0
fd = Show(fibers, view)
fd.ColorArrayName = ["CELLS", "Bundle"]
if args.fibers_as == "streamtubes":
    fd.SetRepresentationType("Streamtubes")
hd = Show(marked, view)
hd.ColorArrayName = ["POINTS", ""]
view.CameraPosition = [center[0] + 15, center[1] - 110, center[2] + 80]
view.CameraFocalPoint = center
view.CameraViewUp = [0, 0, 1]
Render(view)
print("hull: %d points, %d cells; fibers: %d points as %s; window %dx%d"
      % (info.GetNumberOfPoints(), info.GetNumberOfCells(), fibers.GetDataInformation().GetNumberOfPoints(),
         args.fibers_as, args.size[0], args.size[1]), flush=True)

configs = [
    ("Surface", dict(rep="Surface")),
    ("Fiber Hull, no silhouettes", dict(rep="Fiber Hull", SilhouetteWidth=0, CutawayMode="None")),
    ("Fiber Hull, silhouettes", dict(rep="Fiber Hull", SilhouetteWidth=1.5, CutawayMode="None")),
    ("silhouettes, own depth pass", dict(rep="Fiber Hull", SilhouetteWidth=1.5, CutawayMode="None",
                                         separate=1)),
    ("Marker", dict(rep="Fiber Hull", SilhouetteWidth=1.5, CutawayMode="Marker",
                    MarkerPosition=[center[0], center[1], b[5]], MarkerRadius=8)),
    ("Marker, own depth pass", dict(rep="Fiber Hull", SilhouetteWidth=1.5, CutawayMode="Marker",
                                    MarkerPosition=[center[0], center[1], b[5]], MarkerRadius=8,
                                    separate=1)),
    ("ViewCenter", dict(rep="Fiber Hull", SilhouetteWidth=1.5, CutawayMode="ViewCenter")),
    ("ViewVector", dict(rep="Fiber Hull", SilhouetteWidth=1.5, CutawayMode="ViewVector")),
    ("ViewCenter, FarWallOnly off", dict(rep="Fiber Hull", SilhouetteWidth=1.5, CutawayMode="ViewCenter",
                                         FarWallOnly=0)),
    ("ViewVector, FarWallOnly off", dict(rep="Fiber Hull", SilhouetteWidth=1.5, CutawayMode="ViewVector",
                                         FarWallOnly=0)),
    ("Plane", dict(rep="Fiber Hull", SilhouetteWidth=1.5, CutawayMode="Plane", PlaneOrigin=center)),
    ("Plane + intersection marking", dict(rep="Fiber Hull", SilhouetteWidth=1.5, CutawayMode="Plane",
                                          PlaneOrigin=center, IntersectionMarking=1)),
    ("ViewCenter, AlwaysDepthPeel", dict(rep="Fiber Hull", SilhouetteWidth=1.5, CutawayMode="ViewCenter",
                                         AlwaysDepthPeel=1)),
    ("ViewVector, AlwaysDepthPeel", dict(rep="Fiber Hull", SilhouetteWidth=1.5, CutawayMode="ViewVector",
                                         AlwaysDepthPeel=1)),
    ("ViewCenter, dithered", dict(rep="Fiber Hull", SilhouetteWidth=1.5, CutawayMode="ViewCenter",
                                  DitheredTransparency=1)),
    ("ViewVector, dithered", dict(rep="Fiber Hull", SilhouetteWidth=1.5, CutawayMode="ViewVector",
                                  DitheredTransparency=1)),
    ("Plane + marking, dithered", dict(rep="Fiber Hull", SilhouetteWidth=1.5, CutawayMode="Plane",
                                       PlaneOrigin=center, IntersectionMarking=1, DitheredTransparency=1)),
    ("Surface, Opacity 0.6 (for scale)", dict(rep="Surface", Opacity=0.6)),
    ("hull hidden (for scale)", dict(rep="Surface", hidden=1)),
]


def apply(cfg):
    # the silhouettes' own hull depth pass instead of the hull's own draw (opaque hulls; read
    # by the rendering process every frame)
    os.environ["BE_SILHOUETTE_DEPTH_PASS"] = str(cfg.get("separate", 0))
    hd.Visibility = 0 if cfg.get("hidden") else 1
    hd.SetRepresentationType(cfg["rep"])
    hd.Opacity = cfg.get("Opacity", 1.0)
    if cfg["rep"] == "Fiber Hull":
        hd.DitheredTransparency = cfg.get("DitheredTransparency", 0)
        hd.AlwaysDepthPeel = cfg.get("AlwaysDepthPeel", 0)
        hd.FarWallOnly = cfg.get("FarWallOnly", 1)
    for k, v in cfg.items():
        if k not in ("rep", "Opacity", "DitheredTransparency", "AlwaysDepthPeel", "FarWallOnly", "separate",
                     "hidden"):
            setattr(hd, k, v)
    if "IntersectionMarking" not in cfg and cfg["rep"] == "Fiber Hull":
        hd.IntersectionMarking = 0


times = {name: [] for name, _ in configs}
for name, cfg in configs:  # warm-up: shaders compiled, buffers built
    apply(cfg)
    Render(view)
    Render(view)
cam = GetActiveCamera()


def pass_times():
    """Each Fiber Hull configuration's rounds with the plugin's pass timing on: its prints
    (fd 2, from C++) go to a file, read back per configuration."""
    import re
    import sys
    import tempfile
    print("%-32s %s" % ("configuration", "median ms per pass"))
    for name, cfg in configs:
        if cfg["rep"] != "Fiber Hull":
            continue
        sys.stderr.flush()
        saved = os.dup(2)
        with tempfile.TemporaryFile(mode="w+") as log:
            os.dup2(log.fileno(), 2)
            try:
                apply(cfg)
                Render(view)  # (the switch; its passes count as one more round)
                for r in range(args.rounds):
                    cam.Azimuth(1.0)
                    Render(view)
            finally:
                sys.stderr.flush()
                os.dup2(saved, 2)
                os.close(saved)
            log.seek(0)
            passes = {}
            for line in log:
                if line.startswith("[beSilhouette] "):
                    for part in line[len("[beSilhouette] "):].strip().split(", "):
                        m = re.match(r"(.*?) ([0-9.]+) ms$", part)
                        if m:
                            passes.setdefault(m.group(1), []).append(float(m.group(2)))
        print("%-32s %s" % (name, "; ".join("%s %.1f" % (k, statistics.median(v))
                                            for k, v in passes.items()) or "-"), flush=True)


def report():
    for r in range(args.rounds):
        for name, cfg in configs:
            apply(cfg)
            Render(view)  # settle the switch outside the timing
            cam.Azimuth(1.0)
            t = time.perf_counter()
            Render(view)
            times[name].append(time.perf_counter() - t)

    base = statistics.median(times["Surface"])
    print("%-32s %10s %8s" % ("configuration", "median ms", "ratio"))
    for name, _ in configs:
        m = statistics.median(times[name])
        print("%-32s %10.1f %8.2f" % (name, 1000 * m, m / base), flush=True)
    if args.json:
        import sys
        sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
        import bejson
        # issue 7: with cutaways on, frame time <= 1.3x plain Surface (the other configurations have
        # no target; translucent Surface is there for scale)
        ratios = []
        for name, cfg in configs[1:]:
            cut = cfg.get("CutawayMode", "None") != "None" and not cfg.get("separate")
            ratios.append(bejson.ratio(name, statistics.median(times[name]) / base, "x",
                                       "<=" if cut else None, 1.3 if cut else None))
        hull_ms = [statistics.median(times[n]) for n, c in configs if c["rep"] == "Fiber Hull"]
        bejson.write(args.json, "bench_fiber_hull", [bejson.row(
            "Fiber Hull representation vs Surface, %dx%d, fibers as %s" % (args.size[0], args.size[1], args.fibers_as),
            bejson.side("Fiber Hull (%d configurations)" % len(hull_ms), seconds=min(hull_ms),
                        detail="fastest %.1f ms, slowest %.1f ms per frame" % (1e3 * min(hull_ms), 1e3 * max(hull_ms))),
            [bejson.side("Surface", seconds=base)], ratios,
            "frame-time ratios to Surface, medians of %d rounds" % args.rounds)])


if args.pass_times:
    pass_times()
else:
    report()
for v in list(GetViews()):
    Delete(v)
for p in list(GetSources().values()):
    Delete(p)
