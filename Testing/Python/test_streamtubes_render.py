"""Render test of the "Streamtubes" representation: fixed scenes, window and cameras, compared
with Testing/Baselines/streamtubes_*.png. One script for every way a user runs ParaView:
  builtin       pvpython, local rendering
  pvbatch       pvbatch
  clientserver  pvpython client + pvserver on 127.0.0.1, rendering forced onto the server
  mpi           as clientserver with 2 pvserver ranks: the fibers are split between the ranks
                (each rank generates its share), IceT composites by depth

Scenes (ProgrammableSource, so they are generated where the data lives, also on a server):
  direction   the phantom's ground-truth fibers, directional RGB from the local tangent
  colormap    a bundle colored by its point array "GFA" through a lookup table (ParaView's
              coloring), Specular 0.4
  ismi        the bundle, ISMI coding (white / yellow / red), joint spheres included
  distance    the bundle, hull-distance coding (red near, white beyond MaxDistance)
  joints      close-up of a zigzag (20..170 degree turns) and a helix: no gaps or kinks
  endon       fibers whose tangent is the view ray: a straight one seen exactly end-on (its
              round cap), an S-curve whose middle points at the eye, a hook with one segment
              along the ray (a round cross-section between two side segments): no flips
  crossing    two layers of tubes at the same depth, crossing through each other, and an
              opaque sphere (a stand-in hull) cutting through tubes: DepthMode "Folded Strip"
  crossing_exact  the same with DepthMode "Exact" (the ray cast's depth per fragment; the
              scene's tubes are wide enough that "Automatic" takes that too)
  outline     the bundle with OutlineWidth 0 (off) and thin tubes, parallel projection

Used as a module by test_streamtubes.py (scenes and cameras).
"""
import os
import sys

import betest
from paraview.simple import *

SIZE = [480, 360]

