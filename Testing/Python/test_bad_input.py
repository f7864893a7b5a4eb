"""pvpython: bad input fails cleanly in every reader.

For each reader (Tractogram Reader on .tck/.trk/.trx, DWI Reader, SH Image Reader) and each bad
case (truncated files, wrong magic, header fields that lie, gradient tables of the wrong size,
NaN/Inf coordinates, zero-length and one-point streamlines, a missing file, a directory) the
output is empty -- or, for NaN/Inf, zero-length and one-point streamlines, exactly those
streamlines are dropped and the rest kept unchanged -- and an error or warning names the file
and the problem. The messages are caught with an observer on vtkOutputWindow (ParaView routes
Python's own output through it too, so a vtkFileOutputWindow would swallow the test's prints).
pvpython must survive every case: each case is printed before it runs, so a crash names it.
"""
import gzip
import json
import os
import re
import shutil
import struct
import zipfile

import numpy as np
import nibabel as nib
from nibabel.streamlines import Field

import betest
from paraview.simple import *
from vtkmodules.vtkCommonCore import vtkCommand, vtkOutputWindow, VTK_STRING
from vtkmodules.util.misc import calldata_type
from vtkmodules.util.numpy_support import vtk_to_numpy

betest.load_plugin(globals())

OUT = os.path.join(betest.OUTPUT, "bad_input")
shutil.rmtree(OUT, ignore_errors=True)
os.makedirs(OUT)
rng = np.random.default_rng(5)

messages = []


@calldata_type(VTK_STRING)
def _on_message(obj, event, text):
    messages.append((event, text))


_ow = vtkOutputWindow.GetInstance()
_ow.AddObserver(vtkCommand.ErrorEvent, _on_message)
_ow.AddObserver(vtkCommand.WarningEvent, _on_message)

READERS = {"tract": lambda f, **kw: TractogramReader(FileNames=[f], **kw),
           "dwi": lambda f, **kw: DWIReader(FileNames=[f], **kw),
           "sh": lambda f, **kw: SHImageReader(FileNames=[f], **kw)}
ncases = 0


def polylines(pd):
    if pd is None or pd.GetNumberOfPoints() == 0 or pd.GetLines() is None:
        return []
    pts = vtk_to_numpy(pd.GetPoints().GetData()).astype(float)
    off = vtk_to_numpy(pd.GetLines().GetOffsetsArray())
    conn = vtk_to_numpy(pd.GetLines().GetConnectivityArray())
    return [pts[conn[off[s]:off[s + 1]]] for s in range(len(off) - 1)]


# Known plugin bugs: case tag -> description. Such a case prints XFAIL instead of failing the
# test; once it passes it prints XPASS and fails, so that the entry gets removed.
KNOWN_BUGS = {
}
xfails, xpasses = [], []


def case(tag, reader, path, problem, keep=None, severity="ERROR", names=(), **props):
    """Runs one bad case. problem: regex the message must match (case-insensitive).
    keep: None -> the output must be empty; else the list of streamlines that must survive.
    names: other files a message may name instead of path (e.g. the bvals file)."""
    global ncases
    ncases += 1
    print("case %-48s" % tag, end=" ", flush=True)
    del messages[:]
    n_before = len(betest._failures)
    real_fail = betest.fail
    if tag in KNOWN_BUGS:  # collect quietly; reported as XFAIL below
        betest.fail = lambda m: betest._failures.append(m)
    src = READERS[reader](path, **props)
    out = betest.fetch(src)
    Delete(src)
    ours = [t for _, t in messages if "vtkExecutive" not in t]
    ok = True
    if out is None:
        ok = betest.check(False, "%s: no output object" % tag)
    elif keep is None:
        ok &= betest.check(out.GetNumberOfPoints() == 0 and out.GetNumberOfCells() == 0,
                           "%s: output not empty: %d points, %d cells" % (tag, out.GetNumberOfPoints(), out.GetNumberOfCells()))
    else:
        got = polylines(out)
        same = len(got) == len(keep) and all(g.shape == np.shape(k) and np.abs(g - k).max() <= 1e-4
                                             for g, k in zip(got, keep))
        err = max([np.abs(g - k).max() for g, k in zip(got, keep) if g.shape == np.shape(k) and len(g)] or [0.0])
        ok &= betest.check(same, "%s: kept streamlines %s, expected %s (max coordinate diff %.3g mm)"
                           % (tag, [len(g) for g in got], [len(k) for k in keep], err))
    names_file = [t for t in ours if any(p in t or os.path.basename(p) in t for p in (path,) + tuple(names))]
    ok &= betest.check(bool(names_file), "%s: no error/warning names %s; got %r" % (tag, path, ours))
    hits = [t for t in names_file if re.search(problem, t, re.I)]
    ok &= betest.check(bool(hits), "%s: no message names the problem /%s/; got %r" % (tag, problem, ours))
    if severity and hits:
        ok &= betest.check(any(t.lstrip().upper().startswith(severity) for t in hits),
                           "%s: expected an %s, got %r" % (tag, severity, hits))
    msg = hits[0].strip().splitlines()[-1] if hits else (ours[0].strip().splitlines()[-1] if ours else "(none)")
    status = "ok  " if ok else "FAIL"
    betest.fail = real_fail
    if tag in KNOWN_BUGS:
        if ok:
            status = "XPASS"
            xpasses.append(tag)
            betest.fail("%s: passes now; remove it from KNOWN_BUGS" % tag)
        else:
            status = "XFAIL"
            xfails.append(tag)
            status += " (%s)" % "; ".join(m.split(": ", 1)[-1][:70] for m in betest._failures[n_before:])
            del betest._failures[n_before:]
    print("%s | %s" % (status, msg[msg.find("): ") + 3:] if "): " in msg else msg), flush=True)
    return out


