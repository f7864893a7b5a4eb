#!/usr/bin/env pvpython
"""Hull and distance benchmarks, each against the route a ParaView user has without the plugin,
measured in the same run, every pipeline in a fresh pvpython process.

hull:      100k fibers x 100 points (a seeded curved bundle, 1 mm steps). Fiber Hull at its
           defaults against Gaussian Resampling (splat the fiber points to an image at the same
           1 mm voxel) -> Contour -> Smooth (20 iterations). Time of the pipeline alone (the
           fibers are read first) and its peak memory: VmHWM after the run minus the resident
           size before it (VmHWM reset through /proc/self/clear_refs).
distance:  1M points (10k fibers x 100) against a ~100k-triangle surface (the hull of those
           fibers). Fiber Distance (Surface input) against vtkImplicitPolyDataDistance through
           vtkSampleImplicitFunctionFilter; VTK's route takes minutes for 1M points, so it runs
           on a seeded random subset (--vtk-points) of the same points and its per-point time is
           scaled; its distances on that subset also check ours (<= 0.05 mm).

Wall time on a shared machine depends on the load: CPU time is printed too.

    pvpython Testing/Benchmarks/bench_geometry.py --plugin BUILD/lib/paraview-5.11/plugins/BundleExplorer/BundleExplorer.so
    pvpython bench_geometry.py --plugin ... --cases hull --fibers 20000      # quick run
"""
import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time


def rss_mb():
    for line in open("/proc/self/status"):
        if line.startswith("VmRSS:"):
            return float(line.split()[1]) / 1024.0
    return 0.0


def hwm_mb():
    for line in open("/proc/self/status"):
        if line.startswith("VmHWM:"):
            return float(line.split()[1]) / 1024.0
    return 0.0


def reset_hwm():
    try:
        with open("/proc/self/clear_refs", "w") as f:
            f.write("5")
        return True
    except OSError:
        return False


def cpu_s():
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


def make_fibers(n, m, seed):
    """n fibers x m points, 1 mm apart, in a bundle of radius 10 mm bent along a 90 degree arc
    of radius 60 mm, each fiber wobbling sideways."""
    import numpy as np
    rng = np.random.default_rng(seed)
    r = 10.0 * np.sqrt(rng.uniform(0, 1, n))
    th = rng.uniform(0, 2 * np.pi, n)
    ph = rng.uniform(0, 2 * np.pi, n)
    s = np.arange(m, dtype=float)                       # arc length, mm
    ang = s / 60.0                                      # 100 mm of arc: about 95 degrees
    u = r[:, None] * np.cos(th)[:, None] + 1.0 * np.sin(s[None, :] / 9.0 + ph[:, None])
    v = r[:, None] * np.sin(th)[:, None]
    R = 60.0 + u                                        # radial offset in the arc's plane
    pts = np.empty((n, m, 3), np.float32)
    pts[:, :, 0] = R * np.cos(ang[None, :])
    pts[:, :, 1] = R * np.sin(ang[None, :])
    pts[:, :, 2] = v
    return pts.reshape(-1, 3)


def write_fibers(path, n, m, seed):
    import numpy as np
    from vtkmodules.util.numpy_support import numpy_to_vtk, numpy_to_vtkIdTypeArray
    from vtkmodules.vtkCommonCore import vtkPoints
    from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
    from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter
    pts = make_fibers(n, m, seed)
    pd = vtkPolyData()
    p = vtkPoints()
    p.SetData(numpy_to_vtk(pts, deep=True))
    pd.SetPoints(p)
    ca = vtkCellArray()
    ca.SetData(numpy_to_vtkIdTypeArray(np.arange(0, n * m + 1, m, dtype=np.int64), deep=True),
               numpy_to_vtkIdTypeArray(np.arange(n * m, dtype=np.int64), deep=True))
    pd.SetLines(ca)
    w = vtkXMLPolyDataWriter()
    w.SetFileName(path)
    w.SetInputData(pd)
    w.SetDataModeToAppended()
    w.EncodeAppendedDataOff()
    w.SetCompressorTypeToNone()
    w.Write()


