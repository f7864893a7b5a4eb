"""Figure 7: plane exploration: both hulls cut by one plane; the cut side is see-through, the
cross-section outlined in yellow; the fibers stay.

pvpython examples/fig7_plane.py [OUTDIR]   -> OUTDIR/fig7_plane.png
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bephantom as be

TITLE = 'Figure 7: plane exploration'


def render(v, g, out):
    be.hide_all(v)
    be.tubes(g["dist0"], v, coding="Direction", radius=0.3)
    be.tubes(g["dist1"], v, coding="Direction", radius=0.3)
    plane = dict(CutawayMode="Plane", PlaneOrigin=[0, 0, 0], PlaneNormal=[0.3, -1.0, 0.4],
                 CutawayOpacity=0.15)
    be.hull(g["hull0"], v, **plane)
    be.hull(g["hull1"], v, color=(0.85, 0.75, 0.55), **plane)
    be.camera(v, position=(-30, -85, 70), focal=(0, 0, 0), angle=30)
    return [be.shoot(v, os.path.join(out, "fig7_plane.png"))]


if __name__ == "__main__":
    be.standalone(render)
