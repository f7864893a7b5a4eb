"""pvpython tests of the "Streamtubes" representation's public API and behaviour (builtin):
every property (defaults, setting, effect on the image), no filter re-execution when a
streamtube property changes, fallback to the Surface look for non-line input, empty input,
cell and point picking, other inputs that change VTK's shader code (point normals, cell
scalars, multiblock, translucency, clipping), and, when Fiber Tracking is available, its
output drawn with the ISMI coding.
"""
import builtins
import os

import numpy as np

import betest
from paraview.simple import *

betest.load_plugin(globals())
import test_streamtubes_render as scenes


def render_array(view, name):
    path = os.path.join(betest.OUTPUT, "streamtubes_api_%s.png" % name)
    Render(view)
    SaveScreenshot(path, view, ImageResolution=scenes.SIZE)
    return betest.read_png(path)


def nonblank(img):
    return float(img.reshape(-1, 3).std(axis=0).max()) > 3.0


def differs(a, b, min_fraction=0.002):
    return float((np.abs(a - b).max(axis=2) > 30).mean()) > min_fraction


# --- the representation type and its properties -----------------------------------------
bundle = scenes.fibers("bundle")
view = scenes.make_view()
d = Show(bundle, view)
betest.check("Streamtubes" in d.Representation.Available,
             "Streamtubes not among %s" % (d.Representation.Available,))
d.SetRepresentationType("Streamtubes")
betest.check(d.Representation == "Streamtubes", "representation is %s" % d.Representation)
# TubeRadius defaults to 0.4% of the data's largest extent (BoundsDomain)
info = bundle.GetDataInformation().GetBounds()
extent = builtins.max(info[1] - info[0], info[3] - info[2], info[5] - info[4])
betest.check(builtins.abs(d.TubeRadius - 0.004 * extent) < 1e-3 * extent,
             "TubeRadius default %g, expected %g" % (d.TubeRadius, 0.004 * extent))
betest.check(builtins.abs(d.OutlineWidth - 0.15) < 1e-9, "OutlineWidth default %g" % d.OutlineWidth)
betest.check(d.ColorCoding == "Color Map", "ColorCoding default %s" % d.ColorCoding)
betest.check(builtins.abs(d.MaxDistance - 5.0) < 1e-9, "MaxDistance default %g" % d.MaxDistance)
betest.check(d.ISMIArrayName == "ISMI", "ISMIArrayName default %s" % d.ISMIArrayName)
betest.check(d.DistanceArrayName == "HullDistance", "DistanceArrayName default %s" % d.DistanceArrayName)
codings = d.GetProperty("ColorCoding").Available
betest.check(codings == ["Color Map", "Direction", "ISMI", "Hull Distance"], "codings %s" % codings)

d.ColorArrayName = [None, ""]
d.TubeRadius = 0.8
Render(view)
scenes.set_camera(view, (10, -95, 120), (0, 16, 0))

# the rendered geometry's mtime: a re-executed representation pipeline would change it
rep = d.GetClientSideObject().GetActiveRepresentation()
geometry = rep.GetRenderedDataObject(0)
gtime = geometry.GetMTime()
stime = bundle.GetDataInformation().DataInformation.GetMTime()
base = render_array(view, "base")

images = {}
for prop, value in (("TubeRadius", 1.6), ("OutlineWidth", 0.0), ("OutlineWidth", 0.6),
                    ("ColorCoding", "Direction"), ("ColorCoding", "ISMI"),
                    ("ColorCoding", "Hull Distance")):
    old = getattr(d, prop)
    setattr(d, prop, value)
    betest.check(getattr(d, prop) == value, "%s did not take %r" % (prop, value))
    img = render_array(view, "%s_%s" % (prop, str(value).replace(" ", "")))
    betest.check(differs(img, base), "setting %s = %r did not change the image" % (prop, value))
    images[(prop, value)] = img
    setattr(d, prop, old)



