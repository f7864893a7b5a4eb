"""Figure 3: marker cutaway: a spherical cut around a point on the hull (yellow dot).

pvpython examples/fig3_marker_cutaway.py [OUTDIR]   -> OUTDIR/fig3_marker.png
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bephantom as be
from paraview.simple import Show, Sphere

TITLE = 'Figure 3: marker cutaway'


def render(v, g, out):
    be.hide_all(v)
    b = g["hull0"].GetDataInformation().GetBounds()
    marker = [-12.0, 0.5 * (b[2] + b[3]), b[5]]   # on top of the hull, left of the crossing
    be.tubes(g["dist0"], v, coding="Direction", radius=0.3)
    be.hull(g["hull0"], v, CutawayMode="Marker", MarkerPosition=marker, MarkerRadius=9.0)
    dot = Sphere(registrationName="Marker", Center=marker, Radius=1.2, ThetaResolution=24,
                 PhiResolution=24)
    d = Show(dot, v)
    d.ColorArrayName = ["POINTS", ""]
    d.AmbientColor = d.DiffuseColor = [1.0, 0.85, 0.1]
    be.camera(v, position=(-40, -38, 50), focal=(-12, 0, 0), angle=30)
    return [be.shoot(v, os.path.join(out, "fig3_marker.png"))]


if __name__ == "__main__":
    be.standalone(render)