# --- workers (one per process) -----------------------------------------------------------------
def worker(args):
    from paraview.simple import LoadPlugin, XMLPolyDataReader
    import paraview.simple as ps
    if args.plugin:
        LoadPlugin(args.plugin, remote=False, ns=globals())
    out = {"worker": args.worker}
    if args.worker in ("hull-be", "hull-splat", "hull-interpolator"):
        def pipeline(src, voxel):
            if args.worker == "hull-be":
                return globals()["FiberHull"](Input=src, VoxelSize=voxel)
            # The routes without the plugin: the fiber points to an image at the same voxel
            # size (Gaussian Resampling, or Point Volume Interpolator with a Gaussian kernel),
            # Contour, Smooth.
            src.UpdatePipeline()
            b = src.GetDataInformation().GetBounds()
            pad = 3.0
            ext = [b[0] - pad, b[1] + pad, b[2] - pad, b[3] + pad, b[4] - pad, b[5] + pad]
            dims = [int((ext[2 * k + 1] - ext[2 * k]) / voxel) + 1 for k in range(3)]
            out["image_dims"] = dims
            if args.worker == "hull-splat":
                diag = sum((ext[2 * k + 1] - ext[2 * k]) ** 2 for k in range(3)) ** 0.5
                img = ps.GaussianResampling(Input=src, ResamplingGrid=dims, ExtenttoResample=ext,
                                            GaussianSplatRadius=2.0 * voxel / diag, ScaleSplats=0,
                                            SplatAccumulationMode="Max")
                field = "SplatterValues"
            else:
                img = ps.PointVolumeInterpolator(Input=src, Source="Bounded Volume", Kernel="GaussianKernel")
                img.Kernel.Radius = 2.0 * voxel
                img.Source.Origin = ext[0::2]
                img.Source.Scale = [ext[1] - ext[0], ext[3] - ext[2], ext[5] - ext[4]]
                img.Source.Resolution = [d - 1 for d in dims]
                img.NullPointsStrategy = "Null Value"
                # a density: splat a constant
                calc = ps.Calculator(Input=src, ResultArrayName="one", Function="1")
                img.Input = calc
                field = "one"
            c = ps.Contour(Input=img, ContourBy=["POINTS", field], Isosurfaces=[0.3])
            return ps.Smooth(Input=c, NumberofIterations=20)
        # Warm-up on a tiny input: code pages and one-time set-up are not the pipeline's memory.
        warm = pipeline(ps.Line(Point1=[0, 0, 0], Point2=[10, 0, 0], Resolution=20), 1.0)
        warm.UpdatePipeline()
        rd = XMLPolyDataReader(FileName=[args.fibers_file])
        rd.UpdatePipeline()
        before, c0 = rss_mb(), cpu_s()
        out["hwm_reset"] = reset_hwm()
        t0 = time.perf_counter()
        last = pipeline(rd, args.voxel)
        last.UpdatePipeline()
        out["seconds"] = time.perf_counter() - t0
        out["cpu_seconds"] = cpu_s() - c0
        out["peak_mb"] = hwm_mb() - before
        info = last.GetDataInformation()
        out["triangles"] = info.GetNumberOfCells()
        out["input_points"] = rd.GetDataInformation().GetNumberOfPoints()
    elif args.worker == "make-surface":
        rd = XMLPolyDataReader(FileName=[args.fibers_file])
        h = globals()["FiberHull"](Input=rd, VoxelSize=args.surface_voxel)
        ps.SaveData(args.surface_file, proxy=h)
        out["triangles"] = h.GetDataInformation().GetNumberOfCells()
    elif args.worker in ("distance-be", "distance-vtk"):
        import numpy as np
        from paraview import servermanager
        from vtkmodules.util.numpy_support import vtk_to_numpy, numpy_to_vtk
        rd = XMLPolyDataReader(FileName=[args.fibers_file])
        sf = XMLPolyDataReader(FileName=[args.surface_file])
        rd.UpdatePipeline()
        sf.UpdatePipeline()
        n = rd.GetDataInformation().GetNumberOfPoints()
        out["points"] = n
        out["triangles"] = sf.GetDataInformation().GetNumberOfCells()
        rng = np.random.default_rng(11)
        sample = np.sort(rng.choice(n, size=min(args.vtk_points, n), replace=False))
        if args.worker == "distance-be":
            c0 = cpu_s()
            t0 = time.perf_counter()
            d = globals()["FiberDistance"](Input=rd, Surface=sf)
            d.UpdatePipeline()
            out["seconds"] = time.perf_counter() - t0
            out["cpu_seconds"] = cpu_s() - c0
            got = vtk_to_numpy(servermanager.Fetch(d).GetPointData().GetArray("HullDistance"))
            np.save(args.sample_file, got[sample].astype(np.float64))
        else:
            from vtkmodules.vtkCommonCore import vtkPoints
            from vtkmodules.vtkCommonDataModel import vtkPolyData
            from vtkmodules.vtkFiltersCore import vtkImplicitPolyDataDistance, vtkTriangleFilter
            from vtkmodules.vtkFiltersGeneral import vtkSampleImplicitFunctionFilter
            fib = servermanager.Fetch(rd)
            surf = servermanager.Fetch(sf)
            P = vtk_to_numpy(fib.GetPoints().GetData())[sample].astype(np.float64)
            pd = vtkPolyData()
            p = vtkPoints()
            p.SetData(numpy_to_vtk(P, deep=True))
            pd.SetPoints(p)
            c0 = cpu_s()
            t0 = time.perf_counter()
            f = vtkImplicitPolyDataDistance()
            f.SetInput(surf)
            s = vtkSampleImplicitFunctionFilter()
            s.SetImplicitFunction(f)
            s.SetInputData(pd)
            s.ComputeGradientsOff()
            s.Update()
            out["seconds_subset"] = time.perf_counter() - t0
            out["cpu_seconds_subset"] = cpu_s() - c0
            out["subset"] = len(sample)
            out["seconds"] = out["seconds_subset"] * n / len(sample)
            out["cpu_seconds"] = out["cpu_seconds_subset"] * n / len(sample)
            ref = vtk_to_numpy(s.GetOutput().GetPointData().GetArray("Implicit scalars")).astype(np.float64)
            np.save(args.sample_file + ".vtk.npy", ref)
    print("RESULT " + json.dumps(out), flush=True)


