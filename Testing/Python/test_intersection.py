"""pvpython: Bundle Intersection.

Two solid cylinders (ParaView Cylinder sources, radius r) crossing at right angles overlap in
a Steinmetz solid of 16 r^3 / 3: OverlapVolume within 5%, and the OverlapMask image holds the
same volume. Overlap on the hull is negative exactly where the hull lies inside the other
cylinder (checked against the analytic inside test) and measures the distance along the
surface to the outline. Fibers as the second bundle work too; bad input fails cleanly."""
import numpy as np

import betest
import geometry_checks as gc
from paraview import servermanager
from paraview.simple import *
from vtkmodules.util.numpy_support import vtk_to_numpy

betest.load_plugin(globals())
r = 10.0
a = Cylinder(Radius=r, Height=60, Resolution=128, Capping=1)          # axis y
b = Transform(Input=Cylinder(Radius=r, Height=60, Resolution=128, Capping=1))
b.Transform.Rotate = [90.0, 0.0, 0.0]                                 # axis z
bi = BundleIntersection(Input=a, Bundle=b, VoxelSize=0.5)
hull = betest.fetch(bi)
mask = servermanager.Fetch(bi, idx=1)
vol = hull.GetFieldData().GetArray("OverlapVolume").GetValue(0)
exact = 16 * r ** 3 / 3
print("crossing cylinders r=%.0f: OverlapVolume %.1f mm3, 16 r^3/3 = %.1f (%+.2f%%)" % (r, vol, exact, 100 * (vol / exact - 1)), flush=True)
betest.check(abs(vol / exact - 1) <= 0.05, "overlap volume %.1f not within 5%% of %.1f" % (vol, exact))

betest.check(mask.GetClassName() == "vtkImageData", "second output is %s" % mask.GetClassName())
m = vtk_to_numpy(mask.GetPointData().GetArray("OverlapMask"))
sp = mask.GetSpacing()
mask_vol = m.astype(float).sum() * sp[0] * sp[1] * sp[2]
print("OverlapMask: dims %s, spacing %.2f, %d ones -> %.1f mm3" % (mask.GetDimensions(), sp[0], m.sum(), mask_vol), flush=True)
betest.check(abs(mask_vol / exact - 1) <= 0.05, "mask volume %.1f not within 5%% of %.1f" % (mask_vol, exact))
bounds = mask.GetBounds()
betest.check(bounds[2] <= -30 and bounds[3] >= 30, "the mask does not cover the hull: %s" % (bounds,))

# Overlap is a point array: the Cylinder source has points only on its rims, so the outline
# check uses cylinders with points along their length (Tube of a Line; strips and caps).
ta = Tube(Input=Line(Point1=[0, -30, 0], Point2=[0, 30, 0], Resolution=120), Radius=r, NumberofSides=128, Capping=1)
tb = Tube(Input=Line(Point1=[0, 0, -30], Point2=[0, 0, 30], Resolution=120), Radius=r, NumberofSides=128, Capping=1)
hull = betest.fetch(BundleIntersection(Input=ta, Bundle=tb, VoxelSize=0.5))
tvol = hull.GetFieldData().GetArray("OverlapVolume").GetValue(0)
print("tube cylinders: OverlapVolume %.1f mm3 (%+.2f%%)" % (tvol, 100 * (tvol / exact - 1)), flush=True)
betest.check(abs(tvol / exact - 1) <= 0.05, "tube overlap volume %.1f not within 5%% of %.1f" % (tvol, exact))
ov = vtk_to_numpy(hull.GetPointData().GetArray("Overlap"))
pts = gc.fiber_points(hull)
inside_b = np.hypot(pts[:, 0], pts[:, 1]) < r - 0.5   # clearly inside the z cylinder
outside_b = np.hypot(pts[:, 0], pts[:, 1]) > r + 0.5
print("Overlap: %.2f .. %.2f mm; negative at %.3f of the points clearly inside, %.3f of those clearly outside"
      % (ov.min(), ov.max(), (ov[inside_b] < 0).mean(), (ov[outside_b] < 0).mean()), flush=True)
betest.check((ov[inside_b] < 0).all(), "Overlap is not negative inside the other bundle")
betest.check((ov[outside_b] > 0).all(), "Overlap is not positive outside the other bundle")
# On the top line x = 0, z = r of the y cylinder the outline lies at |y| = r: Overlap = |y| - r.
line = (np.abs(pts[:, 0]) < 1e-3) & (np.abs(pts[:, 2] - r) < 1e-3) & (np.abs(pts[:, 1]) < 29)
err = np.abs(ov[line] - (np.abs(pts[line, 1]) - r))
print("Overlap along x=0, z=r: %d points, max |error| %.3f mm" % (line.sum(), err.max()), flush=True)
betest.check(line.sum() > 10 and err.max() <= 1.0, "Overlap along the side line is off by %.3f mm" % err.max())

# Fibers as the second bundle: the phantom's bundle 1 against the hull of bundle 0.
ph = HARDIPhantom(NumberOfFibers=60)
b0 = Threshold(Input=OutputPort(ph, 1), Scalars=["CELLS", "Bundle"], LowerThreshold=0, UpperThreshold=0)
b1 = Threshold(Input=OutputPort(ph, 1), Scalars=["CELLS", "Bundle"], LowerThreshold=1, UpperThreshold=1)
fb = betest.fetch(BundleIntersection(Input=FiberHull(Input=b0), Bundle=b1))
fvol = fb.GetFieldData().GetArray("OverlapVolume").GetValue(0)
fo = vtk_to_numpy(fb.GetPointData().GetArray("Overlap"))
print("phantom bundle 0 hull x bundle 1 fibers: OverlapVolume %.0f mm3, Overlap < 0 at %.3f of the hull" % (fvol, (fo < 0).mean()), flush=True)
betest.check(fvol > 1000 and 0 < (fo < 0).mean() < 0.5, "the crossing bundles should overlap at the crossing")

# Bad input.
gc.clear()
bad = betest.fetch(BundleIntersection(Input=OutputPort(ph, 1), Bundle=b1))
betest.check(bad is None or bad.GetNumberOfPoints() == 0, "fibers as the hull input should give an empty output")
betest.check(gc.said("no polygons"), "no error for a hull input without polygons: %s" % gc.messages)
betest.finish()
