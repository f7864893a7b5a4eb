"""Figure 1: close-up of the streamtubes (view-oriented strips ray-cast as tubes, black outline).

pvpython examples/fig1_streamtubes.py [OUTDIR]   -> OUTDIR/fig1_streamtubes.png
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bephantom as be

TITLE = 'Figure 1: streamtube close-up'


def render(v, g, out):
    be.hide_all(v)
    be.tubes(g["dist0"], v, coding="Direction", radius=0.35, OutlineWidth=0.2)
    be.tubes(g["dist1"], v, coding="Direction", radius=0.35, OutlineWidth=0.2)
    be.camera(v, position=(-8, -22, 16), focal=(-2, 0, 0), angle=30)
    return [be.shoot(v, os.path.join(out, "fig1_streamtubes.png"))]


if __name__ == "__main__":
    be.standalone(render)