def run_worker(args, name, **extra):
    cmd = [args.pvpython, os.path.abspath(__file__), "--worker", name, "--plugin", args.plugin,
           "--voxel", str(args.voxel), "--vtk-points", str(args.vtk_points),
           "--surface-voxel", str(args.surface_voxel)]
    # (vtkpython aborts on an empty command-line argument: pass only the files given)
    for key, flag in (("fibers", "--fibers-file"), ("surface", "--surface-file"), ("sample", "--sample-file")):
        if extra.get(key):
            cmd += [flag, extra[key]]
    res = subprocess.run(cmd, capture_output=True, text=True)
    for line in res.stdout.splitlines():
        if line.startswith("RESULT "):
            return json.loads(line[7:])
    sys.stderr.write(res.stdout[-3000:] + res.stderr[-3000:])
    raise RuntimeError("worker %s failed (rc %d)" % (name, res.returncode))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--plugin", default=os.environ.get("BE_PLUGIN", ""))
    ap.add_argument("--pvpython", default="pvpython")
    ap.add_argument("--cases", default="hull,distance")
    ap.add_argument("--fibers", type=int, default=100000, help="hull case: number of fibers")
    ap.add_argument("--points", type=int, default=100, help="points per fiber")
    ap.add_argument("--distance-fibers", type=int, default=10000)
    ap.add_argument("--voxel", type=float, default=1.0, help="baseline image voxel (mm); Fiber Hull's default is 1 mm here")
    ap.add_argument("--surface-voxel", type=float, default=0.45, help="voxel of the distance case's surface (about 100k triangles)")
    ap.add_argument("--vtk-points", type=int, default=20000)
    ap.add_argument("--baselines", default="hull-splat,hull-interpolator")
    ap.add_argument("--workdir", default=tempfile.gettempdir())
    ap.add_argument("--keep", action="store_true", help="keep the generated files")
    ap.add_argument("--json", default="", help="also write the measured rows to this file (see bejson.py)")
    # worker mode
    ap.add_argument("--worker", default="")
    ap.add_argument("--fibers-file", default="")
    ap.add_argument("--surface-file", default="")
    ap.add_argument("--sample-file", default="")
    args = ap.parse_args()
    if args.worker:
        return worker(args)
    import numpy as np
    if not args.plugin:
        sys.exit("--plugin (or BE_PLUGIN) must name BundleExplorer.so")
    ok = True
    files = []
    json_rows = []
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import bejson
    cases = args.cases.split(",")
    if "hull" in cases:
        f = os.path.join(args.workdir, "bench_hull_%d_%d.vtp" % (args.fibers, args.points))
        write_fibers(f, args.fibers, args.points, 1)
        files.append(f)
        be = run_worker(args, "hull-be", fibers=f)
        print("hull of %d fibers x %d points (%d points), voxel %.2f mm:" % (args.fibers, args.points, be["input_points"], args.voxel))
        rows = [(be, "Fiber Hull")]
        for name, label in (("hull-splat", "Gaussian Resampling+Contour+Smooth"),
                            ("hull-interpolator", "Point Volume Interpolator+Contour+Smooth")):
            if name in args.baselines.split(","):
                rows.append((run_worker(args, name, fibers=f), label))
        for r, label in rows:
            print("  %-42s %7.2f s wall %7.2f s CPU %8.1f MB peak %8d triangles%s" % (
                label, r["seconds"], r["cpu_seconds"], r["peak_mb"], r["triangles"],
                "  (image %s)" % "x".join(map(str, r["image_dims"])) if "image_dims" in r else ""))
        print("  %-28s %s" % ("Fiber Hull <= 2 s", "yes" if be["seconds"] <= 2.0 else "NO"))
        ok = ok and be["seconds"] <= 2.0
        # issue 5: <= 2 s, >= 5x faster with <= 1/5 the peak memory of the route without the plugin
        hull_ratios = [bejson.ratio("Fiber Hull time", be["seconds"], "s", "<=", 2.0)]
        for r, label in rows[1:]:
            hull_ratios += [bejson.ratio("vs %s" % label.split("+")[0], r["seconds"] / be["seconds"], "x faster", ">=", 5),
                            bejson.ratio("peak memory / %s" % label.split("+")[0],
                                         max(be["peak_mb"], 1e-3) / max(r["peak_mb"], 1e-3), "x", "<=", 0.2)]
        json_rows.append(bejson.row(
            "Fiber Hull, %dk fibers x %d points, %g mm" % (args.fibers // 1000, args.points, args.voxel)
            if args.fibers >= 1000 else "Fiber Hull, %d fibers x %d points, %g mm" % (args.fibers, args.points, args.voxel),
            bejson.side("Fiber Hull", seconds=be["seconds"], cpu_seconds=be["cpu_seconds"], peak_mb=be["peak_mb"],
                        detail="%d triangles" % be["triangles"]),
            [bejson.side(label, seconds=r["seconds"], cpu_seconds=r["cpu_seconds"], peak_mb=r["peak_mb"],
                         detail="%d triangles" % r["triangles"]) for r, label in rows[1:]],
            hull_ratios, "peak memory: VmHWM growth during the pipeline"))
        for r, label in rows[1:]:
            speed, cpu = r["seconds"] / be["seconds"], r["cpu_seconds"] / be["cpu_seconds"]
            mem = r["peak_mb"] / max(be["peak_mb"], 1e-3)
            print("  vs %s: %.1fx faster (CPU %.1fx), %.2fx the peak memory -> >= 5x faster %s, <= 1/5 memory %s" % (
                label, speed, cpu, 1 / mem if mem > 0 else float("inf"), "yes" if speed >= 5 else "NO",
                "yes" if mem >= 5 else "NO"))
            ok = ok and speed >= 5 and mem >= 5
    if "distance" in cases:
        f = os.path.join(args.workdir, "bench_distance_%d_%d.vtp" % (args.distance_fibers, args.points))
        s = os.path.join(args.workdir, "bench_distance_surface.vtp")
        sample = os.path.join(args.workdir, "bench_distance_sample.npy")
        write_fibers(f, args.distance_fibers, args.points, 2)
        files += [f, s, sample, sample + ".vtk.npy"]
        run_worker(args, "make-surface", fibers=f, surface=s)
        be = run_worker(args, "distance-be", fibers=f, surface=s, sample=sample)
        vt = run_worker(args, "distance-vtk", fibers=f, surface=s, sample=sample)
        err = float(np.abs(np.load(sample) - np.load(sample + ".vtk.npy")).max())
        print("distance of %d points to a %d-triangle surface:" % (be["points"], be["triangles"]))
        print("  %-40s %7.2f s wall %7.2f s CPU" % ("Fiber Distance", be["seconds"], be["cpu_seconds"]))
        print("  %-40s %7.2f s wall %7.2f s CPU (%d points measured: %.2f s, scaled)" % (
            "vtkImplicitPolyDataDistance", vt["seconds"], vt["cpu_seconds"], vt["subset"], vt["seconds_subset"]))
        speed = vt["seconds"] / be["seconds"]
        print("  speed-up %.0fx (CPU %.0fx); max |difference| on the subset %.4f mm" % (
            speed, vt["cpu_seconds"] / be["cpu_seconds"], err))
        for cond, what in ((be["seconds"] <= 1.0, "Fiber Distance <= 1 s"), (speed >= 20, ">= 20x faster"),
                           (err <= 0.05, "agrees within 0.05 mm")):
            print("  %-28s %s" % (what, "yes" if cond else "NO"))
            ok = ok and cond
        # issue 5: <= 1 s for 1M points, >= 20x faster than vtkImplicitPolyDataDistance
        json_rows.append(bejson.row(
            "Fiber Distance, %s points, %dk triangles" % (
                "%gM" % (be["points"] / 1e6) if be["points"] >= 100000 else "%d" % be["points"], be["triangles"] // 1000)
            if be["triangles"] >= 1000 else "Fiber Distance, %d points, %d triangles" % (be["points"], be["triangles"]),
            bejson.side("Fiber Distance", seconds=be["seconds"], cpu_seconds=be["cpu_seconds"]),
            [bejson.side("vtkImplicitPolyDataDistance", seconds=vt["seconds"], cpu_seconds=vt["cpu_seconds"],
                         detail="scaled from %d points" % vt["subset"])],
            [bejson.ratio("Fiber Distance time", be["seconds"], "s", "<=", 1.0),
             bejson.ratio("vs vtkImplicitPolyDataDistance", speed, "x faster", ">=", 20),
             bejson.ratio("max |difference|", err, "mm", "<=", 0.05)]))
    if not args.keep:
        for f in files:
            if os.path.exists(f):
                os.remove(f)
    print("all targets met" if ok else "some targets missed", flush=True)
    bejson.write(args.json, "bench_geometry", json_rows)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main() or 0)
