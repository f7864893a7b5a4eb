"""pvpython: the plugin loads and every proxy it defines can be created by its public name."""
import glob
import os
import xml.etree.ElementTree as ET

import betest
from paraview import servermanager
from paraview.simple import *

betest.load_plugin(globals())
import paraview.simple as simple

xml_dir = os.environ["BE_XML_DIR"]
public = []
for f in sorted(glob.glob(os.path.join(xml_dir, "*.xml"))):
    for group in ET.parse(f).getroot():
        for proxy in group:
            if "name" in proxy.attrib and proxy.tag != "Proxy":
                public.append((group.attrib["name"], proxy.attrib["name"], proxy.attrib.get("label")))
betest.check(len(public) >= 6, "expected the readers, writers and phantom proxies, got %r" % public)

for group, name, label in public:
    p = servermanager.ProxyManager().NewProxy(group, name)
    betest.check(p is not None, "cannot create %s/%s" % (group, name))
    if group == "sources":
        fn = label.replace(" ", "")
        betest.check(fn == name, "pvpython function for %s would be %s" % (name, fn))
        betest.check(fn in globals(), "pvpython has no %s() after LoadPlugin" % fn)

# Readers are offered for their extensions (File > Open and OpenDataFile).
rf = servermanager.vtkSMProxyManager.GetProxyManager().GetReaderFactory()
# NIfTI readers check the header, so give them a real (nibabel-written) file.
import subprocess
nii_script = ("import nibabel as nb, numpy as np, sys; "
              "[nb.save(nb.Nifti1Image(np.zeros((2, 2, 2, 6), np.float32), np.eye(4)), f) for f in sys.argv[1:]]")
subprocess.check_call(["/usr/bin/python3", "-c", nii_script, os.path.join(betest.OUTPUT, "x.nii.gz"),
                       os.path.join(betest.OUTPUT, "x.nii")])
for ext, reader in (("x.tck", "TractogramReader"), ("x.trk", "TractogramReader"),
                    ("x.trx", "TractogramReader"), ("x.nii.gz", "DWIReader"), ("x.nii.gz", "SHImageReader"),
                    ("x.nii", "DWIReader"), ("x.nii", "SHImageReader")):
    if not ext.startswith("x.nii"):
        open(os.path.join(betest.OUTPUT, ext), "wb").close()
    readers = rf.GetReaders(os.path.join(betest.OUTPUT, ext), servermanager.ActiveConnection.Session)
    names = [readers.GetString(i) for i in range(readers.GetNumberOfStrings())]
    betest.check(reader in names, "%s not offered for %s (got %s)" % (reader, ext, names))

# Writers are offered by extension for polylines.
ph = HARDIPhantom()
betest.check(ph.Configuration == "Crossing", "phantom default configuration: %r" % ph.Configuration)
betest.finish()
