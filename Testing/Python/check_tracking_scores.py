#!/usr/bin/env pvpython
"""Tracking scores on the crossing phantom against MRtrix3 and DIPY (issue 4, "Correct on
phantoms with known truth"); prints one table row per phantom and tool.

For each source (--sources), crossing angle (--angles) and SNR (--snrs): "phantom" is
HARDIPhantom (default grid 40 x 40 x 20, 2 mm voxels, 60 directions at b = 3000, one b0);
"dipy" is the same geometry (bundle fractions and directions of the SNR-0 phantom) with the
signal simulated by DIPY's multi_tensor (fibre tensor eigenvalues 1.7, 0.3, 0.3 um^2/ms,
isotropic 0.9 um^2/ms elsewhere, S0 100, Rician noise sigma = S0/SNR), written as NIfTI + FSL
bvals/bvecs and read back through DWIReader (its gradients checked against the phantom's).
--seeds points uniform in a sphere (radius --radius) on bundle 0's axis at x = -24
mm (bundle 0 runs along x). Every tool gets the same step (0.5 mm), angle (45 degrees per step),
lengths (10..300 mm) and white-matter mask (FiberCount > 0):
- ours CSA / ours CSD: HARDIModel(Model=...) -> FiberTracking(Seeds = the seed points, Mask);
- MRtrix: dwi2response fa -> dwi2fod csd -> tckgen -algorithm SD_STREAM -seed_sphere (same
  sphere and seed count; tckgen takes no point list) -cutoff 0.1;
- DIPY 1.6: CsaOdfModel(order 6) -> DeterministicMaximumDirectionGetter.from_shcoeff
  (default_sphere) -> LocalTracking(BinaryStoppingCriterion(mask), the same seed points).
Scores, per output fiber (>= MinLength), computed here the same way for all four:
- traverse: both ends within one voxel of the volume's faces and no jump (crossed the crossing
  and stayed in bundle 0);
- jump: some point in the other bundle's voxels outside bundle 0's mask dilated by one voxel
  (3x3x3);
- in dil.: share of all fiber points inside bundle 0's dilated mask;
- angle: mean angle (degrees) of the fiber tangents (central differences) to x, the truth.
The "per seed" column is output fibers / seeds (SD_STREAM drops many seeds).

    pvpython Testing/Python/check_tracking_scores.py \
        --plugin BUILD/lib/paraview-5.11/plugins/BundleExplorer/BundleExplorer.so [--tmpdir /tmp]
"""
import argparse
import os
import subprocess
import sys
import tempfile

import numpy as np

from mifwrite import write_mif

ap = argparse.ArgumentParser()
ap.add_argument("--plugin", default=os.environ.get("BE_PLUGIN"))
ap.add_argument("--tmpdir", default=tempfile.gettempdir())
ap.add_argument("--angles", type=float, nargs="+", default=[90, 60, 45])
ap.add_argument("--snrs", type=float, nargs="+", default=[20, 30])
ap.add_argument("--seeds", type=int, default=500)
ap.add_argument("--radius", type=float, default=5.0)
ap.add_argument("--sources", nargs="+", default=["phantom", "dipy"], choices=["phantom", "dipy"])
ap.add_argument("--ours-only", action="store_true", help="skip MRtrix3 and DIPY")
ap.add_argument("--sim-seed", type=int, default=None,
                help="noise seed of the DIPY simulation (default: the crossing angle in degrees)")
ap.add_argument("--compare-peak-fit", action="store_true",
                help="add a row 'ours CSD, maxima': CSD with PeakOverlapFit off (the Newton-refined maxima)")
ap.add_argument("--check", action="store_true",
                help="exit 1 unless ours CSD traverses at least as often as SD_STREAM (-1%%), jumps <= 1%% and keeps "
                     ">= 99%% of its points in the dilated mask; exit 77 without MRtrix3 or DIPY (the ctest)")