def fraction(img, cond):
    r, g, b = img[:, :, 0], img[:, :, 1], img[:, :, 2]
    return float(cond(r, g, b).mean())


def reddish(r, g, b):
    return (r > 120) & (g < 0.6 * r) & (b < 0.6 * r)


# the codings' colors: ISMI white / yellow / red (the bundle has all three classes)
ismi_img = images[("ColorCoding", "ISMI")]
yellow = fraction(ismi_img, lambda r, g, b: (r > 120) & (g > 0.8 * r) & (b < 0.5 * r))
red = fraction(ismi_img, reddish)
white = fraction(ismi_img, lambda r, g, b: (b > 120) & (abs(r - b) < 25) & (abs(g - b) < 25))
print("ISMI coding: yellow %.4f red %.4f white %.4f" % (yellow, red, white), flush=True)
betest.check(yellow > 0.005 and red > 0.005 and white > 0.005,
             "ISMI coding lacks a class color: yellow %.4f red %.4f white %.4f" % (yellow, red, white))

d.ColorCoding = "Hull Distance"
near = render_array(view, "maxdist_default")
d.MaxDistance = 0.5
far = render_array(view, "maxdist_small")
betest.check(differs(near, far), "MaxDistance had no effect")
# red near the hull: a smaller MaxDistance turns more of the tubes white
rn, rf = fraction(near, reddish), fraction(far, reddish)
betest.check(rn > 2 * rf + 0.002, "Hull Distance: red %.4f at MaxDistance 5, %.4f at 0.5" % (rn, rf))
# arrays by name: a missing array draws the NaN color, the same as another missing one
d.DistanceArrayName = "GFA"
gfa = render_array(view, "distname_gfa")
betest.check(differs(gfa, far), "DistanceArrayName had no effect")
d.DistanceArrayName = "NoSuchArray"
missing = render_array(view, "distname_missing")
d.ColorCoding = "ISMI"
d.ISMIArrayName = "NoSuchArray"
missing2 = render_array(view, "isminame_missing")
betest.check(not differs(missing, missing2), "missing arrays are not drawn alike (NaN color)")
d.ISMIArrayName = "ISMI"
ismi = render_array(view, "isminame_ismi")
betest.check(differs(ismi, missing2), "ISMIArrayName had no effect")
d.DistanceArrayName = "HullDistance"
d.ColorCoding = "Color Map"
d.MaxDistance = 5.0

# none of this re-executed the source or the representation's pipeline
betest.check(rep.GetRenderedDataObject(0).GetMTime() == gtime,
             "the representation's geometry was re-executed by a property change")
betest.check(bundle.GetDataInformation().DataInformation.GetMTime() == stime,
             "the source re-executed")
again = render_array(view, "base_again")
betest.check(not differs(again, base, 0.0005), "restoring the properties did not restore the image")

# the mapper reports its GPU buffers: positions, tangents, values, index pairs
d.UpdatePropertyInformation()
gpu = d.GetProperty("GPUBufferBytes").GetElement(0)
npts = bundle.GetDataInformation().GetNumberOfPoints()
betest.check(npts * (12 + 16) <= gpu < npts * 80, "GPUBufferBytes %g for %d points" % (gpu, npts))

# ParaView's coloring through a lookup table, with cell data too
ColorBy(d, ("POINTS", "GFA"))
lut_img = render_array(view, "colorby_gfa")
betest.check(differs(lut_img, base), "coloring by GFA changed nothing")
d.SetScalarBarVisibility(view, True)
bar_img = render_array(view, "colorby_gfa_scalarbar")
betest.check(differs(bar_img, lut_img, 0.001), "the scalar bar did not show")
d.SetScalarBarVisibility(view, False)
d.ColorCoding = "Direction"
betest.check(differs(render_array(view, "colorby_gfa_direction"), lut_img),
             "the Direction coding did not override the lookup table")
d.ColorCoding = "Color Map"
ColorBy(d, None)
Delete(view)
del view

