"""Figure 6: intersection marking: one bundle as a hull whose overlap with the other bundle is
see-through with a light-blue outline, the other bundle as streamtubes. Left: bundle 1
('corpus callosum') direction-coded in bundle 0's hull; right: bundle 0 ('pyramidal tract')
colored by distance to bundle 1's hull.

pvpython examples/fig6_intersection.py [OUTDIR]
    -> OUTDIR/fig6_direction.png, OUTDIR/fig6_distance.png
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bephantom as be

TITLE = 'Figure 6: intersection marking'


def render(v, g, out):
    be.camera(v, position=(-20, -80, 75), focal=(0, 0, 0), angle=30)
    be.hide_all(v)
    be.tubes(g["dist1"], v, coding="Direction", radius=0.3)
    be.hull(g["marked0"], v, IntersectionMarking=1, IntersectionOpacity=0.15)
    paths = [be.shoot(v, os.path.join(out, "fig6_direction.png"))]
    be.hide_all(v)
    be.tubes(g["dist01"], v, coding="Hull Distance", radius=0.3, MaxDistance=15.0)
    be.hull(g["marked1"], v, color=(0.85, 0.75, 0.55), IntersectionMarking=1,
            IntersectionOpacity=0.15)
    paths.append(be.shoot(v, os.path.join(out, "fig6_distance.png")))
    return paths


if __name__ == "__main__":
    be.standalone(render)
