"""Figure 9: bundle 1's fibers colored by their distance to bundle 0's hull (red near it, white
15 mm or more away), from two views: along bundle 1 (distance seen only in the colors) and
from above (the rotation shows the same distances in space).

pvpython examples/fig9_distance_two_bundles.py [OUTDIR]
    -> OUTDIR/fig9_along.png, OUTDIR/fig9_above.png
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bephantom as be

TITLE = 'Figure 9: distance coloring of two bundles, two views'


def render(v, g, out):
    be.hide_all(v)
    be.tubes(g["dist10"], v, coding="Hull Distance", radius=0.3, MaxDistance=15.0)
    be.hull(g["hull0"], v)
    be.camera(v, position=(-55, -95, 35), focal=(0, 0, 0), angle=30)
    paths = [be.shoot(v, os.path.join(out, "fig9_along.png"))]
    be.camera(v, position=(0, 0, 160), focal=(0, 0, 0), up=(0, 1, 0), angle=30)
    paths.append(be.shoot(v, os.path.join(out, "fig9_above.png")))
    return paths


if __name__ == "__main__":
    be.standalone(render)
