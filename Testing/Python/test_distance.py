"""pvpython: Fiber Distance.

HullDistance per fiber point: to the fibers' own hull by default (negative inside), to a
ParaView Sphere (against the analytic sphere, against vtkImplicitPolyDataDistance and against
brute-force point-triangle distances, within 0.05 mm), far from the surface as well (the fibers
moved 300 mm away: no saturation), to another bundle's hull; an open surface gives unsigned
distances with a warning; bad input gives an error and no crash."""
import numpy as np

import betest
import geometry_checks as gc
from paraview import servermanager
from paraview.simple import *
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkFiltersCore import vtkTriangleFilter

betest.load_plugin(globals())
ph = HARDIPhantom(NumberOfFibers=60)
fibers = OutputPort(ph, 1)

# --- default: the fibers' own hull ------------------------------------------------------------
d = betest.fetch(FiberDistance(Input=fibers))
hd = vtk_to_numpy(d.GetPointData().GetArray("HullDistance"))
print("own hull: %d points, HullDistance %.2f .. %.2f mm, inside %.4f" % (len(hd), hd.min(), hd.max(), (hd <= 0).mean()), flush=True)
betest.check(len(hd) == d.GetNumberOfPoints(), "HullDistance has the wrong length")
betest.check((hd <= 0).mean() >= 0.995, "fiber points should lie inside their own hull")
betest.check(hd.min() < -5, "bundle centres should lie deep inside (min %.2f)" % hd.min())


def against_sphere(src_fibers, label, center=(0.0, 0.0, 0.0), radius=12.0):
    sph = Sphere(Center=list(center), Radius=radius, ThetaResolution=96, PhiResolution=96)
    out = betest.fetch(FiberDistance(Input=src_fibers, Surface=sph))
    pts = gc.fiber_points(out)
    got = vtk_to_numpy(out.GetPointData().GetArray("HullDistance")).astype(float)
    tf = vtkTriangleFilter()
    tf.SetInputData(betest.fetch(sph))
    tf.Update()
    surf = tf.GetOutput()
    rng = np.random.default_rng(3)
    sample = rng.choice(len(pts), size=min(400, len(pts)), replace=False)
    vtk_d = gc.implicit_distance(pts[sample], surf)
    sp, st = gc.triangles(surf)
    brute = gc.brute_distance(pts[sample], sp, st)
    analytic = np.linalg.norm(pts - np.array(center), axis=1) - radius
    e_vtk = np.abs(got[sample] - vtk_d).max()
    e_brute = np.abs(np.abs(got[sample]) - brute).max()
    sign_ok = np.all(np.sign(got[sample]) == np.sign(vtk_d))
    e_analytic = np.abs(got - analytic).max()
    print("%s: |HullDistance - vtkImplicitPolyDataDistance| <= %.4f mm, |unsigned - brute force| <= %.4f mm, "
          "signs agree %s, vs the analytic sphere <= %.3f mm, range %.1f .. %.1f"
          % (label, e_vtk, e_brute, sign_ok, e_analytic, got.min(), got.max()), flush=True)
    betest.check(e_vtk <= 0.05, "%s: %.4f mm from vtkImplicitPolyDataDistance" % (label, e_vtk))
    betest.check(e_brute <= 0.05, "%s: %.4f mm from brute force" % (label, e_brute))
    betest.check(sign_ok, "%s: signs disagree with vtkImplicitPolyDataDistance" % label)
    # the polyhedron lies within r(1 - cos(pi/96)) ~ 0.007 mm inside the sphere
    betest.check(e_analytic <= 0.05, "%s: %.3f mm from the analytic sphere" % (label, e_analytic))
    return got


near = against_sphere(fibers, "sphere r=12 at the crossing")
betest.check((near < 0).any() and (near > 0).any(), "the sphere should split the fibers into inside and outside")
far = Transform(Input=fibers)
far.Transform.Translate = [300.0, 0.0, 0.0]
got_far = against_sphere(far, "same fibers 300 mm away")
betest.check(got_far.min() > 240, "far distances saturate (min %.1f)" % got_far.min())

# --- another bundle's hull -------------------------------------------------------------------
b0 = Threshold(Input=fibers, Scalars=["CELLS", "Bundle"], LowerThreshold=0, UpperThreshold=0)
b1 = Threshold(Input=fibers, Scalars=["CELLS", "Bundle"], LowerThreshold=1, UpperThreshold=1)
other = betest.fetch(FiberDistance(Input=b0, Surface=FiberHull(Input=b1)))
od = vtk_to_numpy(other.GetPointData().GetArray("HullDistance"))
print("bundle 0 to bundle 1's hull: %.1f .. %.1f mm, %.3f inside" % (od.min(), od.max(), (od < 0).mean()), flush=True)
betest.check(od.max() > 20 and (od < 0).any(), "bundle 0 crosses bundle 1 and reaches far from it")

# --- an open surface: unsigned, with a warning -----------------------------------------------
gc.clear()
cap = Sphere(Radius=12, StartTheta=0, EndTheta=180, ThetaResolution=48, PhiResolution=48)
opened = betest.fetch(FiberDistance(Input=fibers, Surface=cap))
ud = vtk_to_numpy(opened.GetPointData().GetArray("HullDistance"))
betest.check(ud.min() >= 0, "an open surface should give unsigned distances (min %.2f)" % ud.min())
betest.check(gc.said("not closed"), "no warning about the open surface: %s" % gc.messages)

# --- bad input ---------------------------------------------------------------------------------
gc.clear()
bad = betest.fetch(FiberDistance(Input=Sphere()))  # no fibers and no surface: no hull
betest.check(gc.said("no line or polyline"), "no error for points without fibers: %s" % gc.messages)
gc.clear()
lines_only = betest.fetch(FiberDistance(Input=fibers, Surface=fibers))
betest.check(gc.said("no polygons"), "no error for a surface without polygons: %s" % gc.messages)
betest.finish()
