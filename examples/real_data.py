"""Real-data recipe: your own DWI (NIfTI + FSL bvals/bvecs) or your own tractograms to the
paper's figures, through the same pipeline as the phantom demo.

    pvpython examples/real_data.py OUTDIR --dwi dwi.nii.gz \\
        --seed0=X,Y,Z,R --seed1=X,Y,Z,R          # world (RAS mm) seed spheres, one per bundle
    pvpython examples/real_data.py OUTDIR --sh fod.mif [--basis "DIPY descoteaux07"] \
        --seed0=... --seed1=...                  # an SH/FOD image (MRtrix dwi2fod .mif/.nii, DIPY)
    pvpython examples/real_data.py OUTDIR --tracts cst.tck cc.trk   # skip modeling/tracking

bvals/bvecs are found beside the image (<stem>.bval/.bvec, <stem>.bvals/.bvecs, bvals/bvecs)
or given with --bvals/--bvecs. Writes OUTDIR/real_{codings_direction,codings_ismi,
intersection,distance}.png and OUTDIR/real.pvsm; the camera is placed from the data's bounds
(oblique, from the front-left above), so nothing here is phantom-specific. Seeds: pick them in
ParaView on the DWI's GFA (HARDI Model output), inside each bundle away from the crossing.
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bephantom as be
from paraview.simple import *

ap = argparse.ArgumentParser()
ap.add_argument("out")
ap.add_argument("--dwi")
ap.add_argument("--bvals", default="")
ap.add_argument("--bvecs", default="")


def sphere(text):
    v = [float(x) for x in text.split(",")]
    if len(v) != 4:
        raise argparse.ArgumentTypeError("a seed sphere is X,Y,Z,R")
    return v


# one argument X,Y,Z,R written as --seed0=X,Y,Z,R (pvpython takes "-25" for its own option)
ap.add_argument("--seed0", type=sphere, metavar="X,Y,Z,R")
ap.add_argument("--seed1", type=sphere, metavar="X,Y,Z,R")
ap.add_argument("--sh", help="SH/FOD image instead of --dwi: MRtrix dwi2fod .mif/.mif.gz or NIfTI, DIPY NIfTI")
ap.add_argument("--basis", default="MRtrix", choices=["MRtrix", "DIPY descoteaux07"])
ap.add_argument("--tracts", nargs=2, metavar=("BUNDLE0", "BUNDLE1"))
args = ap.parse_args()
os.makedirs(args.out, exist_ok=True)
be.load(globals())

if args.tracts:
    be.progress("reading %s and %s" % tuple(args.tracts))
    b0 = TractogramReader(registrationName="Bundle0", FileNames=[args.tracts[0]])
    b1 = TractogramReader(registrationName="Bundle1", FileNames=[args.tracts[1]])
else:
    if not ((args.dwi or args.sh) and args.seed0 and args.seed1):
        sys.exit("give --dwi or --sh with --seed0 and --seed1, or --tracts")
    if args.sh:
        be.progress("reading %s (%s basis)" % (args.sh, args.basis))
        dwi = SHImageReader(registrationName="SH", FileNames=[args.sh], Basis=args.basis)
        be.progress("HARDI model on the SH image (no fit): GFA, peaks, ISMI")
    else:
        be.progress("reading %s" % args.dwi)
        dwi = DWIReader(registrationName="DWI", FileNames=[args.dwi], BValuesFile=args.bvals,
                        BVectorsFile=args.bvecs)
        be.progress("HARDI model: CSA Q-ball ODF, GFA, peaks, ISMI")
    model = HARDIModel(registrationName="HARDIModel", Input=dwi)
    model.UpdatePipeline()
    be.progress("tracking from the two seed spheres")
    b0 = FiberTracking(registrationName="Bundle0", Input=model, SeedCenter=args.seed0[:3],
                       SeedRadius=args.seed0[3], SeedsPerVoxel=2)
    b1 = FiberTracking(registrationName="Bundle1", Input=model, SeedCenter=args.seed1[:3],
                       SeedRadius=args.seed1[3], SeedsPerVoxel=2)
for b in (b0, b1):
    b.UpdatePipeline()
n0, n1 = (b.GetDataInformation().GetNumberOfCells() for b in (b0, b1))
be.progress("  %d + %d fibers" % (n0, n1))
if n0 == 0 or n1 == 0:
    sys.exit("a bundle has no fibers: move its seed sphere into the bundle")
g = be.geometry(b0, b1)

bb = [GetSources()[k] for k in GetSources() if k[0] == "Hull0"][0].GetDataInformation().GetBounds()
c = [0.5 * (bb[0] + bb[1]), 0.5 * (bb[2] + bb[3]), 0.5 * (bb[4] + bb[5])]
size = max(bb[1] - bb[0], bb[3] - bb[2], bb[5] - bb[4])
hb = g["hull1"].GetDataInformation().GetBounds()
size = max(size, hb[1] - hb[0], hb[3] - hb[2], hb[5] - hb[4])


def oblique(v, dist):
    be.camera(v, position=(c[0] - 0.45 * dist, c[1] - 0.6 * dist, c[2] + 0.55 * dist), focal=c)


v = be.view()
has_ismi = "ISMI" in [a.GetName() for a in g["dist0"].PointData]
codings = [("Direction", "direction"), ("Hull Distance", "distance")]
if has_ismi:
    codings.insert(1, ("ISMI", "ismi"))
be.hide_all(v)
be.hull(g["hull0"], v, CutawayMode="ViewCenter", CutawayRadius=0.3, CutawaySmoothness=0.2)
oblique(v, 0.9 * size)
for coding, name in codings:   # Figure 2
    be.tubes(g["dist0"], v, coding=coding, radius=0.004 * size, MaxDistance=0.03 * size)
    be.shoot(v, os.path.join(args.out, "real_codings_%s.png" % name))
be.hide_all(v)                 # Figure 6, left
be.tubes(g["dist1"], v, coding="Direction", radius=0.004 * size)
be.hull(g["marked0"], v, IntersectionMarking=1, IntersectionOpacity=0.15)
oblique(v, 1.2 * size)
be.shoot(v, os.path.join(args.out, "real_intersection.png"))
be.hide_all(v)                 # Figure 9
be.tubes(g["dist10"], v, coding="Hull Distance", radius=0.004 * size, MaxDistance=0.15 * size)
be.hull(g["hull0"], v)
be.shoot(v, os.path.join(args.out, "real_distance.png"))
be.layout(v)   # so that paraview --state shows the view, not just the pipeline
SaveState(os.path.join(args.out, "real.pvsm"))
be.progress("wrote %s" % os.path.join(args.out, "real.pvsm"))
be.release()
