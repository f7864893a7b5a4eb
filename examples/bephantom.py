"""The pipeline every figure example (and scripts/demo.py) starts from, on the built-in phantom.

HARDI phantom (two bundles crossing at 60 degrees: bundle 0 along x stands in for the paper's
pyramidal tract, bundle 1 for the corpus callosum) -> HARDI Model (CSA ODF, peaks, ISMI) ->
Fiber Tracking from one seed sphere per bundle -> Fiber Hull of each bundle, Fiber Distance
(each fiber to its own hull; bundle 1 also to bundle 0's hull), Bundle Intersection (each hull
marked where the other bundle passes).

To use your own data, replace `tracks()` by a reader, e.g.
    fibers0 = TractogramReader(FileNames=["/data/cst.tck"])
and keep the rest. The plugin is found from $BE_PLUGIN or the build tree next to this folder.
"""
import os
import sys
import time

from paraview.simple import *

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
T0 = time.time()


def progress(msg):
    print("[%5.1fs] %s" % (time.time() - T0, msg), flush=True)


def plugin_path():
    p = os.environ.get("BE_PLUGIN") or os.path.join(
        ROOT, "build/lib/paraview-5.11/plugins/BundleExplorer/BundleExplorer.so")
    if not os.path.exists(p):
        sys.exit("BundleExplorer plugin not found at %s (build it, or set BE_PLUGIN)" % p)
    return p


def load(ns=None, plugin=None, server_port=None):
    """Loads the plugin into namespace ns (connecting to a pvserver first when asked)."""
    plugin = plugin or plugin_path()
    if server_port:
        progress("connecting to pvserver on 127.0.0.1:%d (rendering on the server)" % server_port)
        Connect("127.0.0.1", server_port)
        LoadPlugin(plugin, remote=True, ns=globals())
        GetSettingsProxy("RenderViewSettings").RemoteRenderThreshold = 0
    LoadPlugin(plugin, remote=False, ns=globals())
    if ns is not None:
        LoadPlugin(plugin, remote=False, ns=ns)


def tracks():
    """Phantom -> model -> two tracked bundles. Returns (phantom, model, bundle0, bundle1)."""
    progress("HARDI phantom: 2 bundles crossing at 60 degrees, b=3000, 60 directions, SNR 25")
    phantom = HARDIPhantom(registrationName="Phantom", Dimensions=[48, 48, 24],
                              CrossingAngle=60, BundleRadius=9, NumberOfDirections=60, SNR=25)
    progress("HARDI model: CSA Q-ball ODF (order 6), GFA, peaks, ISMI per voxel")
    model = HARDIModel(registrationName="HARDIModel", Input=phantom)
    model.UpdatePipeline()
    progress("tracking bundle 0 (along x, 'pyramidal tract') and bundle 1 (at 60 degrees, "
             "'corpus callosum')")
    b0 = FiberTracking(registrationName="Bundle0", Input=model, SeedCenter=[-30, 0, 0],
                          SeedRadius=6, SeedsPerVoxel=2)
    b1 = FiberTracking(registrationName="Bundle1", Input=model, SeedCenter=[15, 26, 0],
                          SeedRadius=6, SeedsPerVoxel=2)
    for b in (b0, b1):
        b.UpdatePipeline()
    progress("  %d + %d fibers" % (b0.GetDataInformation().GetNumberOfCells(),
                                    b1.GetDataInformation().GetNumberOfCells()))
    return phantom, model, b0, b1