def write(path, data):
    with open(path, "wb") as f:
        f.write(data)
    return path


# =============================================================== streamlines used everywhere
good = [(rng.uniform(-20, 20, 3) + np.cumsum(rng.normal(size=(n, 3)), axis=0)).astype(np.float32)
        for n in (4, 6, 3, 8)]

# --------------------------------------------------------------- .tck (hand-made, MRtrix layout)
NAN3 = np.full(3, np.nan, np.float32)
INF3 = np.full(3, np.inf, np.float32)


def tck_bytes(streams, count=None, offset=None, magic=b"mrtrix tracks", datatype="Float32LE"):
    body = []
    for s in streams:
        body.append(np.asarray(s, np.float32).reshape(-1, 3))
        body.append(NAN3[None])
    body.append(INF3[None])
    data = np.concatenate(body).astype("<f4").tobytes()
    n = len(streams) if count is None else count
    head = magic + b"\ndatatype: %s\ncount: %d\nfile: . %s\nEND\n"
    off = 200
    hdr = head % (datatype.encode(), n, str(offset if offset is not None else off).encode())
    return hdr.ljust(off, b"\0") + data


tck_good = write(os.path.join(OUT, "good.tck"), tck_bytes(good))
betest.check(len(nib.streamlines.load(tck_good).streamlines) == len(good), "fixture good.tck not readable by nibabel")
raw = tck_bytes(good)
case("tck truncated mid-data", "tract", write(os.path.join(OUT, "trunc.tck"), raw[:len(raw) - 30]),
     r"truncat|end of (the )?file|past the end|EOF|incomplete|terminat")
case("tck header cut after a line (no END)", "tract", write(os.path.join(OUT, "trunc_hdr.tck"), raw[:43]),
     r"truncat|END|header|end of (the )?file")
case("tck header cut inside a line", "tract", write(os.path.join(OUT, "trunc_hdr2.tck"), raw[:25]),
     r"truncat|END|header|end of (the )?file")
case("tck wrong magic", "tract", write(os.path.join(OUT, "magic.tck"), tck_bytes(good, magic=b"mrtrix tricks")),
     r"magic|not an? (MRtrix )?(\.)?tck|mrtrix tracks|signature")
# A count that lies: nibabel and MRtrix (tckinfo: "actual count in file") both use the data, and
# so does the plugin -- all streamlines, plus a warning naming the count.
case("tck count says 50, file has 4", "tract", write(os.path.join(OUT, "count.tck"), tck_bytes(good, count=50)),
     r"count: 50|count.*50", keep=good, severity="WARNING")
case("tck data offset past EOF", "tract", write(os.path.join(OUT, "offset.tck"), tck_bytes(good, offset=100000)),
     r"offset|past the end|beyond|EOF|truncat")
case("tck unknown datatype", "tract", write(os.path.join(OUT, "dtype.tck"), tck_bytes(good, datatype="Int16LE")),
     r"datatype|Int16")