args = ap.parse_args()
if args.check and args.ours_only:
    ap.error("--check needs MRtrix3 and DIPY (not --ours-only)")
import shutil  # noqa: E402
if args.check and (not all(shutil.which(t) for t in ("tckgen", "dwi2fod", "dwi2response")) or subprocess.run(
        ["/usr/bin/python3", "-c", "import dipy, nibabel"], capture_output=True).returncode != 0):
    print("MRtrix3 or DIPY missing: skipped", flush=True)
    sys.exit(77)

from paraview.simple import *  # noqa: E402
from paraview import servermanager as sm  # noqa: E402
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy  # noqa: E402
from vtkmodules.vtkCommonCore import vtkPoints  # noqa: E402
from vtkmodules.vtkCommonDataModel import vtkPolyData  # noqa: E402

LoadPlugin(args.plugin, remote=False, ns=globals())
work = os.path.join(args.tmpdir, "check_tracking_scores")
os.makedirs(work, exist_ok=True)
P = lambda n: os.path.join(work, n)  # noqa: E731
STEP, ANGLE, MINLEN, MAXLEN = 0.5, 45.0, 10.0, 300.0
CENTER = np.array([-24.0, 0.0, 0.0])

DIPY_CHILD = r"""
import sys, warnings
import numpy as np
warnings.simplefilter("ignore")
from dipy.core.gradients import gradient_table
from dipy.data import default_sphere
from dipy.direction import DeterministicMaximumDirectionGetter
from dipy.reconst.shm import CsaOdfModel
from dipy.tracking.local_tracking import LocalTracking
from dipy.tracking.stopping_criterion import BinaryStoppingCriterion
from dipy.tracking.streamline import Streamlines
w = sys.argv[1]
z = np.load(w + "/dipy_in.npz")
nx, ny, nz = (int(v) for v in z["dims"])
h, o = float(z["h"]), z["origin"]
data = z["dwi"].reshape(nz, ny, nx, -1).transpose(2, 1, 0, 3)
wm = z["wm"].reshape(nz, ny, nx).transpose(2, 1, 0) > 0
gtab = gradient_table(z["bvals"], z["bvecs"])
affine = np.array([[h, 0, 0, o[0]], [0, h, 0, o[1]], [0, 0, h, o[2]], [0, 0, 0, 1.0]])
fit = CsaOdfModel(gtab, 6, smooth=0.006).fit(data, mask=wm)
dg = DeterministicMaximumDirectionGetter.from_shcoeff(fit.shm_coeff, max_angle=float(z["angle"]), sphere=default_sphere)
sl = Streamlines(LocalTracking(dg, BinaryStoppingCriterion(wm), z["seeds"], affine, step_size=float(z["step"]),
                               maxlen=int(float(z["maxlen"]) / float(z["step"])), return_all=True))
off = np.concatenate([[0], np.cumsum([len(s) for s in sl])]).astype(np.int64)
np.savez(w + "/dipy_out.npz", pts=np.concatenate(list(sl)) if len(sl) else np.zeros((0, 3)), off=off)
"""


