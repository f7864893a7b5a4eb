"""pvpython: the plugin's readers agree with nibabel and MRtrix3 on files those tools write.

Fixtures are made here, seeded, in BE_OUTPUT_DIR/io_nibabel:
 (a) 4D int16 .nii.gz, scl_slope 2 / scl_inter 1, oblique sform (qform differs in translation:
     the sform must win), 7 volumes, STEM.bval/STEM.bvec;
 (b) .nii with only a qform of negative determinant (qfac = -1), gradients named bvals/bvecs;
 (c) .nii with neither sform nor qform (nibabel's base affine), STEM.bvals/STEM.bvecs;
 (sh) 6-volume oblique .nii.gz read by the SH Image Reader (geometry and lmax);
 (d) .trk by nibabel: oblique vox_to_ras, voxel sizes != 1, scalars of 1 and 3 components,
     properties of 1 and 2 components; (d2) the same with a VOXEL_ORDER that is not the
     affine's own (nibabel re-orients);
 (e) .tck by nibabel; (f) .tck rewritten by MRtrix's tckconvert, and MRtrix's own coordinates
     (tckconvert -> ASCII VTK);
 (g) .trx built with zipfile + numpy per the TRX spec (offsets with and without the sentinel).
Voxel values encode their index (i + 8j + 64k + 400v) so each VTK point can be matched with the
voxel nibabel puts at the same place.
"""
import gzip
import json
import os
import shutil
import subprocess
import zipfile

import numpy as np
import nibabel as nib
from nibabel.orientations import aff2axcodes

import betest
from paraview.simple import *
from vtkmodules.util.numpy_support import vtk_to_numpy

betest.load_plugin(globals())

OUT = os.path.join(betest.OUTPUT, "io_nibabel")
shutil.rmtree(OUT, ignore_errors=True)
os.makedirs(OUT)
rng = np.random.default_rng(20240611)
TOL = 1e-4


def rot(axis, deg):
    c, s = np.cos(np.radians(deg)), np.sin(np.radians(deg))
    m = np.eye(3)
    a, b = [(1, 2), (0, 2), (0, 1)][axis]
    m[a, a], m[a, b], m[b, a], m[b, b] = c, -s, s, c
    return m


def affine(r, zooms, t):
    a = np.eye(4)
    a[:3, :3] = r @ np.diag(zooms)
    a[:3, 3] = t
    return a


def encoded(shape, nvol):
    i, j, k = np.meshgrid(*[np.arange(n) for n in shape], indexing="ij")
    base = i + 8 * j + 64 * k
    return np.stack([base + 400 * v for v in range(nvol)], axis=-1)


def random_dirs(n):
    d = rng.normal(size=(n, 3))
    return d / np.linalg.norm(d, axis=1, keepdims=True)


def write_fsl(bvals_path, bvecs_path, bvals, dirs):
    with open(bvals_path, "w") as f:
        f.write(" ".join("%g" % b for b in bvals) + "\n")
    with open(bvecs_path, "w") as f:
        for row in np.asarray(dirs).T:
            f.write(" ".join("%.8f" % x for x in row) + "\n")


def run(cmd):
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if r.returncode != 0:
        betest.fail("%s failed: %s" % (" ".join(cmd), r.stderr.strip()))
    return r.stdout


def mrtrix_dwgrad(img, bvecs, bvals):
    mif = os.path.join(OUT, "tmp_grad.mif")
    run(["mrconvert", "-quiet", "-force", img, "-fslgrad", bvecs, bvals, mif])
    rows = [list(map(float, l.split())) for l in run(["mrinfo", "-quiet", mif, "-dwgrad"]).splitlines() if l.strip()]
    return np.array(rows)