case("tck zero-length + one-point streamlines", "tract",
     write(os.path.join(OUT, "short.tck"), tck_bytes([good[0], np.zeros((0, 3)), good[1], good[2][:1], good[3]])),
     r"skipped|dropp|empty|fewer|one-point|1 point", keep=[good[0], good[1], good[3]], severity="WARNING")
case("tck missing file", "tract", os.path.join(OUT, "missing.tck"), r"not exist|no such|cannot open|not found|missing")
os.makedirs(os.path.join(OUT, "adir.tck"))
case("tck directory", "tract", os.path.join(OUT, "adir.tck"), r"directory|not a (regular )?file")

# --------------------------------------------------------------- .trk (nibabel header, hand-made tracks)
A = np.eye(4)
A[:3, :3] = np.diag([2.0, 2.0, 2.5])
A[:3, 3] = (-30.0, -30.0, -20.0)
trk_good = os.path.join(OUT, "good.trk")
fa = [rng.uniform(0, 1, (len(s), 1)).astype(np.float32) for s in good]
ln = np.arange(1, len(good) + 1, dtype=np.float32).reshape(-1, 1)
nib.streamlines.TrkFile(nib.streamlines.Tractogram(good, data_per_point={"fa": fa}, data_per_streamline={"ln": ln},
                                                   affine_to_rasmm=np.eye(4)),
                        header={Field.VOXEL_TO_RASMM: A.astype(np.float32), Field.VOXEL_SIZES: np.array([2, 2, 2.5], np.float32),
                                Field.DIMENSIONS: np.array([30, 30, 20], np.int16), Field.VOXEL_ORDER: "RAS"}).save(trk_good)
trk = open(trk_good, "rb").read()
trk_hdr = bytearray(trk[:1000])
betest.check(trk_hdr[:5] == b"TRACK" and struct.unpack("<i", trk_hdr[996:1000])[0] == 1000, "fixture good.trk header")


def trk_record(points_ras, scalar=0.5, prop=7.0):
    """One track in this file's voxmm frame (vox_to_ras A, half-voxel shift as nibabel/TrackVis)."""
    p = np.asarray(points_ras, float).reshape(-1, 3)
    vox = (p - A[:3, 3]) / np.diag(A)[:3]
    voxmm = (vox + 0.5) * np.diag(A)[:3]
    rec = struct.pack("<i", len(p))
    for q in voxmm:
        rec += struct.pack("<4f", q[0], q[1], q[2], scalar)
    return rec + struct.pack("<f", prop)


def trk_file(path, records, n_count=None, hdr_edit=None):
    h = bytearray(trk_hdr)
    struct.pack_into("<i", h, 988, len(records) if n_count is None else n_count)
    if hdr_edit:
        hdr_edit(h)
    return write(path, bytes(h) + b"".join(records))


recs = [trk_record(s) for s in good]
case("trk truncated mid-data", "tract", write(os.path.join(OUT, "trunc.trk"), trk[:len(trk) - 10]),
     r"truncat|end of (the )?file|past the end|EOF|n_count|count|incomplete|short")
case("trk truncated in header", "tract", write(os.path.join(OUT, "trunc_hdr.trk"), trk[:600]),
     r"truncat|header|1000|too (small|short)")
case("trk wrong magic", "tract", write(os.path.join(OUT, "magic.trk"), b"TRACL" + trk[5:]), r"magic|TRACK|id_string|signature|not a")
# n_count that lies: nibabel reads what n_count says as long as the data hold it, and all the data
# when n_count is too big; the plugin must keep what nibabel keeps, with a warning.
want_all = list(nib.streamlines.load(trk_good).streamlines)
f = trk_file(os.path.join(OUT, "ncount.trk"), recs, n_count=100)
betest.check(len(nib.streamlines.load(f).streamlines) == 4, "nibabel's view of ncount.trk changed")
case("trk n_count says 100, file has 4", "tract", f, r"n_count.*100", keep=want_all, severity="WARNING")
f = trk_file(os.path.join(OUT, "ncount2.trk"), recs, n_count=2)
betest.check(len(nib.streamlines.load(f).streamlines) == 2, "nibabel's view of ncount2.trk changed")
case("trk n_count says 2, file has 4", "tract", f, r"n_count.*(ignored|2)|ignored.*n_count", keep=want_all[:2],
     severity="WARNING")
