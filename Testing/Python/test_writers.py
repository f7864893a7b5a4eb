"""pvpython: the .tck and .trk writers produce files nibabel and MRtrix3 read back unchanged.

A .trk is written by nibabel (oblique vox_to_ras, voxel sizes 2/2.5/3, per-point scalars of 1 and 3
components, per-streamline properties of 1 and 2 components), read with the Tractogram Reader and
saved with SaveData to .tck and .trk. Each output is reloaded with nibabel (coordinates, scalars,
properties, header reference), counted by tckinfo and converted by tckconvert to ASCII VTK.
Also: a .tck (no reference) saved as .trk, a hand-built .trx saved as .trk (reference from the
TRX header), and the writer factory offering tck/trk for polylines only.
"""
import json
import os
import re
import shutil
import subprocess
import zipfile

import numpy as np
import nibabel as nib
from nibabel.orientations import aff2axcodes
from nibabel.streamlines import Field

import betest
from paraview import servermanager
from paraview.simple import *
from vtkmodules.util.numpy_support import vtk_to_numpy

betest.load_plugin(globals())

OUT = os.path.join(betest.OUTPUT, "writers")
shutil.rmtree(OUT, ignore_errors=True)
os.makedirs(OUT)
rng = np.random.default_rng(77)
TOL = 1e-4


def run(cmd):
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if r.returncode != 0:
        betest.fail("%s failed: %s" % (" ".join(cmd), r.stderr.strip()))
    return r.stdout


def rot(axis, deg):
    c, s = np.cos(np.radians(deg)), np.sin(np.radians(deg))
    m = np.eye(3)
    a, b = [(1, 2), (0, 2), (0, 1)][axis]
    m[a, a], m[a, b], m[b, a], m[b, b] = c, -s, s, c
    return m


def polylines(pd):
    if pd is None or pd.GetNumberOfPoints() == 0:
        return []
    pts = vtk_to_numpy(pd.GetPoints().GetData()).astype(float)
    off = vtk_to_numpy(pd.GetLines().GetOffsetsArray())
    conn = vtk_to_numpy(pd.GetLines().GetConnectivityArray())
    return [pts[conn[off[s]:off[s + 1]]] for s in range(len(off) - 1)]


def compare_lines(tag, got, want, tol=TOL):
    got, want = list(got), list(want)
    if not betest.check(len(got) == len(want), "%s: %d streamlines, expected %d" % (tag, len(got), len(want))):
        return False
    if not betest.check([len(g) for g in got] == [len(w) for w in want], "%s: streamline lengths %s, expected %s"
                        % (tag, [len(g) for g in got], [len(w) for w in want])):
        return False
    err = max(np.abs(np.asarray(g, float) - np.asarray(w, float)).max() for g, w in zip(got, want))
    print("%s: %d streamlines, %d points, max coordinate diff %.2g mm"
          % (tag, len(got), sum(len(g) for g in got), err), flush=True)
    return betest.check(err <= tol, "%s: coordinates differ by %.3g mm" % (tag, err))


def parse_vtk_ascii(path):
    toks = open(path).read().split()
    i = toks.index("POINTS")
    npts = int(toks[i + 1])
    pts = np.array(toks[i + 3:i + 3 + 3 * npts], float).reshape(npts, 3)
    j = toks.index("LINES")
    k, out = j + 3, []
    for _ in range(int(toks[j + 1])):
        n = int(toks[k])
        out.append(pts[np.array(toks[k + 1:k + 1 + n], int)])
        k += n + 1
    return out


def tckinfo_count(path):
    txt = run(["tckinfo", "-quiet", "-count", path])
    m = re.search(r"actual count in file:\s*(\d+)", txt)
    h = re.search(r"^\s*count:\s*(\d+)", txt, re.M)
    return (int(m.group(1)) if m else None), (int(h.group(1)) if h else None)


def save(path, src):
    if os.path.exists(path):
        os.remove(path)
    SaveData(path, proxy=src)
    return betest.check(os.path.isfile(path) and os.path.getsize(path) > 0, "SaveData wrote no %s" % path)