def image_positions(img):
    """World position of every VTK point, from GetPoint and from origin + D*(spacing*ijk)."""
    n = img.GetNumberOfPoints()
    via_get = np.array([img.GetPoint(p) for p in range(n)])
    dims = img.GetDimensions()
    ext = img.GetExtent()
    ids = np.arange(n)
    ijk = np.stack([ids % dims[0] + ext[0], (ids // dims[0]) % dims[1] + ext[2],
                    ids // (dims[0] * dims[1]) + ext[4]], axis=1).astype(float)
    d = np.array([img.GetDirectionMatrix().GetElement(r, c) for r in range(3) for c in range(3)]).reshape(3, 3)
    manual = np.array(img.GetOrigin()) + (ijk * np.array(img.GetSpacing())) @ d.T
    return via_get, manual


def field(ds, name):
    a = ds.GetFieldData().GetArray(name)
    return None if a is None else vtk_to_numpy(a).copy()


def check_dwi(tag, path, bvals, bvecs_path, bvals_path, expect_codes, reader="DWIReader"):
    """Reads path with the plugin and compares it voxel by voxel with nibabel."""
    ni = nib.load(path)
    sf, qf = int(ni.header["sform_code"]), int(ni.header["qform_code"])
    betest.check(expect_codes is None or (sf, qf) == expect_codes, "%s: fixture sform/qform codes %s, wanted %s" % (tag, (sf, qf), expect_codes))
    A = ni.affine
    ref = ni.get_fdata()
    slope, inter = ni.dataobj.slope, ni.dataobj.inter
    if reader == "DWIReader":
        src = DWIReader(FileNames=[path])
        name = "DWI"
    else:
        src = SHImageReader(FileNames=[path], Basis="MRtrix")
        name = "SH"
    img = betest.fetch(src)
    n = int(np.prod(ni.shape[:3]))
    if not betest.check(img is not None and img.GetNumberOfPoints() == n,
                        "%s: %s gave %s points, nibabel shape %s" % (tag, reader, img and img.GetNumberOfPoints(), ni.shape)):
        Delete(src)
        return None
    arr = img.GetPointData().GetArray(name)
    if not betest.check(arr is not None, "%s: no point array %r" % (tag, name)):
        return None
    data = vtk_to_numpy(arr).reshape(n, -1).astype(float)
    nvol = ni.shape[3] if len(ni.shape) > 3 else 1
    betest.check(data.shape[1] == nvol, "%s: %d components, nibabel has %d volumes" % (tag, data.shape[1], nvol))
    betest.check(arr.GetDataType() == 10, "%s: %s is %s, expected float" % (tag, name, arr.GetDataTypeAsString()))

    raw0 = np.rint((data[:, 0] - inter) / slope).astype(int)
    ijk = np.stack([raw0 % 8, (raw0 // 8) % 8, raw0 // 64], axis=1)
    inside = np.all((ijk >= 0) & (ijk < np.array(ni.shape[:3])), axis=1)
    betest.check(inside.all(), "%s: %d VTK points decode to no voxel" % (tag, (~inside).sum()))
    ijk = ijk[inside]
    betest.check(len({tuple(x) for x in ijk}) == n, "%s: VTK points are not a permutation of the voxels" % tag)

    world_nib = (A[:3, :3] @ ijk.T).T + A[:3, 3]
    via_get, manual = image_positions(img)
    e1 = np.abs(via_get[inside] - world_nib).max()
    e2 = np.abs(manual[inside] - world_nib).max()
    print("%s: %d voxels, max |world - nibabel| GetPoint %.2g mm, origin+D*spacing*ijk %.2g mm"
          % (tag, n, e1, e2), flush=True)
    betest.check(e1 <= TOL, "%s: voxel world positions (GetPoint) differ from nibabel's affine by %.3g mm" % (tag, e1))
    betest.check(e2 <= TOL, "%s: voxel world positions (origin+D*s*ijk) differ from nibabel by %.3g mm" % (tag, e2))

    want = ref[ijk[:, 0], ijk[:, 1], ijk[:, 2]].reshape(len(ijk), -1)
    ev = np.abs(data[inside] - want).max()
    print("%s: values vs nibabel get_fdata (slope %g inter %g): max diff %.3g" % (tag, slope, inter, ev), flush=True)
    betest.check(ev <= 1e-3, "%s: values differ from nibabel's get_fdata by %.3g" % (tag, ev))

    v2r = field(img, "VoxelToRAS")
    if betest.check(v2r is not None and v2r.size == 16, "%s: VoxelToRAS field missing" % tag):
        ea = np.abs(v2r.reshape(4, 4) - A).max()
        print("%s: VoxelToRAS vs nibabel affine: %.2g" % (tag, ea), flush=True)
        betest.check(ea <= 1e-5, "%s: VoxelToRAS\n%s\n!= nibabel affine\n%s" % (tag, v2r.reshape(4, 4), A))

    if reader == "DWIReader":
        bv = field(img, "BValues")
        gd = field(img, "GradientDirections")
        if betest.check(bv is not None and gd is not None, "%s: BValues/GradientDirections missing" % tag):
            betest.check(np.allclose(bv, bvals, atol=1e-9), "%s: BValues %s != %s" % (tag, bv, bvals))
            gd = gd.reshape(-1, 3)
            mr = mrtrix_dwgrad(path, bvecs_path, bvals_path)
            if betest.check(mr.shape == (len(bvals), 4), "%s: MRtrix -dwgrad gave shape %s" % (tag, mr.shape)):
                eg = np.abs(gd - mr[:, :3]).max()
                print("%s: GradientDirections vs MRtrix mrinfo -dwgrad: max diff %.2g (det %.3f)"
                      % (tag, eg, np.linalg.det(A[:3, :3])), flush=True)
                betest.check(eg <= TOL, "%s: GradientDirections\n%s\n!= MRtrix world gradients\n%s"
                             % (tag, gd, mr[:, :3]))
                betest.check(np.allclose(mr[:, 3], bvals, atol=1e-3), "%s: MRtrix b-values %s" % (tag, mr[:, 3]))
    else:
        lm = field(img, "SHLmax")
        betest.check(lm is not None and int(lm.ravel()[0]) == 2, "%s: SHLmax %s, expected 2" % (tag, lm))
        print("%s: SHLmax %s" % (tag, None if lm is None else lm.ravel().tolist()), flush=True)
    Delete(src)
    return img


def voxel_world(img, ijk, inter=0.0, slope=1.0, name="DWI"):
    """World position the VTK image gives the voxel with file index ijk (found by its value)."""
    data = vtk_to_numpy(img.GetPointData().GetArray(name)).reshape(img.GetNumberOfPoints(), -1)[:, 0]
    code = ijk[0] + 8 * ijk[1] + 64 * ijk[2]
    p = np.nonzero(np.rint((data - inter) / slope).astype(int) == code)[0]
    return np.array(img.GetPoint(int(p[0]))) if len(p) == 1 else None


# ---------------------------------------------------------------- (a) sform, scaled int16
shape_a = (6, 5, 4)
A_a = affine(rot(2, 25) @ rot(0, 15), (2.0, 2.5, 3.0), (-10.5, 20.25, 7.75))
path_a = os.path.join(OUT, "dwi_sform.nii.gz")
raw = encoded(shape_a, 7).astype(np.int16)
hdr = nib.Nifti1Header()
hdr.set_data_shape(raw.shape)
hdr.set_data_dtype(np.int16)
hdr.set_zooms((2.0, 2.5, 3.0, 1.0))
qa = A_a.copy()
qa[:3, 3] += (5.0, -3.0, 2.0)  # a qform that disagrees: nibabel (and we) must use the sform
hdr.set_qform(qa, code=1)
hdr.set_sform(A_a, code=2)
hdr["scl_slope"] = 2.0
hdr["scl_inter"] = 1.0
hdr.set_data_offset(352)
# nibabel's image writer recomputes scl_slope/scl_inter for array data, so write nibabel's header
# (348 bytes + the 4-byte extension flag) and then the raw int16 voxels in Fortran order.
with gzip.open(path_a, "wb") as f:
    hdr.write_to(f)
    betest.check(f.tell() == 352, "fixture (a): header wrote %d bytes" % f.tell())
    f.write(raw.astype("<i2").tobytes(order="F"))
ni_a = nib.load(path_a)
betest.check(ni_a.dataobj.slope == 2 and ni_a.dataobj.inter == 1, "fixture (a) scaling %s %s" % (ni_a.dataobj.slope, ni_a.dataobj.inter))
betest.check(np.allclose(ni_a.get_fdata(), 2.0 * raw + 1.0), "fixture (a): nibabel does not read back 2*raw+1")
betest.check(np.allclose(ni_a.affine, A_a, atol=1e-5), "fixture (a): nibabel affine is not the sform")
bvals_a = np.array([0, 1000, 1000, 2000, 2000, 3000, 1000], float)
dirs_a = np.vstack([[0, 0, 0], random_dirs(6)])
write_fsl(os.path.join(OUT, "dwi_sform.bval"), os.path.join(OUT, "dwi_sform.bvec"), bvals_a, dirs_a)
# Decoys: folder-level bvals/bvecs (7 entries, other values) must lose to STEM.bval (a) and
# STEM.bvals (c).
write_fsl(os.path.join(OUT, "bvals"), os.path.join(OUT, "bvecs"), np.full(7, 4000.0), random_dirs(7))
img_dwi_a = check_dwi("(a) sform int16 scaled", path_a, bvals_a, os.path.join(OUT, "dwi_sform.bvec"),
                      os.path.join(OUT, "dwi_sform.bval"), (2, 1))

# ---------------------------------------------------------------- (b) qform only, qfac = -1
dir_b = os.path.join(OUT, "qform_neg")
os.makedirs(dir_b)
shape_b = (5, 6, 7)
A_b = affine(rot(1, 20) @ rot(2, -35), (1.5, 2.0, 2.5), (30.0, -12.0, 4.5)) @ np.diag([1, 1, -1, 1])
path_b = os.path.join(dir_b, "dwi.nii")
nb_b = nib.Nifti1Image(encoded(shape_b, 5).astype(np.float32), None)
nb_b.set_qform(A_b, code=1)
nb_b.set_sform(None, code=0)
nib.save(nb_b, path_b)
ni_b = nib.load(path_b)
betest.check(ni_b.header["pixdim"][0] == -1, "fixture (b): qfac %s, wanted -1" % ni_b.header["pixdim"][0])
betest.check(np.linalg.det(ni_b.affine[:3, :3]) < 0, "fixture (b): affine determinant not negative")
bvals_b = np.array([0, 700, 1400, 2100, 2800], float)
dirs_b = np.vstack([[0, 0, 0], random_dirs(4)])
write_fsl(os.path.join(dir_b, "bvals"), os.path.join(dir_b, "bvecs"), bvals_b, dirs_b)
img_dwi_b = check_dwi("(b) qform qfac=-1", path_b, bvals_b, os.path.join(dir_b, "bvecs"),
                      os.path.join(dir_b, "bvals"), (0, 1))

# ---------------------------------------------------------------- (c) no sform, no qform
shape_c = (4, 6, 5)
path_c = os.path.join(OUT, "dwi_noaffine.nii")
nb_c = nib.Nifti1Image(encoded(shape_c, 3).astype(np.uint16), None)
nb_c.header.set_zooms((1.25, 2.0, 3.5, 1.0))
nb_c.header.set_sform(None, code=0)
nb_c.header.set_qform(None, code=0)
nib.save(nb_c, path_c)
ni_c = nib.load(path_c)
bvals_c = np.array([0, 1000, 2000], float)
dirs_c = np.vstack([[0, 0, 0], random_dirs(2)])
write_fsl(os.path.join(OUT, "dwi_noaffine.bvals"), os.path.join(OUT, "dwi_noaffine.bvecs"), bvals_c, dirs_c)
check_dwi("(c) base affine", path_c, bvals_c, os.path.join(OUT, "dwi_noaffine.bvecs"),
          os.path.join(OUT, "dwi_noaffine.bvals"), (0, 0))
betest.check(np.allclose(ni_c.affine, ni_c.header.get_base_affine()), "fixture (c): nibabel affine is not the base affine")

# ---------------------------------------------------------------- (b2) sform and qform, det < 0
# The common FSL/scanner case: nibabel writes both; qfac = -1 makes VTK reverse the slices while
# the sform (which nibabel uses) must still place each voxel.
dir_b2 = os.path.join(OUT, "sform_neg")
os.makedirs(dir_b2)
A_b2 = affine(rot(0, 12) @ rot(1, -8), (2.2, 1.8, 2.6), (-40.0, 10.0, -5.0)) @ np.diag([-1, 1, 1, 1])
path_b2 = os.path.join(dir_b2, "dwi.nii.gz")
nib.save(nib.Nifti1Image(encoded((5, 4, 6), 4).astype(np.float32), A_b2), path_b2)
ni_b2 = nib.load(path_b2)
betest.check(ni_b2.header["pixdim"][0] == -1, "fixture (b2): qfac %s, wanted -1" % ni_b2.header["pixdim"][0])
bvals_b2 = np.array([0, 1000, 2000, 3000], float)
write_fsl(os.path.join(dir_b2, "bvals"), os.path.join(dir_b2, "bvecs"), bvals_b2, np.vstack([[0, 0, 0], random_dirs(3)]))
check_dwi("(b2) sform+qform det<0 qfac=-1", path_b2, bvals_b2, os.path.join(dir_b2, "bvecs"),
          os.path.join(dir_b2, "bvals"), None)

# ---------------------------------------------------------------- (c2) no affine, but qfac = -1
# nibabel's base affine ignores qfac; VTK still reverses the slices.
dir_c2 = os.path.join(OUT, "noaffine_qfac")
os.makedirs(dir_c2)
path_c2 = os.path.join(dir_c2, "dwi.nii")
nb_c2 = nib.Nifti1Image(encoded((3, 4, 5), 2).astype(np.int16), None)
nb_c2.header.set_zooms((2.0, 1.0, 1.5, 1.0))
nb_c2.header["pixdim"][0] = -1
nib.save(nb_c2, path_c2)
betest.check(nib.load(path_c2).header["pixdim"][0] == -1, "fixture (c2): qfac not -1")
bvals_c2 = np.array([0, 1500], float)
write_fsl(os.path.join(dir_c2, "bvals"), os.path.join(dir_c2, "bvecs"), bvals_c2, np.vstack([[0, 0, 0], random_dirs(1)]))
check_dwi("(c2) base affine qfac=-1", path_c2, bvals_c2, os.path.join(dir_c2, "bvecs"),
          os.path.join(dir_c2, "bvals"), (0, 0))

# ---------------------------------------------------------------- gradient files chosen explicitly
# BValuesFile/BVectorsFile override the files found beside the image.
alt = os.path.join(OUT, "alt")
os.makedirs(alt)
bvals_alt = np.array([0, 500, 600, 700, 800, 900, 1000], float)
dirs_alt = np.vstack([[0, 0, 0], random_dirs(6)])
write_fsl(os.path.join(alt, "g.bval"), os.path.join(alt, "g.bvec"), bvals_alt, dirs_alt)
src = DWIReader(FileNames=[path_a], BValuesFile=os.path.join(alt, "g.bval"), BVectorsFile=os.path.join(alt, "g.bvec"))
im = betest.fetch(src)
bv, gd = field(im, "BValues"), field(im, "GradientDirections")
mr = mrtrix_dwgrad(path_a, os.path.join(alt, "g.bvec"), os.path.join(alt, "g.bval"))
betest.check(bv is not None and np.allclose(bv, bvals_alt), "explicit BValuesFile ignored: BValues %s" % bv)
betest.check(gd is not None and np.abs(gd.reshape(-1, 3) - mr[:, :3]).max() <= TOL,
             "explicit BVectorsFile: GradientDirections differ from MRtrix's")
print("explicit BValuesFile/BVectorsFile: BValues %s" % (None if bv is None else bv.tolist()), flush=True)
Delete(src)

# ---------------------------------------------------------------- (sh) SH image, same geometry rules
path_sh = os.path.join(OUT, "sh_l2.nii.gz")
A_sh = affine(rot(0, -30) @ rot(1, 10), (2.0, 2.0, 2.0), (1.0, 2.0, 3.0))
nib.save(nib.Nifti1Image(encoded((4, 4, 3), 6).astype(np.float32), A_sh), path_sh)
check_dwi("(sh) SH image", path_sh, None, None, None, None, reader="SH")


# ---------------------------------------------------------------- tractograms
def polylines(pd):
    """List of (n,3) arrays, one per polyline, in cell order."""
    if pd is None or pd.GetNumberOfPoints() == 0:
        return []
    pts = vtk_to_numpy(pd.GetPoints().GetData()).astype(float)
    lines = pd.GetLines()
    off = vtk_to_numpy(lines.GetOffsetsArray())
    conn = vtk_to_numpy(lines.GetConnectivityArray())
    return [pts[conn[off[s]:off[s + 1]]] for s in range(len(off) - 1)]


def compare_lines(tag, got, want):
    if not betest.check(len(got) == len(want), "%s: %d streamlines, expected %d" % (tag, len(got), len(want))):
        return False
    lens_ok = [len(g) == len(w) for g, w in zip(got, want)]
    if not betest.check(all(lens_ok), "%s: streamline lengths %s, expected %s"
                        % (tag, [len(g) for g in got], [len(w) for w in want])):
        return False
    err = max(np.abs(np.asarray(g) - np.asarray(w)).max() for g, w in zip(got, want))
    print("%s: %d streamlines, %d points, max coordinate diff %.2g mm"
          % (tag, len(got), sum(len(g) for g in got), err), flush=True)
    return betest.check(err <= TOL, "%s: coordinates differ by %.3g mm" % (tag, err))


def read_tracts(path, **kw):
    src = TractogramReader(FileNames=[path], **kw)
    pd = betest.fetch(src)
    Delete(src)
    return pd


def point_array(pd, name):
    a = pd.GetPointData().GetArray(name)
    return None if a is None else vtk_to_numpy(a).reshape(a.GetNumberOfTuples(), a.GetNumberOfComponents())


def cell_array(pd, name):
    a = pd.GetCellData().GetArray(name)
    return None if a is None else vtk_to_numpy(a).reshape(a.GetNumberOfTuples(), a.GetNumberOfComponents())


def parse_vtk_ascii(path):
    """Polylines from the legacy ASCII VTK file tckconvert writes."""
    toks = open(path).read().split()
    i = toks.index("POINTS")
    npts = int(toks[i + 1])
    pts = np.array(toks[i + 3:i + 3 + 3 * npts], float).reshape(npts, 3)
    j = toks.index("LINES")
    nl = int(toks[j + 1])
    k = j + 3
    out = []
    if toks[k] == "OFFSETS":  # VTK 5.1 layout
        raise RuntimeError("unexpected OFFSETS layout")
    for _ in range(nl):
        n = int(toks[k])
        out.append(pts[np.array(toks[k + 1:k + 1 + n], int)])
        k += n + 1
    return out


# Streamlines: random walks through the volume of (a), plus one made of voxel centres of (a)
# (for the overlay check) and one of voxel centres of (b).
centres_a = np.array([[0, 0, 0], [1, 2, 3], [5, 4, 3], [3, 1, 0], [2, 2, 2]], float)
centres_b = np.array([[0, 0, 0], [4, 5, 6], [2, 3, 0], [1, 1, 5]], float)
world_a = (A_a[:3, :3] @ centres_a.T).T + A_a[:3, 3]
A_b_file = ni_b.affine
world_b = (A_b_file[:3, :3] @ centres_b.T).T + A_b_file[:3, 3]
lines = [world_a.astype(np.float32), world_b.astype(np.float32)]
for n in (2, 7, 13, 3, 21):
    start = A_a[:3, 3] + rng.uniform(0, 8, 3)
    lines.append((start + np.cumsum(rng.normal(scale=1.5, size=(n, 3)), axis=0)).astype(np.float32))
nstr = len(lines)
fa = [rng.uniform(0, 1, (len(l), 1)).astype(np.float32) for l in lines]
rgb = [rng.uniform(0, 255, (len(l), 3)).astype(np.float32) for l in lines]
length = np.array([[np.linalg.norm(np.diff(l, axis=0), axis=1).sum()] for l in lines], np.float32)
xy = rng.uniform(-5, 5, (nstr, 2)).astype(np.float32)


def nib_trk(path, voxel_order=None):
    t = nib.streamlines.Tractogram(lines, data_per_point={"fa": fa, "rgb": rgb},
                                   data_per_streamline={"len": length, "xy": xy}, affine_to_rasmm=np.eye(4))
    h = {nib.streamlines.Field.VOXEL_TO_RASMM: A_a.astype(np.float32),
         nib.streamlines.Field.VOXEL_SIZES: np.array([2.0, 2.5, 3.0], np.float32),
         nib.streamlines.Field.DIMENSIONS: np.array(shape_a, np.int16),
         nib.streamlines.Field.VOXEL_ORDER: voxel_order or "".join(aff2axcodes(A_a))}
    nib.streamlines.TrkFile(t, header=h).save(path)


def check_trk(tag, path):
    ref = nib.streamlines.load(path)
    want = list(ref.streamlines)
    pd = read_tracts(path)
    got = polylines(pd)
    compare_lines(tag + " vs nibabel", got, want)
    if len(got) != len(want):
        return pd
    order_pts = np.concatenate(want)
    for name, comps in (("fa", 1), ("rgb", 3)):
        a = point_array(pd, name)
        if betest.check(a is not None and a.shape == (len(order_pts), comps),
                        "%s: point array %r: %s, expected %d x %d" % (tag, name, None if a is None else a.shape, len(order_pts), comps)):
            w = np.concatenate(list(ref.tractogram.data_per_point[name]))
            betest.check(np.allclose(a, w, atol=1e-5), "%s: point array %r differs from nibabel" % (tag, name))
    for name, comps in (("len", 1), ("xy", 2)):
        a = cell_array(pd, name)
        if betest.check(a is not None and a.shape == (len(want), comps),
                        "%s: cell array %r: %s, expected %d x %d" % (tag, name, None if a is None else a.shape, len(want), comps)):
            w = np.asarray(ref.tractogram.data_per_streamline[name]).reshape(len(want), comps)
            betest.check(np.allclose(a, w, atol=1e-5), "%s: cell array %r %s != nibabel %s" % (tag, name, a.ravel(), w.ravel()))
    print("%s: point arrays %s, cell arrays %s" % (tag, [pd.GetPointData().GetArrayName(i) for i in range(pd.GetPointData().GetNumberOfArrays())],
          [pd.GetCellData().GetArrayName(i) for i in range(pd.GetCellData().GetNumberOfArrays())]), flush=True)
    hdr = ref.header
    v2r, dims, vs = field(pd, "VoxelToRAS"), field(pd, "ReferenceDimensions"), field(pd, "ReferenceVoxelSize")
    if betest.check(v2r is not None and dims is not None and vs is not None, "%s: reference field data missing" % tag):
        betest.check(np.allclose(v2r.reshape(4, 4), hdr[nib.streamlines.Field.VOXEL_TO_RASMM], atol=1e-5),
                     "%s: VoxelToRAS %s != header vox_to_ras %s" % (tag, v2r, hdr[nib.streamlines.Field.VOXEL_TO_RASMM]))
        betest.check(list(dims.ravel()) == list(hdr[nib.streamlines.Field.DIMENSIONS]),
                     "%s: ReferenceDimensions %s != %s" % (tag, dims, hdr[nib.streamlines.Field.DIMENSIONS]))
        betest.check(np.allclose(vs.ravel(), hdr[nib.streamlines.Field.VOXEL_SIZES]),
                     "%s: ReferenceVoxelSize %s != %s" % (tag, vs, hdr[nib.streamlines.Field.VOXEL_SIZES]))
        print("%s: field data VoxelToRAS, ReferenceDimensions %s, ReferenceVoxelSize %s checked against the header"
              % (tag, dims.ravel().tolist(), vs.ravel().tolist()), flush=True)
    return pd


# (d) trk with an oblique vox_to_ras
path_d = os.path.join(OUT, "nibabel.trk")
nib_trk(path_d)
pd_d = check_trk("(d) trk", path_d)
# the streamlines nibabel reads back must be the ones we gave it (fixture sanity)
betest.check(max(np.abs(a - b).max() for a, b in zip(nib.streamlines.load(path_d).streamlines, lines)) < 1e-3,
             "fixture (d): nibabel does not round-trip its own trk")

# (d2) same data, header VOXEL_ORDER not the affine's own orientation: nibabel re-orients.
path_d2 = os.path.join(OUT, "nibabel_voxorder.trk")
nib_trk(path_d2, voxel_order="LPS")
check_trk("(d2) trk VOXEL_ORDER=LPS", path_d2)

# (e) tck by nibabel
path_e = os.path.join(OUT, "nibabel.tck")
nib.streamlines.TckFile(nib.streamlines.Tractogram(lines, affine_to_rasmm=np.eye(4))).save(path_e)
want_e = list(nib.streamlines.load(path_e).streamlines)
pd_e = read_tracts(path_e)
compare_lines("(e) nibabel tck vs nibabel", polylines(pd_e), want_e)
betest.check(pd_e.GetFieldData().GetArray("VoxelToRAS") is None, "(e): a .tck has no reference, but VoxelToRAS was set")

# (f) tck rewritten by MRtrix, and MRtrix's own coordinates
path_f = os.path.join(OUT, "mrtrix.tck")
run(["tckconvert", "-quiet", "-force", path_e, path_f])
vtk_f = os.path.join(OUT, "mrtrix.vtk")
run(["tckconvert", "-quiet", "-force", path_f, vtk_f])
want_f = list(nib.streamlines.load(path_f).streamlines)
got_f = polylines(read_tracts(path_f))
compare_lines("(f) MRtrix tck vs nibabel", got_f, want_f)
try:
    mr_f = parse_vtk_ascii(vtk_f)
    compare_lines("(f) MRtrix tck vs MRtrix tckconvert .vtk", got_f, mr_f)
    compare_lines("(f) MRtrix .vtk vs the streamlines we wrote", mr_f, lines)
except Exception as e:
    betest.fail("(f): cannot parse %s: %s" % (vtk_f, e))


# (g) TRX built by hand
def write_trx(path, sentinel):
    pos = np.concatenate(lines).astype("<f4")
    off = np.cumsum([0] + [len(l) for l in lines]).astype("<u8")
    if not sentinel:
        off = off[:-1]
    head = {"VOXEL_TO_RASMM": A_a.tolist(), "DIMENSIONS": list(shape_a),
            "NB_VERTICES": int(len(pos)), "NB_STREAMLINES": nstr}
    with zipfile.ZipFile(path, "w", zipfile.ZIP_STORED) as z:
        z.writestr("header.json", json.dumps(head))
        z.writestr("positions.3.float32", pos.tobytes())
        z.writestr("offsets.uint64", off.tobytes())
        z.writestr("dpv/fa.float32", np.concatenate(fa).astype("<f4").tobytes())
        z.writestr("dps/len.float32", length.astype("<f4").tobytes())
        z.writestr("dpv/rgb.3.float32", np.concatenate(rgb).astype("<f4").tobytes())


for sentinel in (False, True):
    tag = "(g) trx (offsets %s sentinel)" % ("with" if sentinel else "without")
    path_g = os.path.join(OUT, "hand%s.trx" % ("_sentinel" if sentinel else ""))
    write_trx(path_g, sentinel)
    pd_g = read_tracts(path_g)
    if compare_lines(tag, polylines(pd_g), lines):
        for name, w, kind in (("fa", np.concatenate(fa), point_array), ("rgb", np.concatenate(rgb), point_array),
                              ("len", length, cell_array)):
            a = kind(pd_g, name)
            betest.check(a is not None and a.shape == w.shape and np.allclose(a, w, atol=1e-5),
                         "%s: array %r %s differs from the file's" % (tag, name, None if a is None else a.shape))
        v2r, dims, vs = field(pd_g, "VoxelToRAS"), field(pd_g, "ReferenceDimensions"), field(pd_g, "ReferenceVoxelSize")
        betest.check(v2r is not None and np.allclose(v2r.reshape(4, 4), A_a, atol=1e-5), "%s: VoxelToRAS %s" % (tag, v2r))
        betest.check(dims is not None and list(dims.ravel()) == list(shape_a), "%s: ReferenceDimensions %s" % (tag, dims))
        betest.check(vs is not None and np.allclose(vs.ravel(), [2.0, 2.5, 3.0], atol=1e-5),
                     "%s: ReferenceVoxelSize %s (expected the affine's column norms)" % (tag, vs))
        print("%s: dpv fa, dpv rgb (3), dps len and the reference field data checked" % tag, flush=True)

# ---------------------------------------------------------------- overlay
# A streamline point given at a voxel centre lands on that voxel's world position in the image.
for tag, pd, line, img, centres, slope, inter in (
        ("(d) trk on (a)", pd_d, 0, img_dwi_a, centres_a, 2.0, 1.0),
        ("(e) tck on (a)", pd_e, 0, img_dwi_a, centres_a, 2.0, 1.0),
        ("(e) tck on (b) qfac=-1", pd_e, 1, img_dwi_b, centres_b, 1.0, 0.0)):
    if img is None:
        betest.fail("%s: no image to overlay" % tag)
        continue
    pl = polylines(pd)
    if not betest.check(len(pl) > line and len(pl[line]) == len(centres), "%s: overlay streamline missing" % tag):
        continue
    worst = 0.0
    for p, c in zip(pl[line], centres):
        v = voxel_world(img, c.astype(int), inter, slope)
        if not betest.check(v is not None, "%s: voxel %s not found in the image" % (tag, c)):
            continue
        worst = max(worst, np.abs(v - p).max())
    print("%s: %d voxel-centre points, max |streamline - voxel| %.2g mm" % (tag, len(centres), worst), flush=True)
    betest.check(worst <= TOL, "%s: streamline points miss their voxel centres by %.3g mm" % (tag, worst))

betest.finish()
