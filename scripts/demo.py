"""BundleExplorer demo on the built-in phantom (run through scripts/demo.sh).

Loads the HARDI phantom (two bundles crossing at 60 degrees, as the paper's pyramidal tract and
corpus callosum), fits the HARDI model (CSA ODF, peaks, ISMI), tracks both bundles from seed
spheres, writes them as .tck/.trk with the plugin's writers and reads them back, computes both
Fiber Hulls, Fiber Distance and Bundle Intersection, renders the paper's Figures 1-7 and 9 with
the figure scripts in examples/ (one per figure), and saves a ParaView state file to continue
interactively (paraview --state=OUT/bundleexplorer.pvsm).

Usage: pvpython scripts/demo.py OUTDIR PLUGIN [--server PORT]
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                                "examples"))
import bephantom as be
import fig1_streamtubes
import fig2_color_codings
import fig3_marker_cutaway
import fig4_view_center_cutaway
import fig5_view_vector_cutaway
import fig6_intersection
import fig7_plane
import fig9_distance_two_bundles
from paraview.simple import *

out, plugin = sys.argv[1], sys.argv[2]
server_port = int(sys.argv[sys.argv.index("--server") + 1]) if "--server" in sys.argv else None
os.makedirs(out, exist_ok=True)
progress = be.progress
be.load(globals(), plugin, server_port)

phantom, model, tract0, tract1 = be.tracks()
info = phantom.GetDataInformation()
progress("  phantom: %d voxels x %d volumes" % (info.GetNumberOfPoints(),
                                                 phantom.PointData["DWI"].GetNumberOfComponents()))

# Bundle 0 goes through TrackVis (.trk keeps the per-point ISMI that Figure 2 colors by),
# bundle 1 through MRtrix (.tck: positions only, all its figures need).
trk = os.path.join(out, "bundle0.trk")
tck = os.path.join(out, "bundle1.tck")
progress("writing %s (TrackVis) and %s (MRtrix) and reading them back" % (trk, tck))
SaveData(trk, proxy=tract0)
SaveData(tck, proxy=tract1)
fibers0 = TractogramReader(registrationName="Bundle0File", FileNames=[trk])
fibers1 = TractogramReader(registrationName="Bundle1File", FileNames=[tck])
for f in (fibers0, fibers1):
    f.UpdatePipeline()

g = be.geometry(fibers0, fibers1)

view = be.view(size=(800, 600))
figures = (fig1_streamtubes, fig2_color_codings, fig3_marker_cutaway, fig4_view_center_cutaway,
           fig5_view_vector_cutaway, fig6_intersection, fig7_plane, fig9_distance_two_bundles)
for i, fig in enumerate(figures):
    progress("figure %d of %d: %s" % (i + 1, len(figures), fig.TITLE))
    fig.render(view, g, out)

# Overview (README's first picture): the phantom's fiber-count slice and outline, the fibers
# as lines colored by their ISMI class (isotropic white, single yellow, multiple red).
be.hide_all(view)
sl = Slice(registrationName="AxialSlice", Input=phantom)
sl.SliceType = "Plane"
sl.SliceType.Origin = [0, 0, -6]
sl.SliceType.Normal = [0, 0, 1]
sd = Show(sl, view)
ColorBy(sd, ("POINTS", "FiberCount"))
lut = GetColorTransferFunction("FiberCount")
lut.ApplyPreset("Grayscale", True)
lut.RescaleTransferFunction(0.0, 3.0)
lut.AutomaticRescaleRangeMode = "Never"

# Fibers colored by the ISMI class along them (paper: isotropic white, single yellow,
# multiple red).
ismi_lut = GetColorTransferFunction("ISMI")
ismi_lut.InterpretValuesAsCategories = 1
ismi_lut.Annotations = ["0", "isotropic", "1", "single fiber", "2", "multiple fibers"]
ismi_lut.IndexedColors = [1.0, 1.0, 1.0, 1.0, 0.9, 0.1, 0.9, 0.1, 0.1]
for t in (tract0, tract1):  # the tracker's output: .tck does not carry ISMI
    fd = Show(t, view)
    ColorBy(fd, ("POINTS", "ISMI"))
    fd.SetRepresentationType("Surface")
    fd.LineWidth = 2.0
outline = Show(phantom, view)
outline.SetRepresentationType("Outline")
outline.ColorArrayName = [None, ""]

be.camera(view, position=(70, -170, 120), focal=(0, 0, -2))
be.shoot(view, os.path.join(out, "overview_ismi.png"))

# The state the user continues from: Figure 7's plane exploration (both hulls and both
# bundles' streamtubes), every other filter of the pipeline in the Pipeline Browser.
fig7_plane.render(view, g, out)

# The Qt client shows only views that sit in a layout (a pvpython view has none): without
# this, paraview --state opens the pipeline with an empty view area.
be.layout(view)
state = os.path.join(out, "bundleexplorer.pvsm")
SaveState(state)
progress("wrote %s (open with: paraview --state=%s)" % (state, state))
progress("done")
be.release()