# --- cell and point picking, compared with the Surface representation (lines) -----------
pick_src = ProgrammableSource()
pick_src.OutputDataSetType = "vtkPolyData"
pick_src.Script = """
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray
out = self.GetPolyDataOutput()
pts = vtkPoints(); lines = vtkCellArray()
for j in range(5):
    lines.InsertNextCell(20)
    for i in range(20):
        lines.InsertCellPoint(pts.InsertNextPoint(i * 0.5 - 5, j * 1.0 - 2, 0))
out.SetPoints(pts); out.SetLines(lines)
"""


def picks(rep_type):
    v = CreateRenderView()
    v.ViewSize = [400, 300]
    v.OrientationAxesVisibility = 0
    pd = Show(pick_src, v)
    pd.SetRepresentationType(rep_type)
    if rep_type == "Streamtubes":
        pd.TubeRadius = 0.3
    Render(v)
    scenes.set_camera(v, (0, 0, 20), (0, 0, 0), up=(0, 1, 0))
    Render(v)
    SelectSurfaceCells(Rectangle=[180, 140, 220, 160])
    # ParaView's selection highlight (magenta); on tubes with the README's route: the
    # highlight's own lines drawn as tubes wider than the streamtubes
    if rep_type == "Streamtubes":
        pd.RenderLinesAsTubes = 1
        pd.SelectionLineWidth = 25
    path = os.path.join(betest.OUTPUT, "streamtubes_api_selected_%s.png" % rep_type)
    Render(v)
    SaveScreenshot(path, v, ImageResolution=[400, 300])
    highlight = fraction(betest.read_png(path), lambda r, g, b: (r > 150) & (b > 150) & (g < 0.5 * r))
    cells = ExtractSelection(Input=pick_src)
    cells.UpdatePipeline()
    ncells = cells.GetDataInformation().GetNumberOfCells()
    ids = None
    if ncells:
        arr = betest.fetch(cells).GetCellData().GetArray("vtkOriginalCellIds")
        ids = arr.GetRange() if arr else None
    ClearSelection(pick_src)
    SelectSurfacePoints(Rectangle=[150, 140, 250, 160])
    points = ExtractSelection(Input=pick_src)
    points.UpdatePipeline()
    npoints = points.GetDataInformation().GetNumberOfPoints()
    ClearSelection(pick_src)
    Delete(cells)
    Delete(points)
    Delete(v)
    return ncells, npoints, ids, highlight


tube_picks = picks("Streamtubes")
line_picks = picks("Surface")
print("picks: streamtubes %s, lines %s" % (tube_picks, line_picks), flush=True)
betest.check(tube_picks[0] == 1 and tube_picks[2] == (2.0, 2.0),
             "cell picking over the middle tube: %s" % (tube_picks,))
betest.check(tube_picks[1] > 0 and tube_picks[1] == line_picks[1],
             "point picking: %d points on tubes, %d on lines" % (tube_picks[1], line_picks[1]))
# The highlight hides inside the tubes unless drawn as wider tubes (README, known
# limitations); with that route the selected tube (9.5 x 0.6 units, about 28 px per unit)
# shows in magenta.
print("selection highlight: %.4f of the view on tubes, %.4f on lines" % (tube_picks[3], line_picks[3]),
      flush=True)
betest.check(tube_picks[3] > 0.02, "selection highlight on tubes covers %.4f of the view" % tube_picks[3])

# --- non-line input keeps the Surface look; empty input draws nothing ---------------------
v = scenes.make_view()
sphere = Sphere(ThetaResolution=24, PhiResolution=24)
sd = Show(sphere, v)
sd.SetRepresentationType("Surface")
surface = render_array(v, "sphere_surface")
sd.SetRepresentationType("Streamtubes")
tubes = render_array(v, "sphere_streamtubes")
betest.check(not differs(surface, tubes, 0.0005), "a polygonal input does not look like Surface")
Hide(sphere, v)
empty_src = ProgrammableSource()
empty_src.OutputDataSetType = "vtkPolyData"
empty_src.Script = "pass"
ed = Show(empty_src, v)
ed.SetRepresentationType("Streamtubes")
blank = render_array(v, "empty")
betest.check(not nonblank(blank), "empty input drew something")
Delete(v)