SIM_CHILD = r"""
import sys
import nibabel as nib
import numpy as np
from dipy.core.gradients import gradient_table
from dipy.sims.voxel import multi_tensor
w, snr, seed = sys.argv[1], float(sys.argv[2]), int(sys.argv[3])
z = np.load(w + "/sim_in.npz")
nx, ny, nz = (int(v) for v in z["dims"])
h, o = float(z["h"]), z["origin"]
bvals, g = z["bvals"], z["bvecs"]
gtab = gradient_table(bvals, g)
rng = np.random.default_rng(seed)
out = np.zeros((nx * ny * nz, len(bvals)), np.float32)
fiber = np.array([1.7e-3, 0.3e-3, 0.3e-3])
for v in range(nx * ny * nz):
    fr, td = z["fractions"][v], z["directions"][v].reshape(3, 3)
    keep = fr > 0
    if keep.any():
        mevals = np.tile(fiber, (int(keep.sum()), 1))
        frac = 100.0 * fr[keep] / fr[keep].sum()
        sig, _ = multi_tensor(gtab, mevals, S0=100.0, angles=td[keep], fractions=frac, snr=None)
    else:
        sig, _ = multi_tensor(gtab, np.array([[0.9e-3] * 3]), S0=100.0, angles=[(0, 0)], fractions=[100], snr=None)
    if snr > 0:  # Rician, sigma = S0 / SNR
        s = 100.0 / snr
        sig = np.hypot(sig + rng.normal(0, s, sig.shape), rng.normal(0, s, sig.shape))
    out[v] = sig
vol = out.reshape(nz, ny, nx, -1).transpose(2, 1, 0, 3)
affine = np.array([[h, 0, 0, o[0]], [0, h, 0, o[1]], [0, 0, h, o[2]], [0, 0, 0, 1.0]])
nib.save(nib.Nifti1Image(vol, affine), w + "/sim.nii.gz")
np.savetxt(w + "/sim.bval", bvals[None], fmt="%g")
# FSL bvecs: voxel axes with x flipped for a positive-determinant affine (here: world with -x).
np.savetxt(w + "/sim.bvec", (g * np.array([-1.0, 1.0, 1.0])).T, fmt="%.8f")
"""


def read_tck(path):
    raw = open(path, "rb").read()
    head = raw[:raw.index(b"END\n")].decode("latin-1")
    off = int([ln for ln in head.splitlines() if ln.startswith("file:")][0].split()[2])
    assert "Float32LE" in head, head
    v = np.frombuffer(raw[off:], "<f4").reshape(-1, 3)
    fibers, cur = [], []
    for p in v:
        if np.isinf(p[0]):
            break
        if np.isnan(p[0]):
            fibers.append(np.array(cur))
            cur = []
        else:
            cur.append(p)
    return fibers


def from_offsets(pts, off):
    return [pts[off[i]:off[i + 1]] for i in range(len(off) - 1)]


def score(fibers, dims, h, origin, bundle, nseeds):
    nx, ny, nz = dims
    b0 = (bundle & 1).reshape(nz, ny, nx).astype(bool)
    other = (bundle & ~1).reshape(nz, ny, nx) != 0
    pad = np.pad(b0, 1)
    dil = np.zeros_like(b0)
    for dz in range(3):
        for dy in range(3):
            for dx in range(3):
                dil |= pad[dz:dz + nz, dy:dy + ny, dx:dx + nx]
    half = h * np.array(dims) / 2.0
    center = np.asarray(origin) + h * (np.array(dims) - 1) / 2.0
    fibers = [f for f in fibers if len(f) > 1 and np.sum(np.linalg.norm(np.diff(f, axis=0), axis=1)) >= MINLEN - 1e-3]
    trav = jump = inn = npts = 0
    angles = []
    for f in fibers:
        idx = np.clip(np.floor((f - origin) / h + 0.5).astype(int), 0, np.array(dims) - 1)
        ind = dil[idx[:, 2], idx[:, 1], idx[:, 0]]
        jumped = bool(np.any(~ind & other[idx[:, 2], idx[:, 1], idx[:, 0]]))
        near = lambda p: bool(np.any(np.abs(p - center) >= half - h))  # noqa: E731
        trav += (near(f[0]) and near(f[-1]) and not jumped)
        jump += jumped
        inn += int(ind.sum())
        npts += len(f)
        t = np.gradient(f, axis=0)
        t /= np.maximum(np.linalg.norm(t, axis=1, keepdims=True), 1e-12)
        angles.append(np.degrees(np.arccos(np.clip(np.abs(t[:, 0]), 0, 1))))
    n = len(fibers)
    a = np.concatenate(angles) if angles else np.zeros(0)
    return dict(n=n, perseed=n / nseeds, trav=trav / max(n, 1), jump=jump / max(n, 1), inn=inn / max(npts, 1),
                angle=float(a.mean()) if len(a) else float("nan"))