def geometry(b0, b1):
    """Hulls, distances and intersections of two bundles (any fiber sources)."""
    progress("Fiber Hull of both bundles")
    g = {"fibers0": b0, "fibers1": b1}
    g["hull0"] = FiberHull(registrationName="Hull0", Input=b0)
    g["hull1"] = FiberHull(registrationName="Hull1", Input=b1)
    for h in (g["hull0"], g["hull1"]):
        h.UpdatePipeline()
    progress("  %d + %d hull triangles" % (g["hull0"].GetDataInformation().GetNumberOfCells(),
                                            g["hull1"].GetDataInformation().GetNumberOfCells()))
    progress("Fiber Distance: every fiber point to its own hull; bundle 1 to bundle 0's hull")
    g["dist0"] = FiberDistance(registrationName="Distance0", Input=b0)
    g["dist1"] = FiberDistance(registrationName="Distance1", Input=b1)
    g["dist10"] = FiberDistance(registrationName="Distance1To0", Input=b1, Surface=g["hull0"])
    g["dist01"] = FiberDistance(registrationName="Distance0To1", Input=b0, Surface=g["hull1"])
    progress("Bundle Intersection: each hull against the other bundle (Overlap)")
    g["marked0"] = BundleIntersection(registrationName="Intersection0", Input=g["hull0"],
                                         Bundle=b1)
    g["marked1"] = BundleIntersection(registrationName="Intersection1", Input=g["hull1"],
                                         Bundle=b0)
    for k in ("dist0", "dist1", "dist10", "dist01", "marked0", "marked1"):
        g[k].UpdatePipeline()
    return g


def view(size=(800, 600), background=(0.12, 0.12, 0.15)):
    v = CreateRenderView()
    v.ViewSize = list(size)
    v.OrientationAxesVisibility = 0
    try:
        v.UseColorPaletteForBackground = 0
    except AttributeError:
        pass
    v.Background = list(background)
    # keep the cameras the figures set (the first render would otherwise reset it)
    import paraview.simple
    paraview.simple._DisableFirstRenderCameraReset()
    return v


def tubes(src, v, coding="Direction", radius=0.35, **props):
    """Shows fibers as streamtubes: coding 'Direction', 'ISMI', 'Hull Distance' or 'Color Map'."""
    d = Show(src, v)
    d.SetRepresentationType("Streamtubes")
    d.ColorArrayName = ["POINTS", ""]
    d.TubeRadius = radius
    d.ColorCoding = coding
    for k, val in props.items():
        setattr(d, k, val)
    return d


def hull(src, v, color=(0.55, 0.65, 0.85), **props):
    """Shows a hull with the Fiber Hull representation (Phong + silhouettes, cutaways)."""
    d = Show(src, v)
    d.SetRepresentationType("Fiber Hull")
    d.ColorArrayName = ["POINTS", ""]
    d.AmbientColor = d.DiffuseColor = list(color)
    d.CutawayMode = "None"
    d.IntersectionMarking = 0
    d.CutawayOpacity = 0.0
    for k, val in props.items():
        setattr(d, k, val)
    return d


def layout(v):
    """Puts view v in a layout of its own size (once), as the Qt client needs for a state file:
    views outside any layout load but are not shown."""
    if GetLayout(v) is None:
        lay = CreateLayout("BundleExplorer")
        AssignViewToLayout(view=v, layout=lay)
        lay.SetSize(*[int(x) for x in v.ViewSize])
    return GetLayout(v)


def camera(v, position, focal=(0, 0, 0), up=(0, 0, 1), angle=30):
    v.CameraPosition = list(position)
    v.CameraFocalPoint = list(focal)
    v.CameraViewUp = list(up)
    v.CameraViewAngle = angle


def shoot(v, path, size=None):
    Render(v)
    SaveScreenshot(path, v, ImageResolution=list(size or v.ViewSize))
    progress("wrote %s" % path)
    return path


def standalone(main):
    """Runs main(view, geometry, outdir) on the phantom: pvpython figN_*.py [OUTDIR]."""
    out = sys.argv[1] if len(sys.argv) > 1 else "."
    os.makedirs(out, exist_ok=True)
    load()
    phantom, model, b0, b1 = tracks()
    g = geometry(b0, b1)
    v = view()
    paths = main(v, g, out)
    release()
    return paths


def hide_all(v):
    for s in GetSources().values():
        Hide(s, v)


def release():
    """Deletes the views (pvpython otherwise aborts with GLXBadContext at exit under Xvfb)."""
    for v in list(GetViews()):
        Delete(v)