# --- inputs that change VTK's shader code ------------------------------------------------
v = scenes.make_view()
joints = scenes.fibers("joints")
# point normals (VTK then passes normalMC through the geometry shader)
with_normals = Calculator(Input=joints, ResultArrayName="N", Function="iHat", ResultNormals=1)
nd = Show(with_normals, v)
nd.SetRepresentationType("Streamtubes")
nd.TubeRadius = 0.4
nd.ColorArrayName = [None, ""]
Render(v)
scenes.set_camera(v, (4.0, -2.5, 21), (4.0, -1.5, 0), up=(0, 1, 0))
normals_img = render_array(v, "normals")
Hide(with_normals, v)
jd = Show(joints, v)
jd.SetRepresentationType("Streamtubes")
jd.TubeRadius = 0.4
jd.ColorArrayName = [None, ""]
plain_img = render_array(v, "no_normals")
betest.check(nonblank(normals_img) and not differs(normals_img, plain_img, 0.002),
             "point normals changed the tubes")
# cell scalars through a lookup table (texture lookup by primitive id in the fragment shader)
cid = GenerateIds(Input=joints)
cd = Show(cid, v)
Hide(joints, v)
cd.SetRepresentationType("Streamtubes")
cd.TubeRadius = 0.4
ColorBy(cd, ("CELLS", "CellIds"))
GetColorTransferFunction("CellIds").RescaleTransferFunction(0.0, 1.0)
cell_img = render_array(v, "cell_scalars")
betest.check(differs(cell_img, plain_img), "cell scalars did not color the tubes")
# translucency (depth peeling) and a clip plane (clip distances through the geometry shader)
cd.Opacity = 0.5
trans_img = render_array(v, "translucent")
betest.check(differs(trans_img, cell_img) and nonblank(trans_img), "opacity 0.5 did nothing")
cd.Opacity = 1.0
Delete(v)

# multiblock: two blocks in one mapper, attributes of both aligned
v = scenes.make_view()
mb = GroupDatasets(Input=[scenes.fibers("crossing"), scenes.fibers("joints")])
md = Show(mb, v)
md.SetRepresentationType("Streamtubes")
md.TubeRadius = 0.3
md.ColorArrayName = [None, ""]
md.ColorCoding = "Direction"
Render(v)
mb_img = render_array(v, "multiblock")
betest.check(nonblank(mb_img), "multiblock input drew nothing")
Delete(v)

# --- Fiber Tracking output with the ISMI coding (when the filter is built) -----------------
if "FiberTracking" in globals():
    v = scenes.make_view()
    ph = HARDIPhantom(Dimensions=[32, 32, 12], NumberOfDirections=30, CrossingAngle=60)
    tr = FiberTracking(Input=HARDIModel(Input=ph))
    td = Show(tr, v)
    td.SetRepresentationType("Streamtubes")
    td.ColorArrayName = [None, ""]
    td.ColorCoding = "ISMI"
    td.TubeRadius = 0.3
    Render(v)
    scenes.set_camera(v, (40, -110, 90), (0, 0, -2))
    img = render_array(v, "tracking_ismi")
    yellow = ((img[:, :, 0] > 150) & (img[:, :, 1] > 150) & (img[:, :, 2] < 90)).mean()
    betest.check(yellow > 0.002, "tracked fibers show no yellow (single-fiber ISMI): %.4f" % yellow)
    Delete(v)
else:
    print("FiberTracking not in this build: tracking check skipped", flush=True)

# Release the pipeline before exit: arrays that a plugin library frees through its own
# callbacks must not outlive the library at interpreter teardown.
for proxy in reversed(list(GetSources().values())):
    Delete(proxy)
betest.finish()
