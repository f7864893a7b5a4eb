"""Figure 2: the three fiber color codings (direction, ISMI anisotropy class, distance to the
hull) inside bundle 0's hull, opened by the view-centre cutaway.

pvpython examples/fig2_color_codings.py [OUTDIR]
    -> OUTDIR/fig2_{direction,ismi,distance}.png
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bephantom as be

TITLE = 'Figure 2: direction, ISMI and hull-distance color codings with a view-centre cutaway'


def render(v, g, out):
    be.hide_all(v)
    be.hull(g["hull0"], v, CutawayMode="ViewCenter", CutawayRadius=0.3, CutawaySmoothness=0.2)
    be.camera(v, position=(-42, -48, 40), focal=(-4, 0, 0), angle=30)
    paths = []
    for coding, name in (("Direction", "direction"), ("ISMI", "ismi"),
                         ("Hull Distance", "distance")):
        # distance: red on the hull, white 3 mm or more inside it
        be.tubes(g["dist0"], v, coding=coding, radius=0.3, MaxDistance=3.0)
        paths.append(be.shoot(v, os.path.join(out, "fig2_%s.png" % name)))
    return paths


if __name__ == "__main__":
    be.standalone(render)
