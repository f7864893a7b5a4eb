#!/usr/bin/env pvpython
"""Renders bench_streamtubes.py's scene (camera, 1024x1024, r = 0.3 mm, Direction coding) with
Streamtubes DepthMode "Folded Strip" and "Exact", saves both images and prints how much they
differ (mean absolute difference per channel, of 255, and the share of pixels off by more
than 40). Shows whether the fold can be seen on the benchmark's thin tubes.

    pvpython --force-offscreen-rendering Testing/Benchmarks/compare_depth_modes.py \\
        --plugin build/lib/paraview-5.11/plugins/BundleExplorer/BundleExplorer.so [--case 1M] [--out /tmp]

DISPLAY must name an X server, as for bench_streamtubes.py.
"""
import argparse
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "Python"))
import bench_streamtubes as bench  # noqa: E402  (the benchmark's scene and camera)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--plugin", required=True)
    ap.add_argument("--case", default="1M", choices=sorted(bench.CASES))
    ap.add_argument("--out", default="/tmp")
    args = ap.parse_args()
    from paraview.simple import Render, SaveScreenshot
    import betest
    import numpy as np
    setup_args = argparse.Namespace(plugin=args.plugin, case=args.case, seed=7, size=1024,
                                    radius=bench.RADIUS)
    view, displays, _ = bench.setup(setup_args, ["streamtubes"])
    d = displays["streamtubes"]
    d.Visibility = 1
    d.ColorArrayName = [None, ""]
    d.ColorCoding = "Direction"
    images = {}
    for mode in ("Folded Strip", "Exact"):
        d.DepthMode = mode
        Render(view)
        path = os.path.join(args.out, "depth_mode_%s.png" % mode.replace(" ", "_").lower())
        SaveScreenshot(path, view, ImageResolution=[1024, 1024])
        images[mode] = betest.read_png(path).astype(np.int32)
        print("saved", path, flush=True)
    diff = np.abs(images["Folded Strip"] - images["Exact"])
    print("%s case: mean |Folded Strip - Exact| %.3f of 255 per channel, pixels off by > 40: %.4f"
          % (args.case, diff.mean(), float((diff.max(axis=2) > 40).mean())), flush=True)


if __name__ == "__main__":
    main()
