"""GUI: the Qt client (paraview --script=... --exit) draws the "Streamtubes" representation
like pvpython does (the joints scene against its baseline) and offers it among the
representation types of polyline data."""
import os

import betest
from paraview.simple import *

betest.load_plugin(globals())
import test_streamtubes_render as scenes

view = betest.plain_view([0.16, 0.16, 0.2], view=GetActiveViewOrCreate("RenderView"))
d = scenes.show_scene("joints", view)
betest.check("Streamtubes" in d.Representation.Available, "Streamtubes not offered in the GUI")
Render(view)
shot = os.path.join(betest.OUTPUT, "streamtubes_joints_gui.png")
SaveScreenshot(shot, view, ImageResolution=scenes.SIZE)
betest.compare_image(shot, "streamtubes_joints", tolerance=2.0, max_bad_fraction=0.01)
betest.finish()