case("trk hdr_size 999", "tract",
     trk_file(os.path.join(OUT, "hdrsize.trk"), recs, hdr_edit=lambda h: struct.pack_into("<i", h, 996, 999)),
     r"hdr_size|header size|999")
case("trk n_scalars 5000 (past EOF)", "tract",
     trk_file(os.path.join(OUT, "nscalars.trk"), recs, hdr_edit=lambda h: struct.pack_into("<h", h, 36, 5000)),
     r"n_scalars|scalars|5000|past the end|truncat|EOF|beyond")
case("trk n_points past EOF", "tract",
     trk_file(os.path.join(OUT, "npoints.trk"), recs[:2] + [struct.pack("<i", 10 ** 7) + recs[2][4:]] + recs[3:]),
     r"n_points|points|past the end|truncat|EOF|beyond|10000000")
case("trk negative n_points", "tract",
     trk_file(os.path.join(OUT, "negpoints.trk"), recs[:1] + [struct.pack("<i", -3) + recs[1][4:]] + recs[2:]),
     r"n_points|negative|-3|points")
bad_nan = good[1].copy()
bad_nan[2, 1] = np.nan
bad_inf = good[2].copy()
bad_inf[0, 2] = np.inf
clean = os.path.join(OUT, "clean.trk")
trk_file(clean, [recs[0], recs[3]])
want_clean = list(nib.streamlines.load(clean).streamlines)
case("trk NaN and Inf coordinates", "tract",
     trk_file(os.path.join(OUT, "naninf.trk"), [recs[0], trk_record(bad_nan), trk_record(bad_inf), recs[3]]),
     r"NaN|Inf|non-?finite", keep=want_clean, severity="WARNING")
case("trk zero-length + one-point streamlines", "tract",
     trk_file(os.path.join(OUT, "short.trk"), [recs[0], struct.pack("<i", 0) + struct.pack("<f", 1.0),
                                              trk_record(good[1][:1]), recs[3]]),
     r"skipped|dropp|empty|fewer|one-point|1 point", keep=want_clean, severity="WARNING")
case("trk one-point kept with MinimumNumberOfPoints=1", "tract",
     trk_file(os.path.join(OUT, "short1.trk"), [recs[0], struct.pack("<i", 0) + struct.pack("<f", 1.0),
                                               trk_record(good[1][:1]), recs[3]]),
     r"skipped|dropp|empty|zero", severity="WARNING", MinimumNumberOfPoints=1,
     keep=[want_clean[0], good[1][:1].astype(float), want_clean[1]])
case("trk missing file", "tract", os.path.join(OUT, "missing.trk"), r"not exist|no such|cannot open|not found|missing")
os.makedirs(os.path.join(OUT, "adir.trk"))
case("trk directory", "tract", os.path.join(OUT, "adir.trk"), r"directory|not a (regular )?file")


# --------------------------------------------------------------- .trx (zip per the TRX spec)
def trx_file(path, streams=good, header=None, offsets=None, drop=(), positions=None, extra=None):
    pos = np.concatenate([np.asarray(s, np.float32).reshape(-1, 3) for s in streams]).astype("<f4") \
        if positions is None else positions
    off = np.cumsum([0] + [len(s) for s in streams[:-1]]).astype("<u8") if offsets is None else np.asarray(offsets, "<u8")
    head = {"VOXEL_TO_RASMM": A.tolist(), "DIMENSIONS": [30, 30, 20],
            "NB_VERTICES": int(sum(len(s) for s in streams)), "NB_STREAMLINES": len(streams)}
    head.update(header or {})
    with zipfile.ZipFile(path, "w", zipfile.ZIP_STORED) as z:
        for name, data in (("header.json", json.dumps(head).encode()), ("positions.3.float32", pos.tobytes()),
                           ("offsets.uint64", off.tobytes())):
            if name not in drop:
                z.writestr(name, data)
        for name, data in extra or ():
            z.writestr(name, data)
    return path