def check_tck_output(tag, path, want):
    """A .tck we wrote, read by nibabel, tckinfo and tckconvert."""
    compare_lines(tag + " reloaded by nibabel", nib.streamlines.load(path).streamlines, want)
    actual, header = tckinfo_count(path)
    print("%s: tckinfo count %s (header), %s (actual)" % (tag, header, actual), flush=True)
    betest.check(actual == len(want) and header == len(want),
                 "%s: tckinfo counts header %s / actual %s, expected %d" % (tag, header, actual, len(want)))
    vtk = path[:-4] + "_mrtrix.vtk"
    run(["tckconvert", "-quiet", "-force", path, vtk])
    try:
        # tckconvert prints 6 significant digits: coordinates here stay below 100 mm.
        compare_lines(tag + " via MRtrix tckconvert .vtk", parse_vtk_ascii(vtk), want)
    except Exception as e:
        betest.fail("%s: cannot parse %s: %s" % (tag, vtk, e))


# ---------------------------------------------------------------- fixture: nibabel .trk
A = np.eye(4)
A[:3, :3] = rot(2, 30) @ rot(1, -20) @ np.diag([2.0, 2.5, 3.0])
A[:3, 3] = (-12.0, 8.5, 3.25)
dims = (20, 18, 16)
vs = np.array([2.0, 2.5, 3.0])
lines = []
for n in (5, 2, 9, 17, 3, 11):
    start = A[:3, 3] + rng.uniform(5, 20, 3)
    lines.append((start + np.cumsum(rng.normal(scale=1.2, size=(n, 3)), axis=0)).astype(np.float32))
fa = [rng.uniform(0, 1, (len(l), 1)).astype(np.float32) for l in lines]
rgb = [rng.uniform(0, 255, (len(l), 3)).astype(np.float32) for l in lines]
length = np.array([[np.linalg.norm(np.diff(l, axis=0), axis=1).sum()] for l in lines], np.float32)
weight = rng.uniform(0.1, 2.0, (len(lines), 1)).astype(np.float32)
xy = rng.uniform(-5, 5, (len(lines), 2)).astype(np.float32)
src_trk = os.path.join(OUT, "nibabel.trk")
t = nib.streamlines.Tractogram(lines, data_per_point={"fa": fa, "rgb": rgb},
                               data_per_streamline={"len": length, "weight": weight, "xy": xy},
                               affine_to_rasmm=np.eye(4))
nib.streamlines.TrkFile(t, header={Field.VOXEL_TO_RASMM: A.astype(np.float32), Field.VOXEL_SIZES: vs.astype(np.float32),
                                   Field.DIMENSIONS: np.array(dims, np.int16),
                                   Field.VOXEL_ORDER: "".join(aff2axcodes(A))}).save(src_trk)
ref = nib.streamlines.load(src_trk)
want = list(ref.streamlines)
ref_v2r = np.array(ref.header[Field.VOXEL_TO_RASMM], float)

reader = TractogramReader(FileNames=[src_trk])
pd_in = betest.fetch(reader)
compare_lines("input trk read by the plugin", polylines(pd_in), want)

# ---------------------------------------------------------------- writer factory
wf = servermanager.vtkSMProxyManager.GetProxyManager().GetWriterFactory()
types = wf.GetSupportedFileTypes(reader.SMProxy)
print("writer factory for polylines:", types, flush=True)
betest.check(re.search(r"\*\.tck\b", types) is not None, "writer factory does not offer .tck for polylines: %s" % types)
betest.check(re.search(r"\*\.trk\b", types) is not None, "writer factory does not offer .trk for polylines: %s" % types)
wave = Wavelet()
img_types = wf.GetSupportedFileTypes(wave.SMProxy)
betest.check(".tck" not in img_types and ".trk" not in img_types,
             "tck/trk writers offered for image data: %s" % img_types)
Delete(wave)

# ---------------------------------------------------------------- .trk -> .tck
out_tck = os.path.join(OUT, "out.tck")
if save(out_tck, reader):
    check_tck_output("trk->tck", out_tck, want)

