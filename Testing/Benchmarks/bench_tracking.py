#!/usr/bin/env pvpython
"""Tracking speed: FiberTracking (the plugin filter, be::trackAll underneath) against MRtrix3
`tckgen -algorithm SD_STREAM -nthreads N` and DIPY 1.6 `LocalTracking` with
`DeterministicMaximumDirectionGetter`, on the same phantom, seed region and seed count, step,
angle, lengths and white-matter mask, rounds interleaved, medians over --runs.

Data: HARDIPhantom (--dims, --angle crossing, SNR --snr, 60 directions at b = 3000). Each tool
uses its own model of the same DWI, fitted before the timing starts (not timed): ours
HARDIModel (--model CSA or CSD) peaks; MRtrix `dwi2response fa` + `dwi2fod csd` FOD; DIPY
`CsaOdfModel` (order 6) SH. Seeds: --seeds points uniform in the sphere (--center, --radius),
the same points for ours (Seeds port) and DIPY (the first --dipy-seeds of them: DIPY takes
~5 ms a seed); MRtrix draws as many from the same sphere
(`-seed_sphere ... -seeds N -select 0`: tckgen takes no point list). Step 0.5 mm, 45 degrees per
step, lengths 5..300 mm, stopping at the white-matter mask (FiberCount > 0; ours also stops at
GFA < 0.1 as by default, SD_STREAM at FOD amplitude 0.1). Timed: ours UpdatePipeline of
FiberTracking (its Tracker setup, the distance transform, included); MRtrix the whole tckgen
process (with reading its FOD, writing the .tck); DIPY the LocalTracking generator drained into
Streamlines in a fresh /usr/bin/python3 process (one thread: DIPY's tracking is serial).
"fibers" = output streamlines of at least MinLength; seeds/s are printed as well because
SD_STREAM drops many seeds.

    VTK_SMP_MAX_THREADS=2 pvpython Testing/Benchmarks/bench_tracking.py \
        --plugin BUILD/lib/paraview-5.11/plugins/BundleExplorer/BundleExplorer.so [--tmpdir /tmp]
"""
import argparse
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

ap = argparse.ArgumentParser()
ap.add_argument("--plugin", required=True)
ap.add_argument("--tmpdir", default=tempfile.gettempdir())
ap.add_argument("--dims", type=int, nargs=3, default=[60, 60, 24])
ap.add_argument("--angle", type=float, default=60)
ap.add_argument("--snr", type=float, default=25)
ap.add_argument("--model", default="CSA", choices=["CSA", "CSD"])
ap.add_argument("--seeds", type=int, default=20000)
ap.add_argument("--dipy-seeds", type=int, default=2000, help="the first N of the seeds for DIPY (0: all)")
ap.add_argument("--center", type=float, nargs=3, default=[-30.0, 0.0, 0.0])
ap.add_argument("--radius", type=float, default=6.0)
ap.add_argument("--threads", type=int, default=2)
ap.add_argument("--runs", type=int, default=5)
ap.add_argument("--json", default="", help="also write the measured row to this file (see bejson.py)")
ap.add_argument("--compare-reference-length", type=float, default=None, metavar="MM",
                help="also time ours with FiberTracking.ReferenceLength = MM (0: the last step as the peak "
                     "reference, the behaviour before that option) in the same rounds, and print the ratio")
args = ap.parse_args()

from paraview.simple import *  # noqa: E402
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Python"))
from mifwrite import write_mif  # noqa: E402
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy  # noqa: E402
from vtkmodules.vtkCommonCore import vtkPoints  # noqa: E402
from vtkmodules.vtkCommonDataModel import vtkPolyData  # noqa: E402
from paraview import servermanager as sm  # noqa: E402

LoadPlugin(args.plugin, remote=False, ns=globals())
work = os.path.join(args.tmpdir, "bench_tracking")
os.makedirs(work, exist_ok=True)
P = lambda n: os.path.join(work, n)  # noqa: E731

STEP, ANGLE, MINLEN, MAXLEN = 0.5, 45.0, 5.0, 300.0

# --- the phantom and its export -----------------------------------------------------------------
ph = HARDIPhantom(Dimensions=args.dims, CrossingAngle=args.angle, SNR=args.snr, NumberOfDirections=60)
ph.UpdatePipeline()
img = sm.Fetch(ph)
dims = img.GetDimensions()
h = img.GetSpacing()[0]
origin = img.GetOrigin()
pd = img.GetPointData()
dwi = vtk_to_numpy(pd.GetArray("DWI")).astype(np.float32)
nt = dwi.shape[1]
wm = (vtk_to_numpy(pd.GetArray("FiberCount")) > 0).astype(np.float32)
bvals = vtk_to_numpy(img.GetFieldData().GetArray("BValues")).astype(np.float64).ravel()
bvecs = vtk_to_numpy(img.GetFieldData().GetArray("GradientDirections")).astype(np.float64).reshape(-1, 3)


