"""Runs one figure example of examples/ standalone on the phantom (as a user would:
pvpython examples/figN_*.py OUTDIR) and checks each image it writes: not blank, and the colors
the figure must show (classes below) cover at least the given fraction of the image; where a
figure has two settings, the setting that cuts more shows more fibers.

Usage: pvpython test_example.py figN_name
"""
import os
import runpy
import sys

import numpy as np

import betest

name = sys.argv[1]
here = os.path.dirname(os.path.abspath(__file__))
script = os.path.join(os.path.dirname(os.path.dirname(here)), "examples", name + ".py")
out = os.path.join(betest.OUTPUT, "examples")
os.makedirs(out, exist_ok=True)
os.environ["BE_PLUGIN"] = betest.PLUGIN


from test_example_classes import classes


# image -> {class: minimum fraction of the image}
EXPECT = {
    "fig1_streamtubes": {"red": 0.10, "green": 0.05, "dark": 0.02},
    "fig2_direction": {"red": 0.05, "hull": 0.05},
    "fig2_ismi": {"red": 0.01, "yellow": 0.01, "hull": 0.05},
    "fig2_distance": {"red": 0.01, "white": 0.001, "hull": 0.05},
    "fig3_marker": {"red": 0.02, "hull": 0.05, "yellow": 0.0005},
    "fig4_small": {"red": 0.01, "hull": 0.05},
    "fig4_large": {"red": 0.03, "hull": 0.05},
    "fig5_fibers": {"red": 0.05},
    "fig5_hull": {"red": 0.005, "hull": 0.05},
    "fig6_direction": {"green": 0.02, "hull": 0.03, "lightblue": 0.0005},
    "fig6_distance": {"red": 0.01, "white": 0.01, "tan": 0.03, "lightblue": 0.0005},
    "fig7_plane": {"red": 0.02, "green": 0.01, "yellow": 0.0005, "hull": 0.005, "tan": 0.005},
    "fig9_along": {"red": 0.005, "white": 0.01, "hull": 0.02},
    "fig9_above": {"red": 0.005, "white": 0.005, "hull": 0.02},
}
# image -> {class: maximum fraction}: what must not be there
ABSENT = {
    "fig1_streamtubes": {"hull": 0.001},                  # no hull in the close-up
    "fig2_direction": {"yellow": 0.001, "white": 0.001},  # not the ISMI / distance coding
    "fig6_direction": {"red": 0.001},                     # bundle 0 is the hull here
}
# (more-cut image, less-cut image): the first must show more red fibers
MORE_FIBERS = [("fig4_large", "fig4_small"), ("fig5_fibers", "fig5_hull")]

prefix = name.split("_")[0] + "_"
for p in os.listdir(out):  # no stale image from an earlier run may pass for this one
    if p.startswith(prefix) and p.endswith(".png"):
        os.remove(os.path.join(out, p))
sys.argv = [script, out]
mod = runpy.run_path(script, run_name="__main__")
paths = [p for p in os.listdir(out) if p.startswith(prefix) and p.endswith(".png")]
betest.check(len(paths) > 0, "%s wrote no image into %s" % (name, out))
fractions = {}
for p in sorted(paths):
    key = p[:-4]
    img = betest.read_png(os.path.join(out, p))[..., :3]
    betest.check(img.std() > 10, "%s is blank (std %.1f)" % (p, img.std()))
    fr = {k: float(m.mean()) for k, m in classes(img).items()}
    fractions[key] = fr
    print(key, " ".join("%s %.4f" % kv for kv in fr.items()), flush=True)
    betest.check(key in EXPECT, "%s: no expectation for this image" % key)
    for k, minimum in EXPECT.get(key, {}).items():
        betest.check(fr[k] >= minimum, "%s: %s covers %.4f < %.4f" % (key, k, fr[k], minimum))
    for k, maximum in ABSENT.get(key, {}).items():
        betest.check(fr[k] <= maximum, "%s: %s covers %.4f > %.4f" % (key, k, fr[k], maximum))
for more, less in MORE_FIBERS:
    if more in fractions and less in fractions:
        betest.check(fractions[more]["red"] > 1.3 * fractions[less]["red"],
                     "%s shows no more fibers than %s (%.4f vs %.4f)" % (
                         more, less, fractions[more]["red"], fractions[less]["red"]))
betest.finish()
