"""Figure 5: view-vector cutaway: the hull turns see-through where it faces the viewer
(|n.v| >= FacingThreshold); a low threshold shows the fibers, a high one keeps the hull.

pvpython examples/fig5_view_vector_cutaway.py [OUTDIR]
    -> OUTDIR/fig5_fibers.png (threshold 0.4), OUTDIR/fig5_hull.png (0.9)
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bephantom as be

TITLE = 'Figure 5: view-vector cutaway, two facing thresholds'


def render(v, g, out):
    be.hide_all(v)
    be.tubes(g["dist0"], v, coding="Direction", radius=0.3)
    be.camera(v, position=(-42, -48, 40), focal=(-4, 0, 0), angle=30)
    paths = []
    for threshold, name in ((0.4, "fibers"), (0.9, "hull")):
        be.hull(g["hull0"], v, CutawayMode="ViewVector", FacingThreshold=threshold,
                CutawaySmoothness=0.25)
        paths.append(be.shoot(v, os.path.join(out, "fig5_%s.png" % name)))
    return paths


if __name__ == "__main__":
    be.standalone(render)