# ---------------------------------------------------------------- .trk -> .trk
out_trk = os.path.join(OUT, "out.trk")
if save(out_trk, reader):
    back = nib.streamlines.load(out_trk)
    compare_lines("trk->trk reloaded by nibabel", back.streamlines, want)
    h = back.header
    e = np.abs(np.array(h[Field.VOXEL_TO_RASMM], float) - ref_v2r).max()
    print("trk->trk: vox_to_ras diff %.2g, dims %s, voxel sizes %s, voxel order %s"
          % (e, list(h[Field.DIMENSIONS]), list(h[Field.VOXEL_SIZES]), h[Field.VOXEL_ORDER]), flush=True)
    betest.check(e <= 1e-5, "trk->trk: vox_to_ras\n%s\n!= input\n%s" % (h[Field.VOXEL_TO_RASMM], ref_v2r))
    betest.check(list(h[Field.DIMENSIONS]) == list(dims), "trk->trk: dimensions %s != %s" % (h[Field.DIMENSIONS], dims))
    betest.check(np.allclose(h[Field.VOXEL_SIZES], vs), "trk->trk: voxel sizes %s != %s" % (h[Field.VOXEL_SIZES], vs))
    vo = h[Field.VOXEL_ORDER]
    vo = vo.decode() if isinstance(vo, bytes) else str(vo)
    betest.check(vo == "".join(aff2axcodes(h[Field.VOXEL_TO_RASMM])),
                 "trk->trk: voxel order %r is not the orientation of vox_to_ras (%s)" % (vo, "".join(aff2axcodes(ref_v2r))))
    dpp, dps = back.tractogram.data_per_point, back.tractogram.data_per_streamline
    print("trk->trk: scalars %s, properties %s" % (sorted(dpp.keys()), sorted(dps.keys())), flush=True)
    if betest.check("fa" in dpp, "trk->trk: scalar 'fa' lost (have %s)" % sorted(dpp.keys())):
        betest.check(np.allclose(np.concatenate(list(dpp["fa"])), np.concatenate(fa), atol=1e-6), "trk->trk: 'fa' values changed")
    for name, w in (("len", length), ("weight", weight)):
        if betest.check(name in dps, "trk->trk: property %r lost (have %s)" % (name, sorted(dps.keys()))):
            betest.check(np.allclose(np.asarray(dps[name]).reshape(-1, 1), w, atol=1e-6),
                         "trk->trk: property %r %s != %s" % (name, np.asarray(dps[name]).ravel(), w.ravel()))
    # Documented: only one-component arrays are stored; the others must not corrupt the file.
    for name in ("rgb", "xy"):
        if name in dpp or name in dps:
            w = np.concatenate(rgb) if name == "rgb" else xy
            g = np.concatenate(list(dpp[name])) if name in dpp else np.asarray(dps[name])
            betest.check(g.shape == w.shape and np.allclose(g, w, atol=1e-5), "trk->trk: %r stored but wrong" % name)
    # Our reader reads our file back the same.
    pd_back = betest.fetch(TractogramReader(FileNames=[out_trk]))
    compare_lines("trk->trk reloaded by the plugin", polylines(pd_back), want)
    fb = pd_back.GetFieldData().GetArray("VoxelToRAS")
    betest.check(fb is not None and np.abs(vtk_to_numpy(fb).reshape(4, 4) - ref_v2r).max() <= 1e-5,
                 "trk->trk: plugin's VoxelToRAS changed")

# ---------------------------------------------------------------- .tck (no reference) -> .trk
src_tck = os.path.join(OUT, "nibabel.tck")
neg = [l - np.float32(40.0) for l in lines]  # negative coordinates: the default reference must cover them
nib.streamlines.TckFile(nib.streamlines.Tractogram(neg, affine_to_rasmm=np.eye(4))).save(src_tck)
r_tck = TractogramReader(FileNames=[src_tck])
out2 = os.path.join(OUT, "from_tck.trk")
if save(out2, r_tck):
    back = nib.streamlines.load(out2)
    compare_lines("tck->trk (default reference) reloaded by nibabel", back.streamlines, neg)
    h = back.header
    print("tck->trk: vox_to_ras diag %s, dims %s, voxel sizes %s"
          % (np.diag(h[Field.VOXEL_TO_RASMM]).tolist(), list(h[Field.DIMENSIONS]), list(h[Field.VOXEL_SIZES])), flush=True)
    betest.check(np.allclose(h[Field.VOXEL_SIZES], 1.0), "tck->trk: default voxel size %s, documented 1 mm" % h[Field.VOXEL_SIZES])
    betest.check(np.allclose(np.array(h[Field.VOXEL_TO_RASMM])[:3, :3], np.eye(3)),
                 "tck->trk: default vox_to_ras is not an identity 1 mm frame:\n%s" % h[Field.VOXEL_TO_RASMM])
    # The reference covers the data: every point lies inside the declared volume.
    allp = np.concatenate(neg)
    vox = (allp - np.array(h[Field.VOXEL_TO_RASMM])[:3, 3])
    inside = np.all((vox >= -0.5) & (vox <= np.array(h[Field.DIMENSIONS]) - 0.5), axis=1)
    betest.check(inside.all(), "tck->trk: %d points outside the default reference volume" % (~inside).sum())
