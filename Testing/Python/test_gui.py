"""GUI: the Qt client (paraview --script=... --exit) loads the plugin and uses its proxies."""
import os

import betest
from paraview.simple import *

betest.load_plugin(globals())
ph = HARDIPhantom(Dimensions=[24, 24, 10], NumberOfDirections=12)
ph.UpdatePipeline()
betest.check(ph.GetDataInformation().GetNumberOfPoints() == 24 * 24 * 10, "phantom in the GUI")
fibers = OutputPort(ph, 1)
view = GetActiveViewOrCreate("RenderView")
Show(fibers, view)
Render(view)
shot = os.path.join(betest.OUTPUT, "gui_phantom_fibers.png")
SaveScreenshot(shot, view, ImageResolution=[400, 300])
betest.check(betest.read_png(shot).std() > 3.0, "GUI screenshot is blank")
from paraview import servermanager
betest.check(servermanager.ProxyManager().GetPrototypeProxy("sources", "HARDIPhantom") is not None,
             "HARDIPhantom definition missing in the GUI session")
betest.finish()
