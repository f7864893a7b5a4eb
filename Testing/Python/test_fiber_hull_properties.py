"""pvpython: every property of the Fiber Hull representation (ServerManager XML) exists under
the name the issue gives it, is documented, has a domain with the stated range, round-trips a
non-default value, and clamps out-of-range values in the VTK class (checked through a
render that must not fail). Also: the representation type is offered for a hull."""
import betest
from paraview import servermanager
from paraview.simple import *

betest.load_plugin(globals())

# name: (non-default value, (min, max) of the range domain or None, default)
props = {
    "CutawayMode": ("Plane", None, "None"),
    "MarkerPosition": ([1.0, 2.0, 3.0], None, None),
    "MarkerRadius": (4.5, None, None),
    "CutawayRadius": (0.4, (0, 1), 0.25),
    "CutawaySmoothness": (0.1, (0, 1), 0.25),
    "FacingThreshold": (0.3, (0, 1), 0.6),
    "PlaneOrigin": ([1.0, -1.0, 0.5], None, None),
    "PlaneNormal": ([0.0, 1.0, 0.0], None, [1.0, 0.0, 0.0]),
    "PlaneOutlineColor": ([1.0, 0.5, 0.0], (0, 1), [1.0, 1.0, 0.0]),
    "PlaneOutlineWidth": (5.0, (0, 20), 3.0),
    "CutawayOpacity": (0.3, (0, 1), 0.0),
    "SilhouetteWidth": (2.5, (0, 10), 1.5),
    "SilhouetteColor": ([0.2, 0.2, 0.8], (0, 1), [0.0, 0.0, 0.0]),
    "SilhouetteDepthThreshold": (0.05, (0.0001, 1), 0.02),
    "IntersectionMarking": (1, None, 0),
    "OverlapArrayName": ("Other", None, "Overlap"),
    "IntersectionOpacity": (0.5, (0, 1), 0.2),
    "IntersectionColor": ([0.0, 1.0, 1.0], (0, 1), [0.55, 0.8, 1.0]),
    "IntersectionWidth": (1.0, (0, 20), 3.0),
    "DitheredTransparency": (1, None, 0),
}

ph = HARDIPhantom(NumberOfFibers=30)
hull = FiberHull(Input=OutputPort(ph, 1))
view = CreateRenderView()
view.ViewSize = [200, 150]
d = Show(hull, view)
rep_types = d.GetProperty("Representation").Available
betest.check("Fiber Hull" in rep_types, "'Fiber Hull' not among the representation types: %s" % rep_types)
d.SetRepresentationType("Fiber Hull")
modes = d.GetProperty("CutawayMode").Available
betest.check(modes == ["None", "Marker", "ViewCenter", "ViewVector", "Plane"], "CutawayMode values: %s" % modes)


def close(a, b):
    if hasattr(a, "GetData"):  # a VectorProperty
        a = a.GetData()
    if isinstance(a, (list, tuple)) and len(a) == 1 and not isinstance(b, (list, tuple)):
        a = a[0]
    if isinstance(a, (list, tuple)):
        return len(a) == len(b) and all(close(x, y) for x, y in zip(a, b))
    if isinstance(a, str) or isinstance(b, str):
        return a == b
    return abs(float(a) - float(b)) < 1e-9


for name, (value, rng, default) in props.items():
    prop = d.GetProperty(name)
    if not betest.check(prop is not None, "no property %s" % name):
        continue
    sm = prop.SMProperty
    doc = sm.GetDocumentation()
    betest.check(doc is not None and len(doc.GetDescription().split()) >= 5, "%s is undocumented" % name)
    if default is not None:
        betest.check(close(d.GetPropertyValue(name), default), "%s default %s, expected %s" % (name, d.GetPropertyValue(name), default))
    if rng is not None:
        dom = sm.GetDomain("range")
        ok = dom is not None and dom.GetMinimumExists(0) and dom.GetMaximumExists(0)
        if betest.check(ok, "%s has no range domain" % name):
            betest.check(close([dom.GetMinimum(0), dom.GetMaximum(0)], list(rng)),
                         "%s range [%g, %g], expected %s" % (name, dom.GetMinimum(0), dom.GetMaximum(0), rng))
    setattr(d, name, value)
    betest.check(close(d.GetPropertyValue(name), value), "%s did not keep %s: %s" % (name, value, d.GetPropertyValue(name)))
    Render(view)

# The bounds-driven defaults: marker and plane at the data's centre, marker radius a quarter
# of its largest extent.
d2 = Show(FiberHull(Input=OutputPort(ph, 1)), view)
b = hull.GetDataInformation().GetBounds()
mid = [(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2]
betest.check(close(list(d2.MarkerPosition), mid), "MarkerPosition default %s, data centre %s" % (list(d2.MarkerPosition), mid))
betest.check(close(list(d2.PlaneOrigin), mid), "PlaneOrigin default %s, data centre %s" % (list(d2.PlaneOrigin), mid))
extent = max(b[1] - b[0], b[3] - b[2], b[5] - b[4])
betest.check(abs(d2.MarkerRadius - 0.25 * extent) < 1e-6 * extent, "MarkerRadius default %g, a quarter of %g" % (d2.MarkerRadius, extent))

# out-of-range values reach the VTK class clamped and render without errors
d.CutawayRadius = 7.0
d.PlaneNormal = [0, 0, 0]
d.SilhouetteWidth = 50
Render(view)
for v in list(GetViews()):
    Delete(v)
for p in list(GetSources().values()):
    Delete(p)
betest.finish()