# One generator for all scenes: SCENE selects the fibers. Runs inside ProgrammableSource;
# pieces: each rank keeps every n-th fiber (all fibers on one rank).
GENERATOR = r"""
import math
from vtkmodules.vtkCommonCore import vtkPoints, vtkFloatArray, vtkUnsignedCharArray
from vtkmodules.vtkCommonDataModel import vtkCellArray
from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline as sddp
SCENE = "%s"
info = self.GetOutputInformation(0)
piece = info.Get(sddp.UPDATE_PIECE_NUMBER()) if info.Has(sddp.UPDATE_PIECE_NUMBER()) else 0
npieces = info.Get(sddp.UPDATE_NUMBER_OF_PIECES()) if info.Has(sddp.UPDATE_NUMBER_OF_PIECES()) else 1

def bundle():
    # 37 fibers on a 10 mm-radius bundle bent into an arc; per point: ISMI 0/1/2 by position
    # along the arc and the fiber's offset, GFA smooth, HullDistance = 10 - offset
    out = []
    offsets = [(0.0, 0.0)]
    for ring, count in ((3.5, 12), (7.0, 24)):
        for k in range(count):
            a = 2 * math.pi * k / count + ring
            offsets.append((ring * math.cos(a), ring * math.sin(a)))
    for (u, v) in offsets:
        pts, vals = [], []
        for i in range(41):
            t = math.pi * i / 40.0
            R = 40.0 + u
            p = (R * math.cos(t), R * math.sin(t) * 0.8, v + 4.0 * math.sin(2 * t))
            off = math.hypot(u, v)
            ismi = 0 if i < 8 else (1 if (i + int(off)) %% 20 < 12 else 2)
            gfa = 0.5 + 0.5 * math.sin(t * 3.0 + off * 0.3)
            # distance to a hull that hugs the bundle, tighter towards its ends
            hull = (10.5 - off) * (0.25 + 0.75 * math.sin(t))
            pts.append(p); vals.append((ismi, gfa, hull))
        out.append((pts, vals))
    return out

def zigzag():
    pts, x, y, d = [(0.0, 0.0, 0.0)], 0.0, 0.0, 0.0
    for k, a in enumerate([20, 45, 90, 135, 170, 60]):
        x += 2.0 * math.cos(math.radians(d)); y += 2.0 * math.sin(math.radians(d))
        pts.append((x, y, 0.0))
        d += a if k %% 2 == 0 else -a
    x += 2.0 * math.cos(math.radians(d)); y += 2.0 * math.sin(math.radians(d))
    pts.append((x, y, 0.0))
    helix = [(3.0 + 1.6 * math.cos(0.35 * i), -4.5 + 1.6 * math.sin(0.35 * i), -1.5 + 0.12 * i) for i in range(40)]
    return [(pts, None), (helix, None)]

def endon():
    # The camera sits at EYE (see show_scene). Three fibers whose tangent is the view ray:
    eye = (0.0, 0.0, 24.0)
    def unit(v):
        n = math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); return tuple(c / n for c in v)
    def toward_eye(p):
        return unit(tuple(e - c for e, c in zip(eye, p)))
    # a straight fiber on the view ray: only its round cap shows
    straight = [(0.0, 0.0, -6.0 + 1.0 * i) for i in range(7)]
    # an S-curve whose middle point's tangent points exactly at the eye
    m = (4.5, 2.0, 0.0); t = toward_eye(m)
    n = unit((t[1], -t[0], 0.0))
    scurve = [tuple(m[j] + 3.0 * s * t[j] + 2.0 * s * abs(s) * n[j] for j in range(3))
              for s in [(i - 10) / 10.0 for i in range(21)]]
    # a hook: in from the side, one segment exactly along the view ray, out to the other side
    a = (-3.0, -2.5, -2.0); ta = toward_eye(a)
    b = tuple(a[j] + 4.0 * ta[j] for j in range(3))
    hook = [(a[0] - 3.0, a[1] + 0.5, a[2]), a, b, (b[0] + 1.0, b[1] - 2.0, b[2])]
    return [(straight, None), (scurve, None), (hook, None)]

def crossing():
    out = []
    for k in range(5):
        out.append(([(-6.0 + 0.5 * i, -4.0 + 2.0 * k, 0.0) for i in range(25)], None))
        out.append(([(-4.0 + 2.0 * k, -6.0 + 0.5 * i, 0.15 * math.sin(0.8 * i)) for i in range(25)], None))
    return out

fibers = {"bundle": bundle, "joints": zigzag, "endon": endon, "crossing": crossing}[SCENE]()
points = vtkPoints(); lines = vtkCellArray()
ismi = vtkUnsignedCharArray(); ismi.SetName("ISMI")
gfa = vtkFloatArray(); gfa.SetName("GFA")
dist = vtkFloatArray(); dist.SetName("HullDistance")
for k, (pts, vals) in enumerate(fibers):
    if k %% npieces != piece:
        continue
    lines.InsertNextCell(len(pts))
    for i, p in enumerate(pts):
        lines.InsertCellPoint(points.InsertNextPoint(p))
        if vals is not None:
            ismi.InsertNextValue(vals[i][0]); gfa.InsertNextValue(vals[i][1]); dist.InsertNextValue(vals[i][2])
out = self.GetPolyDataOutput()
out.SetPoints(points); out.SetLines(lines)
if ismi.GetNumberOfTuples():
    for a in (ismi, gfa, dist):
        out.GetPointData().AddArray(a)
"""


def fibers(scene):
    src = ProgrammableSource()
    src.OutputDataSetType = "vtkPolyData"
    src.Script = GENERATOR % scene
    return src


def make_view():
    view = betest.plain_view([0.16, 0.16, 0.2], SIZE)
    return view


def set_camera(view, pos, focal, up=(0, 0, 1), angle=30.0, parallel=None):
    view.CameraPosition = list(pos)
    view.CameraFocalPoint = list(focal)
    view.CameraViewUp = list(up)
    view.CameraViewAngle = angle
    if parallel:
        view.CameraParallelProjection = 1
        view.CameraParallelScale = parallel