out3 = os.path.join(OUT, "from_tck.tck")
if save(out3, r_tck):
    check_tck_output("tck->tck", out3, neg)

# ---------------------------------------------------------------- .trx -> .trk keeps the TRX reference
trx = os.path.join(OUT, "hand.trx")
A_trx = np.eye(4)
A_trx[:3, :3] = rot(0, 15) @ np.diag([1.25, 1.25, 2.0])
A_trx[:3, 3] = (5.0, -7.0, 11.0)
pos = np.concatenate(lines).astype("<f4")
offs = np.cumsum([0] + [len(l) for l in lines[:-1]]).astype("<u8")
with zipfile.ZipFile(trx, "w", zipfile.ZIP_STORED) as z:
    z.writestr("header.json", json.dumps({"VOXEL_TO_RASMM": A_trx.tolist(), "DIMENSIONS": [30, 31, 32],
                                          "NB_VERTICES": int(len(pos)), "NB_STREAMLINES": len(lines)}))
    z.writestr("positions.3.float32", pos.tobytes())
    z.writestr("offsets.uint64", offs.tobytes())
    z.writestr("dpv/fa.float32", np.concatenate(fa).astype("<f4").tobytes())
    z.writestr("dps/len.float32", length.astype("<f4").tobytes())
r_trx = TractogramReader(FileNames=[trx])
out4 = os.path.join(OUT, "from_trx.trk")
if save(out4, r_trx):
    back = nib.streamlines.load(out4)
    compare_lines("trx->trk reloaded by nibabel", back.streamlines, lines)
    h = back.header
    betest.check(np.abs(np.array(h[Field.VOXEL_TO_RASMM], float) - A_trx).max() <= 1e-5,
                 "trx->trk: vox_to_ras\n%s\n!= TRX VOXEL_TO_RASMM\n%s" % (h[Field.VOXEL_TO_RASMM], A_trx))
    betest.check(list(h[Field.DIMENSIONS]) == [30, 31, 32], "trx->trk: dimensions %s" % h[Field.DIMENSIONS])
    betest.check(np.allclose(h[Field.VOXEL_SIZES], [1.25, 1.25, 2.0]), "trx->trk: voxel sizes %s" % h[Field.VOXEL_SIZES])
    dpp, dps = back.tractogram.data_per_point, back.tractogram.data_per_streamline
    betest.check("fa" in dpp and np.allclose(np.concatenate(list(dpp["fa"])), np.concatenate(fa), atol=1e-6),
                 "trx->trk: dpv 'fa' not stored as scalar (have %s)" % sorted(dpp.keys()))
    betest.check("len" in dps and np.allclose(np.asarray(dps["len"]).reshape(-1, 1), length, atol=1e-6),
                 "trx->trk: dps 'len' not stored as property (have %s)" % sorted(dps.keys()))
    print("trx->trk: vox_to_ras, dims, voxel sizes, fa, len checked", flush=True)

# ---------------------------------------------------------------- unwritable destination
from vtkmodules.vtkCommonCore import vtkCommand, vtkOutputWindow, VTK_STRING
from vtkmodules.util.misc import calldata_type
errors = []


@calldata_type(VTK_STRING)
def _on_error(obj, event, text):
    errors.append(text)


tag = vtkOutputWindow.GetInstance().AddObserver(vtkCommand.ErrorEvent, _on_error)
for ext in ("tck", "trk"):
    del errors[:]
    bad = "/nonexistent-dir-%d/out.%s" % (os.getpid(), ext)
    SaveData(bad, proxy=reader)
    hit = [e for e in errors if bad in e]
    print("unwritable %s: %s" % (ext, hit[0].strip().splitlines()[-1] if hit else errors), flush=True)
    betest.check(bool(hit) and not os.path.exists(bad), "writing %s: no error naming the file (%r)" % (bad, errors))
vtkOutputWindow.GetInstance().RemoveObserver(tag)

betest.finish()
