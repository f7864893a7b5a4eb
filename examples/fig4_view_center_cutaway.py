"""Figure 4: view-centre cutaway with a soft edge, small and large radius.

pvpython examples/fig4_view_center_cutaway.py [OUTDIR]
    -> OUTDIR/fig4_small.png, OUTDIR/fig4_large.png
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bephantom as be

TITLE = 'Figure 4: view-centre cutaway, small and large radius'


def render(v, g, out):
    be.hide_all(v)
    be.tubes(g["dist0"], v, coding="Direction", radius=0.3)
    be.camera(v, position=(-42, -48, 40), focal=(-4, 0, 0), angle=30)
    paths = []
    for radius, name in ((0.12, "small"), (0.3, "large")):
        be.hull(g["hull0"], v, CutawayMode="ViewCenter", CutawayRadius=radius,
                CutawaySmoothness=0.5)
        paths.append(be.shoot(v, os.path.join(out, "fig4_%s.png" % name)))
    return paths


if __name__ == "__main__":
    be.standalone(render)