scheme = ["dw_scheme: %.9g,%.9g,%.9g,%g" % (g[0], g[1], g[2], b) for g, b in zip(bvecs, bvals)]
write_mif(P("dwi.mif"), dwi, nt, dims, h, origin, scheme)
write_mif(P("wm.mif"), wm, 1, dims, h, origin)
np.save(P("dwi.npy"), dwi)
np.save(P("wm.npy"), wm)
np.save(P("bvals.npy"), bvals)
np.save(P("bvecs.npy"), bvecs)
np.save(P("grid.npy"), np.array([dims[0], dims[1], dims[2], h, origin[0], origin[1], origin[2]]))

rng = np.random.default_rng(1)
n = args.seeds
u = rng.normal(size=(n, 3))
u /= np.linalg.norm(u, axis=1, keepdims=True)
pts = np.asarray(args.center) + u * (args.radius * rng.random(n) ** (1 / 3))[:, None]
np.save(P("seeds.npy"), pts)

q = lambda c: subprocess.run(c + " -quiet -force -nthreads %d" % args.threads, shell=True, check=True,  # noqa: E731
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
q("dwi2response fa %s %s -mask %s" % (P("dwi.mif"), P("resp.txt"), P("wm.mif")))
q("dwi2fod csd %s %s %s -mask %s" % (P("dwi.mif"), P("resp.txt"), P("fod.mif"), P("wm.mif")))

# --- ours ---------------------------------------------------------------------------------------
model = HARDIModel(Input=ph, Model=args.model)
model.UpdatePipeline()  # the fit: not timed
mask = PassArrays(Input=ph, PointDataArrays=["FiberCount"], CellDataArrays=[], FieldDataArrays=[])
vp = vtkPoints()
vp.SetData(numpy_to_vtk(pts.astype(np.float64), deep=1))
seedpd = vtkPolyData()
seedpd.SetPoints(vp)
seedsrc = TrivialProducer()
seedsrc.GetClientSideObject().SetOutput(seedpd)
trk = FiberTracking(Input=model, Seeds=seedsrc, Mask=mask, SeedType="Seeds input", StepSize=STEP,
                    MaxAngle=ANGLE, MinLength=MINLEN, MaxLength=MAXLEN)
trk.UpdatePipeline()


def run_ours(k, reference_length=-1.0):
    trk.MaxLength = MAXLEN - 1e-6 * ((k + 1) % 2)  # a new value: the filter re-executes, the model does not
    trk.ReferenceLength = reference_length
    t0 = time.perf_counter()
    trk.UpdatePipeline()
    s = time.perf_counter() - t0
    info = trk.GetDataInformation()
    return s, info.GetNumberOfCells(), info.GetNumberOfPoints()


def run_mrtrix(k):
    cmd = ("tckgen %s %s -algorithm SD_STREAM -seed_sphere %g,%g,%g,%g -seeds %d -select 0 -step %g -angle %g "
           "-minlength %g -maxlength %g -cutoff 0.1 -mask %s -quiet -force -nthreads %d") % (
        P("fod.mif"), P("sd.tck"), *args.center, args.radius, n, STEP, ANGLE, MINLEN, MAXLEN, P("wm.mif"), args.threads)
    t0 = time.perf_counter()
    subprocess.run(cmd, shell=True, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                   env=dict(os.environ, MRTRIX_RNG_SEED=str(k)))
    s = time.perf_counter() - t0
    with open(P("sd.tck"), "rb") as f:
        head = f.read(4096).decode("latin-1")
    count = int(re.search(r"\ncount: (\d+)", head).group(1))
    size = os.path.getsize(P("sd.tck")) - int(re.search(r"\nfile: \. (\d+)", head).group(1))
    return s, count, size // 12 - 2 * count - 1  # float32 triplets less the NaN separators and the end


DIPY_CHILD = r"""
import sys, time, warnings
import numpy as np
warnings.simplefilter("ignore")
from dipy.core.gradients import gradient_table
from dipy.data import default_sphere
from dipy.direction import DeterministicMaximumDirectionGetter
from dipy.reconst.shm import CsaOdfModel
from dipy.tracking.local_tracking import LocalTracking
from dipy.tracking.stopping_criterion import BinaryStoppingCriterion
from dipy.tracking.streamline import Streamlines
from dipy.tracking.utils import length
w, nseeds, runs = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
L = lambda n: np.load(w + "/" + n + ".npy")
nx, ny, nz, h, ox, oy, oz = L("grid")
nx, ny, nz = int(nx), int(ny), int(nz)
dwi = L("dwi")
data = dwi.reshape(nz, ny, nx, -1).transpose(2, 1, 0, 3)
wm = L("wm").reshape(nz, ny, nx).transpose(2, 1, 0) > 0
gtab = gradient_table(L("bvals"), L("bvecs"))
affine = np.array([[h, 0, 0, ox], [0, h, 0, oy], [0, 0, h, oz], [0, 0, 0, 1.0]])
fit = CsaOdfModel(gtab, 6, smooth=0.006).fit(data, mask=wm)
dg = DeterministicMaximumDirectionGetter.from_shcoeff(fit.shm_coeff, max_angle=45.0, sphere=default_sphere)
sc = BinaryStoppingCriterion(wm)
seeds = L("seeds")[:nseeds]
for r in range(runs):
    t0 = time.perf_counter()
    sl = Streamlines(LocalTracking(dg, sc, seeds, affine, step_size=0.5, maxlen=600, return_all=True))
    s = time.perf_counter() - t0
    keep = np.array(list(length(sl))) >= 5.0
    npts = sum(len(x) for x, k in zip(sl, keep) if k)
    print("seconds=%.4f fibers=%d points=%d" % (s, int(keep.sum()), npts), flush=True)
"""


def run_dipy(nseeds, runs):
    out = subprocess.run(["/usr/bin/python3", "-c", DIPY_CHILD, work, str(nseeds), str(runs)], check=True,
                         capture_output=True, text=True, env=dict(os.environ, OMP_NUM_THREADS="1",
                                                                  OPENBLAS_NUM_THREADS="1")).stdout
    return [tuple(float(v) for v in re.findall(r"=(\S+)", line)) for line in out.splitlines() if "seconds=" in line]


ours, mrtrix, ours_ref = [], [], []
for k in range(args.runs):  # interleaved rounds
    ours.append(run_ours(k))
    mrtrix.append(run_mrtrix(k + 1))
    if args.compare_reference_length is not None:
        ours_ref.append(run_ours(k + 1, args.compare_reference_length))
nd = args.dipy_seeds or n
dipy = run_dipy(nd, args.runs)


medians = {}


def summary(name, rows, nseeds):
    s = statistics.median(r[0] for r in rows)
    f = statistics.median(r[1] for r in rows)
    p = statistics.median(r[2] for r in rows)
    print("%-44s %8.3f s  %7d fibers  %6.1f pts/fiber  %9.0f fibers/s  %9.0f seeds/s" % (
        name, s, f, p / max(f, 1), f / s, nseeds / s))
    medians[name] = (s, f, nseeds)
    return f / s, nseeds / s


print("phantom %s, %g deg, SNR %g, %d seeds in a %g mm sphere at %s; %d threads; medians of %d runs; load %s" % (
    "x".join(map(str, dims)), args.angle, args.snr, n, args.radius, args.center, args.threads, args.runs,
    open("/proc/loadavg").read().split()[:3]))
fo, so = summary("ours FiberTracking (%s peaks)" % args.model, ours, n)
fm, smr = summary("MRtrix tckgen SD_STREAM -nthreads %d" % args.threads, mrtrix, n)
fd, sd = summary("DIPY LocalTracking deterministic (1 thread)", dipy, nd)
print("fibers/s ratio ours/MRtrix %.2f, ours/DIPY %.1f; seeds/s ratio ours/MRtrix %.2f, ours/DIPY %.1f" % (
    fo / fm, fo / fd, so / smr, so / sd))
print("runs (s): ours %s; MRtrix %s; DIPY %s" % ([round(r[0], 3) for r in ours], [round(r[0], 3) for r in mrtrix],
                                                 [round(r[0], 3) for r in dipy]))
if args.json:
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import bejson

    def tool(label, name, fps):
        s, f, ns = medians[name]
        return bejson.side(label, value=fps, unit="fibers/s", seconds=s,
                           detail="%d fibers from %d seeds" % (f, ns))

    names = list(medians)
    bejson.write(args.json, "bench_tracking", [bejson.row(
        "tracking, %d seeds, %g deg phantom (%s)" % (n, args.angle, args.model),
        tool("FiberTracking", names[0], fo),
        [tool("MRtrix tckgen SD_STREAM -nthreads %d" % args.threads, names[1], fm),
         tool("DIPY LocalTracking (1 thread, %d seeds)" % nd, names[2], fd)],
        # issue 4: fibers per second >= 1x MRtrix SD_STREAM and >= 10x DIPY
        [bejson.ratio("vs MRtrix per fiber", fo / fm, "x", ">=", 1),
         bejson.ratio("vs DIPY per fiber", fo / fd, "x", ">=", 10),
         bejson.ratio("vs MRtrix per seed", so / smr, "x"),
         bejson.ratio("vs DIPY per seed", so / sd, "x")],
        "medians of %d runs, %d threads" % (args.runs, args.threads))])
if ours_ref:
    fr, _ = summary("ours, ReferenceLength = %g" % args.compare_reference_length, ours_ref, n)
    print("fibers/s ratio ours (default) / ours (ReferenceLength = %g) %.2f; runs (s) %s" % (
        args.compare_reference_length, fo / fr, [round(r[0], 3) for r in ours_ref]))