def show_scene(name, view):
    """Builds scene NAME in VIEW; returns its streamtubes display."""
    if name == "direction":
        ph = HARDIPhantom(Dimensions=[32, 32, 12], NumberOfDirections=30, CrossingAngle=60)
        d = Show(OutputPort(ph, 1), view)
        d.SetRepresentationType("Streamtubes")
        d.ColorArrayName = [None, ""]
        d.ColorCoding = "Direction"
        d.TubeRadius = 0.45
        Render(view)
        set_camera(view, (40, -110, 90), (0, 0, -2))
        return d
    if name in ("colormap", "ismi", "distance", "outline"):
        d = Show(fibers("bundle"), view)
        d.SetRepresentationType("Streamtubes")
        d.TubeRadius = 0.8
        if name == "colormap":
            ColorBy(d, ("POINTS", "GFA"))
            lut = GetColorTransferFunction("GFA")
            lut.ApplyPreset("Viridis (matplotlib)", True)
            lut.RescaleTransferFunction(0.0, 1.0)
            lut.AutomaticRescaleRangeMode = "Never"
            d.SetScalarBarVisibility(view, False)
            d.Specular = 0.4
        else:
            d.ColorArrayName = [None, ""]
        if name == "ismi":
            d.ColorCoding = "ISMI"
        elif name == "distance":
            d.ColorCoding = "Hull Distance"
            d.MaxDistance = 4.0
        elif name == "outline":
            d.ColorCoding = "Direction"
            d.OutlineWidth = 0.0
            d.TubeRadius = 0.5
        Render(view)
        if name == "outline":
            set_camera(view, (0, -40, 160), (0, 20, 0), up=(0, 1, 0), parallel=38.0)
        else:
            set_camera(view, (10, -95, 120), (0, 16, 0))
        return d
    if name == "joints":
        d = Show(fibers("joints"), view)
        d.SetRepresentationType("Streamtubes")
        d.ColorArrayName = [None, ""]
        d.ColorCoding = "Direction"
        d.TubeRadius = 0.45
        d.Specular = 0.4
        Render(view)
        set_camera(view, (4.0, -2.5, 21), (4.0, -1.5, 0), up=(0, 1, 0))
        return d
    if name == "endon":
        d = Show(fibers("endon"), view)
        d.SetRepresentationType("Streamtubes")
        d.ColorArrayName = [None, ""]
        d.DiffuseColor = [0.9, 0.75, 0.4]
        d.TubeRadius = 0.6
        d.Specular = 0.3
        Render(view)
        # EYE of the generator: the fibers' tangents there run along the view rays
        set_camera(view, (0, 0, 24), (0.5, 0.0, 0), up=(0, 1, 0), angle=30.0)
        return d
    if name in ("crossing", "crossing_exact"):
        d = Show(fibers("crossing"), view)
        d.DepthMode = "Exact" if name == "crossing_exact" else "Folded Strip"
        d.SetRepresentationType("Streamtubes")
        d.ColorArrayName = [None, ""]
        d.ColorCoding = "Direction"
        d.TubeRadius = 0.35
        d.Specular = 0.4
        hull = Sphere(Center=[1.0, 1.0, 0.0], Radius=2.2, ThetaResolution=48, PhiResolution=48)
        hd = Show(hull, view)
        hd.ColorArrayName = [None, ""]
        hd.DiffuseColor = [0.75, 0.75, 0.8]
        Render(view)
        set_camera(view, (3, -17, 12), (0, -0.5, 0))
        return d
    raise ValueError(name)


SCENES = ["direction", "colormap", "ismi", "distance", "joints", "endon", "crossing",
          "crossing_exact", "outline"]


def main():
    mode = sys.argv[1] if len(sys.argv) > 1 else "builtin"
    if mode in ("clientserver", "mpi"):
        Connect("127.0.0.1", int(os.environ["BE_SERVER_PORT"]))
        betest.load_plugin(globals(), remote=True)
        GetSettingsProxy("RenderViewSettings").RemoteRenderThreshold = 0
    else:
        betest.load_plugin(globals())
    # IceT composites tubes cut between ranks by depth; edges may differ by a pixel
    tol, bad = (3.0, 0.02) if mode == "mpi" else (2.0, 0.01)
    only = sys.argv[2:]
    def split_check(src, name):
        # the comparison with 1 rank means something only if the fibers are really split
        try:
            pid = ProcessIds(Input=src)
        except NameError:
            pid = ProcessIdScalars(Input=src)
        pid.UpdatePipeline()
        arr = pid.PointData.GetArray("ProcessId")
        rng = arr.GetRange() if arr else None
        betest.check(rng == (0.0, 1.0), "%s: fibers not split between 2 ranks: ProcessId range %s"
                     % (name, rng))
        print("mpi: %s ProcessId range %s" % (name, rng), flush=True)
        Delete(pid)
    for name in SCENES:
        if only and name not in only:
            continue
        view = make_view()
        d = show_scene(name, view)
        Render(view)
        if mode == "mpi" and name != "direction":  # the phantom is generated on rank 0
            split_check(d.Input, name)
        out = os.path.join(betest.OUTPUT, "streamtubes_%s_%s.png" % (name, mode))
        SaveScreenshot(out, view, ImageResolution=SIZE)
        betest.compare_image(out, "streamtubes_" + name, tolerance=tol, max_bad_fraction=bad)
        Delete(view)
        for s in list(GetSources().values()):
            Delete(s)
    betest.finish()


if __name__ == "__main__":
    main()
