"""Writes MRtrix .mif images for the peer comparisons (numpy only): float32, little-endian,
the phantom's voxel order (x fastest; 4-D: the volume axis fastest, as MRtrix lays out DWI),
an axis-aligned transform at ORIGIN with isotropic voxel H. Used by check_tracking_scores.py
and Testing/Benchmarks/bench_tracking.py to hand the same DWI and masks to MRtrix tckgen."""
import numpy as np


def write_mif(path, data, volumes, dims, h, origin, extra=()):
    """DATA: dims[0] * dims[1] * dims[2] * volumes values in that order; EXTRA: further
    header lines (e.g. "dw_scheme: gx,gy,gz,b" per volume)."""
    hdr = "mrtrix image\ndim: %d,%d,%d%s\n" % (dims[0], dims[1], dims[2], ",%d" % volumes if volumes > 1 else "")
    hdr += "vox: %g,%g,%g%s\n" % (h, h, h, ",1" if volumes > 1 else "")
    hdr += "layout: +1,+2,+3,+0\n" if volumes > 1 else "layout: +0,+1,+2\n"
    hdr += "datatype: Float32LE\n"
    for r in range(3):
        hdr += "transform: %d,%d,%d,%.17g\n" % (r == 0, r == 1, r == 2, origin[r])
    hdr += "".join(e + "\n" for e in extra)
    off = ((len(hdr) + 64) // 16 + 1) * 16
    hdr += "file: . %d\nEND\n" % off
    with open(path, "wb") as f:
        f.write(hdr.encode().ljust(off, b"\0"))
        f.write(np.ascontiguousarray(data, dtype="<f4").tobytes())