trx_good = trx_file(os.path.join(OUT, "good.trx"))
traw = open(trx_good, "rb").read()
case("trx truncated (zip cut in half)", "tract", write(os.path.join(OUT, "trunc.trx"), traw[:len(traw) // 2]),
     r"truncat|zip|central directory|end of (the )?file|corrupt|EOF")
case("trx wrong magic (not a zip)", "tract", write(os.path.join(OUT, "magic.trx"), b"NOTAZIP!" + traw[8:]),
     r"zip|magic|not a|signature|central directory|corrupt")
case("trx NB_VERTICES says more than positions", "tract",
     trx_file(os.path.join(OUT, "nbv.trx"), header={"NB_VERTICES": 5000}),
     r"NB_VERTICES|positions|5000|size|bytes")
case("trx NB_STREAMLINES says more than offsets", "tract",
     trx_file(os.path.join(OUT, "nbs.trx"), header={"NB_STREAMLINES": 40}),
     r"NB_STREAMLINES|offsets|40|size|bytes")
case("trx offsets past the end of positions", "tract",
     trx_file(os.path.join(OUT, "offs.trx"), offsets=[0, 4, 10, 99999]),
     r"offset|99999|past|beyond|NB_VERTICES|out of range|range")
case("trx offsets decreasing", "tract",
     trx_file(os.path.join(OUT, "offsdec.trx"), offsets=[0, 10, 4, 13]),
     r"offset|monoton|decreas|increas|order")
case("trx positions missing", "tract",
     trx_file(os.path.join(OUT, "nopos.trx"), drop=("positions.3.float32",)), r"positions")
case("trx header.json not JSON", "tract",
     trx_file(os.path.join(OUT, "badjson.trx"), drop=("header.json",), extra=(("header.json", b"{not json"),)),
     r"json|header")
case("trx dpv with the wrong count", "tract",
     trx_file(os.path.join(OUT, "dpv.trx"), extra=(("dpv/fa.float32", np.zeros(7, "<f4").tobytes()),)),
     r"fa|dpv|count|size|bytes|vertices")
t_nan = [good[0], bad_nan, bad_inf, good[3]]
case("trx NaN and Inf coordinates", "tract", trx_file(os.path.join(OUT, "naninf.trx"), streams=t_nan),
     r"NaN|Inf|non-?finite", keep=[good[0], good[3]], severity="WARNING")
t_short = [good[0], np.zeros((0, 3), np.float32), good[1][:1], good[3]]
case("trx zero-length + one-point streamlines", "tract", trx_file(os.path.join(OUT, "short.trx"), streams=t_short),
     r"skipped|dropp|empty|fewer|one-point|1 point", keep=[good[0], good[3]], severity="WARNING")
case("trx missing file", "tract", os.path.join(OUT, "missing.trx"), r"not exist|no such|cannot open|not found|missing")

# --------------------------------------------------------------- NIfTI: DWI and SH readers
dwi = os.path.join(OUT, "dwi.nii.gz")
vol = rng.uniform(0, 100, (5, 4, 3, 6)).astype(np.float32)
nib.save(nib.Nifti1Image(vol, np.diag([2, 2, 2, 1.0])), dwi)
for stem in ("dwi",):
    with open(os.path.join(OUT, stem + ".bval"), "w") as f:
        f.write("0 1000 1000 1000 1000 1000\n")
    d = rng.normal(size=(3, 6))
    d /= np.linalg.norm(d, axis=0)
    d[:, 0] = 0
    with open(os.path.join(OUT, stem + ".bvec"), "w") as f:
        f.write("\n".join(" ".join("%.6f" % x for x in row) for row in d) + "\n")
# sanity: the good file reads
src = DWIReader(FileNames=[dwi])
im = betest.fetch(src)
betest.check(im.GetNumberOfPoints() == 60, "good dwi.nii.gz does not read (%d points)" % im.GetNumberOfPoints())
Delete(src)


def nifti_variant(name, data, bval=None, bvec=None):
    p = write(os.path.join(OUT, name), data)
    stem = p[:-7] if p.endswith(".nii.gz") else p[:-4]
    if bval is not False:
        shutil.copy(os.path.join(OUT, "dwi.bval") if bval is None else bval, stem + ".bval")
        shutil.copy(os.path.join(OUT, "dwi.bvec") if bvec is None else bvec, stem + ".bvec")
    return p


gz = open(dwi, "rb").read()
plain = gzip.decompress(gz)
for rd in ("dwi", "sh"):
    R = rd.upper()
    case("%s .nii.gz truncated (gzip cut)" % R, rd, nifti_variant("%s_trunc.nii.gz" % rd, gz[:len(gz) * 2 // 3]),
         r"truncat|could not read|gzip|compress|end of (the )?file|short|EOF|premature")
    case("%s .nii.gz data shorter than dims" % R, rd,
         nifti_variant("%s_shortdata.nii.gz" % rd, gzip.compress(plain[:len(plain) - 400])),
         r"truncat|could not read|end of (the )?file|short|EOF|premature|voxel data")
    bad = bytearray(plain)
    bad[344:348] = b"xyz\0"
    case("%s wrong magic" % R, rd, nifti_variant("%s_magic.nii" % rd, bytes(bad)), r"magic|not a NIfTI|bad header|header")
    bad = bytearray(plain)
    struct.pack_into("<i", bad, 0, 300)
    case("%s sizeof_hdr 300" % R, rd, nifti_variant("%s_hdrsize.nii" % rd, bytes(bad)),
         r"sizeof_hdr|header size|hdr_size|not a NIfTI|bad header|header")
    bad = bytearray(plain)
    struct.pack_into("<h", bad, 42, 400)  # dim[1] = 400 instead of 5
    case("%s dims bigger than the file (.nii)" % R, rd, nifti_variant("%s_dims.nii" % rd, bytes(bad)),
         r"promises|truncat|bytes|dims|dimension|too (small|short)")
    case("%s dims bigger than the file (.nii.gz)" % R, rd, nifti_variant("%s_dims.nii.gz" % rd, gzip.compress(bytes(bad))),
         r"promises|truncat|bytes|could not read|dims|dimension|short|voxel data")
    case("%s missing file" % R, rd, os.path.join(OUT, "%s_missing.nii.gz" % rd), r"not exist|no such|cannot open|not found|missing")
    os.makedirs(os.path.join(OUT, "%s_dir.nii" % rd))
    case("%s directory" % R, rd, os.path.join(OUT, "%s_dir.nii" % rd), r"directory|not a (regular )?file")

# Gradient tables that do not fit the image (DWI only).
with open(os.path.join(OUT, "b5.bval"), "w") as f:
    f.write("0 1000 1000 1000 1000\n")
with open(os.path.join(OUT, "b5.bvec"), "w") as f:
    f.write("0 1 0 0 0.6\n0 0 1 0 0.8\n0 0 0 1 0\n")
case("DWI bvals/bvecs: 5 entries, 6 volumes", "dwi",
     nifti_variant("dwi_b5.nii.gz", gz, bval=os.path.join(OUT, "b5.bval"), bvec=os.path.join(OUT, "b5.bvec")),
     r"5 gradient|volumes|count|entries|6", names=(os.path.join(OUT, "dwi_b5.bval"),))
case("DWI bvals 6 entries, bvecs 5", "dwi",
     nifti_variant("dwi_bvec5.nii.gz", gz, bvec=os.path.join(OUT, "b5.bvec")),
     r"bvec|count|entries|mismatch|differ|5|6", names=(os.path.join(OUT, "dwi_bvec5.bvec"), os.path.join(OUT, "dwi_bvec5.bval")))
with open(os.path.join(OUT, "nan.bvec"), "w") as f:
    f.write("0 1 0 0 0.6 nan\n0 0 1 0 0.8 0\n0 0 0 1 0 1\n")
case("DWI bvecs with NaN", "dwi", nifti_variant("dwi_nanvec.nii.gz", gz, bvec=os.path.join(OUT, "nan.bvec")),
     r"NaN|Inf|non-?finite|number|parse", names=(os.path.join(OUT, "dwi_nanvec.bvec"),))
case("DWI no gradient files", "dwi", nifti_variant("dwi_nograd.nii.gz", gz, bval=False),
     r"gradient|bval|bvec")
# SH: 6 volumes is lmax 2; 7 is no valid SH count.
case("SH 7 volumes (no valid lmax)", "sh",
     nifti_variant("sh7.nii.gz", gzip.compress(nib.Nifti1Image(np.zeros((3, 3, 3, 7), np.float32), np.eye(4)).to_bytes()), bval=False),
     r"lmax|coefficient|7|volumes|SH|spherical")

print("%d bad-input cases run; %d known plugin bug(s) (XFAIL): %s" % (ncases, len(xfails), xfails), flush=True)
for t in xfails:
    print("  XFAIL %s: %s" % (t, KNOWN_BUGS[t]), flush=True)
betest.finish()