def fibers_of(src):
    pd = sm.Fetch(src)
    if pd is None or pd.GetNumberOfPoints() == 0:
        return []
    pts = vtk_to_numpy(pd.GetPoints().GetData()).astype(np.float64)
    off = vtk_to_numpy(pd.GetLines().GetOffsetsArray()).astype(np.int64)
    return from_offsets(pts, off)


rows = []
rng = np.random.default_rng(7)
def dwi_arrays(src):
    img = sm.Fetch(src)
    pdat = img.GetPointData()
    return (img, vtk_to_numpy(pdat.GetArray("DWI")).astype(np.float32),
            vtk_to_numpy(img.GetFieldData().GetArray("BValues")).astype(np.float64).ravel(),
            vtk_to_numpy(img.GetFieldData().GetArray("GradientDirections")).astype(np.float64).reshape(-1, 3))


for source, snr in [(a, b) for a in args.sources for b in args.snrs]:
    for angle in args.angles:
        # Geometry (bundle masks, white matter) from the phantom; the signal from the phantom or
        # simulated by DIPY's multi_tensor on the same geometry and read back through DWIReader.
        geo = HARDIPhantom(CrossingAngle=angle, SNR=0 if source == "dipy" else snr, NumberOfDirections=60)
        img, dwi, bvals, bvecs = dwi_arrays(geo)
        dims, h, origin = img.GetDimensions(), img.GetSpacing()[0], np.array(img.GetOrigin())
        pdat = img.GetPointData()
        wm = (vtk_to_numpy(pdat.GetArray("FiberCount")) > 0).astype(np.float32)
        bundle = vtk_to_numpy(pdat.GetArray("BundleMask")).astype(np.int64)
        ph = geo
        if source == "dipy":
            np.savez(P("sim_in.npz"), dims=np.array(dims), h=h, origin=origin, bvals=bvals, bvecs=bvecs,
                     fractions=vtk_to_numpy(pdat.GetArray("Fractions")),
                     directions=vtk_to_numpy(pdat.GetArray("TrueDirections")))
            subprocess.run(["/usr/bin/python3", "-c", SIM_CHILD, work, str(snr),
                            str(int(angle) if args.sim_seed is None else args.sim_seed)], check=True)
            ph = DWIReader(FileNames=[P("sim.nii.gz")], BValuesFile=P("sim.bval"), BVectorsFile=P("sim.bvec"))
            gvecs = bvecs
            rimg, dwi, bvals, bvecs = dwi_arrays(ph)
            assert np.allclose(bvecs[bvals > 0], gvecs[bvals > 0], atol=1e-6), "DWIReader gradients differ"
            assert tuple(rimg.GetDimensions()) == tuple(dims) and np.allclose(rimg.GetOrigin(), origin), "grid"
        u = rng.normal(size=(args.seeds, 3))
        u /= np.linalg.norm(u, axis=1, keepdims=True)
        seeds = CENTER + u * (args.radius * rng.random(args.seeds) ** (1 / 3))[:, None]
        tag = "%s%g°, SNR %g" % ("DIPY sim. " if source == "dipy" else "", angle, snr)

        vp = vtkPoints()
        vp.SetData(numpy_to_vtk(seeds, deep=1))
        spd = vtkPolyData()
        spd.SetPoints(vp)
        seedsrc = TrivialProducer()
        seedsrc.GetClientSideObject().SetOutput(spd)
        mask = PassArrays(Input=geo, PointDataArrays=["FiberCount"], CellDataArrays=[], FieldDataArrays=[])
        first = len(rows)
        variants = [("CSA", "ours CSA", {}), ("CSD", "ours CSD", {})]
        if args.compare_peak_fit:
            variants.append(("CSD", "ours CSD, maxima", {"PeakOverlapFit": 0}))
        for model_name, label, extra in variants:
            model = HARDIModel(Input=ph, Model=model_name, **extra)
            trk = FiberTracking(Input=model, Seeds=seedsrc, Mask=mask, SeedType="Seeds input", StepSize=STEP,
                                MaxAngle=ANGLE, MinLength=MINLEN, MaxLength=MAXLEN)
            rows.append((tag, label, score(fibers_of(trk), dims, h, origin, bundle, args.seeds)))
            Delete(trk)
            Delete(model)
        if not args.ours_only:  # the peers: MRtrix (dwi2fod csd + tckgen SD_STREAM) and DIPY
            scheme = ["dw_scheme: %.9g,%.9g,%.9g,%g" % (g[0], g[1], g[2], b) for g, b in zip(bvecs, bvals)]
            write_mif(P("dwi.mif"), dwi, dwi.shape[1], dims, h, origin, scheme)
            write_mif(P("wm.mif"), wm, 1, dims, h, origin)
            q = lambda c: subprocess.run(c + " -quiet -force -nthreads 2", shell=True, check=True,  # noqa: E731
                                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                         env=dict(os.environ, MRTRIX_RNG_SEED="1"))
            q("dwi2response fa %s %s -mask %s" % (P("dwi.mif"), P("resp.txt"), P("wm.mif")))
            q("dwi2fod csd %s %s %s -mask %s" % (P("dwi.mif"), P("resp.txt"), P("fod.mif"), P("wm.mif")))
            q("tckgen %s %s -algorithm SD_STREAM -seed_sphere %g,%g,%g,%g -seeds %d -select 0 -step %g -angle %g "
              "-minlength %g -maxlength %g -cutoff 0.1 -mask %s" % (P("fod.mif"), P("sd.tck"), *CENTER, args.radius,
                                                                   args.seeds, STEP, ANGLE, MINLEN, MAXLEN, P("wm.mif")))
            rows.append((tag, "MRtrix SD_STREAM", score(read_tck(P("sd.tck")), dims, h, origin, bundle, args.seeds)))

            np.savez(P("dipy_in.npz"), dims=np.array(dims), h=h, origin=origin, dwi=dwi, wm=wm, bvals=bvals, bvecs=bvecs,
                     seeds=seeds, angle=ANGLE, step=STEP, maxlen=MAXLEN)
            subprocess.run(["/usr/bin/python3", "-c", DIPY_CHILD, work], check=True,
                           env=dict(os.environ, OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1"))
            z = np.load(P("dipy_out.npz"))
            rows.append((tag, "DIPY deterministic", score(from_offsets(z["pts"], z["off"]), dims, h, origin, bundle,
                                                           args.seeds)))
        for r in rows[first:]:
            print("%-18s %-18s %s" % (r[0], r[1], r[2]), flush=True)
        Delete(mask)
        Delete(seedsrc)
        if ph is not geo:
            Delete(ph)
        Delete(geo)

print("\n| phantom | tool | fibers (per seed) | traverse & stay | jump | points in dilated mask | mean angle to truth |")
print("|---|---|---|---|---|---|---|")
for tag, tool, m in rows:
    print("| %s | %s | %d (%.2f) | %.1f%% | %.1f%% | %.1f%% | %.2f° |" % (
        tag, tool, m["n"], m["perseed"], 100 * m["trav"], 100 * m["jump"], 100 * m["inn"], m["angle"]))

if args.check:
    bad = []
    for tag in dict.fromkeys(r[0] for r in rows):
        m = {tool: sc for t, tool, sc in rows if t == tag}
        o, sd = m["ours CSD"], m["MRtrix SD_STREAM"]
        if o["trav"] < sd["trav"] - 0.01 or o["jump"] > 0.01 or o["inn"] < 0.99:
            bad.append("%s: ours CSD %s, SD_STREAM %s" % (tag, o, sd))
    print("\n".join(bad) if bad else "all checks passed", flush=True)
    sys.exit(1 if bad else 0)
