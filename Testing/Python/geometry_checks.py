"""Independent checks for the hull/distance/intersection pvpython tests, on VTK's own tools
(vtkSelectEnclosedPoints, vtkImplicitPolyDataDistance, vtkMassProperties) and numpy."""
import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy, numpy_to_vtk
from vtkmodules.vtkCommonCore import vtkCommand, vtkOutputWindow, VTK_STRING, vtkPoints
from vtkmodules.vtkCommonDataModel import vtkPolyData
from vtkmodules.util.misc import calldata_type

messages = []


@calldata_type(VTK_STRING)
def _on_message(obj, event, text):
    messages.append((event, text))


_ow = vtkOutputWindow.GetInstance()
_observers = [_ow.AddObserver(vtkCommand.ErrorEvent, _on_message),
              _ow.AddObserver(vtkCommand.WarningEvent, _on_message)]


def _remove_observers():
    # A Python observer left on VTK's output window outlives the interpreter and crashed
    # pvpython's exit after a failed test (sys.exit).
    for o in _observers:
        _ow.RemoveObserver(o)


import atexit
atexit.register(_remove_observers)


def said(pattern):
    """True when an error or warning since the last clear() matched pattern (regex)."""
    import re
    return any(re.search(pattern, t, re.I) for _, t in messages)


def clear():
    del messages[:]


def triangles(pd):
    """Points (n,3) and triangles (m,3) of a triangle polydata."""
    pts = vtk_to_numpy(pd.GetPoints().GetData()).astype(float)
    off = vtk_to_numpy(pd.GetPolys().GetOffsetsArray())
    conn = vtk_to_numpy(pd.GetPolys().GetConnectivityArray())
    assert np.all(np.diff(off) == 3), "not all cells are triangles"
    return pts, conn.reshape(-1, 3).astype(np.int64)


def edge_report(tris):
    """(edges, edges not used by exactly two triangles, edges two triangles run the same way)."""
    a = np.concatenate([tris[:, [0, 1]], tris[:, [1, 2]], tris[:, [2, 0]]])
    forward = a[:, 0] < a[:, 1]
    key = np.sort(a, axis=1)
    k = key[:, 0] * (int(key.max()) + 1) + key[:, 1]
    order = np.argsort(k, kind="stable")
    k, forward = k[order], forward[order]
    uniq, start, counts = np.unique(k, return_index=True, return_counts=True)
    bad = int((counts != 2).sum())
    two = start[counts == 2]
    same = int((forward[two] == forward[two + 1]).sum())
    return len(uniq), bad, same


def submesh(pd, cell_array, value):
    """The cells of pd whose cell_array equals value, as a new polydata (points compacted)."""
    pts, tris = triangles(pd)
    sel = vtk_to_numpy(pd.GetCellData().GetArray(cell_array)) == value
    t = tris[sel]
    used, inv = np.unique(t.ravel(), return_inverse=True)
    return polydata(pts[used], inv.reshape(-1, 3))


def polydata(pts, tris):
    from vtkmodules.vtkCommonDataModel import vtkCellArray
    from vtkmodules.util.numpy_support import numpy_to_vtkIdTypeArray
    out = vtkPolyData()
    p = vtkPoints()
    p.SetData(numpy_to_vtk(np.ascontiguousarray(pts, dtype=np.float64), deep=True))
    out.SetPoints(p)
    ca = vtkCellArray()
    offsets = numpy_to_vtkIdTypeArray(np.arange(0, 3 * len(tris) + 1, 3, dtype=np.int64), deep=True)
    conn = numpy_to_vtkIdTypeArray(np.ascontiguousarray(tris.ravel(), dtype=np.int64), deep=True)
    ca.SetData(offsets, conn)
    out.SetPolys(ca)
    return out


def volume(pd):
    from vtkmodules.vtkFiltersCore import vtkMassProperties
    m = vtkMassProperties()
    m.SetInputData(pd)
    m.Update()
    return m.GetVolume()


def enclosed(points, surface, tolerance=1e-6):
    """Boolean per point: inside the closed surface. Ray parity in the unit tests' independent
    checker (the mesh_check tool, BE_MESH_CHECK) when it is built; vtkSelectEnclosedPoints
    otherwise, which votes over random rays and, on identical hulls, flagged a different 0.5-2%
    of deep-inside fiber points from run to run."""
    import os
    import tempfile
    if os.environ.get("BE_MESH_CHECK") and os.path.exists(os.environ["BE_MESH_CHECK"]):
        fd, scratch = tempfile.mkstemp(suffix=".bin")
        os.close(fd)
        r = mesh_check(surface, scratch, np.asarray(points, float), 0.0)
        inside = np.ones(len(points), bool)
        inside[np.array(r["outside"], dtype=np.int64)] = False
        return inside
    from vtkmodules.vtkFiltersModeling import vtkSelectEnclosedPoints
    pd = vtkPolyData()
    p = vtkPoints()
    p.SetData(numpy_to_vtk(np.ascontiguousarray(points, dtype=np.float64), deep=True))
    pd.SetPoints(p)
    s = vtkSelectEnclosedPoints()
    s.SetInputData(pd)
    s.SetSurfaceData(surface)
    s.SetTolerance(tolerance)
    s.CheckSurfaceOff()
    s.Update()
    return vtk_to_numpy(s.GetOutput().GetPointData().GetArray("SelectedPoints")).astype(bool)


def implicit_distance(points, surface):
    """VTK's signed distance (vtkImplicitPolyDataDistance) for each point."""
    from vtkmodules.vtkFiltersCore import vtkImplicitPolyDataDistance
    f = vtkImplicitPolyDataDistance()
    f.SetInput(surface)
    return np.array([f.EvaluateFunction(*p) for p in points])


def brute_distance(points, pts, tris):
    """Unsigned point-triangle distances by brute force (numpy, textbook projection + edges)."""
    a, b, c = pts[tris[:, 0]], pts[tris[:, 1]], pts[tris[:, 2]]
    n = np.cross(b - a, c - a)
    nn = (n * n).sum(1)
    out = np.empty(len(points))

    def seg(p, u, v):
        d = v - u
        t = np.clip(((p - u) * d).sum(1) / np.maximum((d * d).sum(1), 1e-300), 0, 1)
        q = u + t[:, None] * d
        return np.sqrt(((p - q) ** 2).sum(1))

    for i, p in enumerate(points):
        s = ((p - a) * n).sum(1) / np.maximum(nn, 1e-300)
        q = p - s[:, None] * n
        w0 = (np.cross(b - q, c - q) * n).sum(1)
        w1 = (np.cross(c - q, a - q) * n).sum(1)
        w2 = (np.cross(a - q, b - q) * n).sum(1)
        inside = (w0 >= 0) & (w1 >= 0) & (w2 >= 0) & (nn > 0)
        face = np.where(inside, np.abs(s) * np.sqrt(nn), np.inf)
        edges = np.minimum(np.minimum(seg(p, a, b), seg(p, b, c)), seg(p, c, a))
        out[i] = np.minimum(face, edges).min()
    return out


def fiber_points(pd):
    """Points of a fiber dataset as an (n,3) array."""
    return vtk_to_numpy(pd.GetPoints().GetData()).astype(float)


def mesh_check(pd, scratch, points=None, tolerance=0.0):
    """The unit tests' independent checker (Testing/Unit/MeshChecks.h, as the mesh_check tool
    named by BE_MESH_CHECK) on a triangle polydata: dict with edges, not_two, same_direction,
    nonmanifold_vertices, self_intersections, volume, and with points, "outside": the indices
    of the points neither inside (ray parity) nor within tolerance (brute force) of the mesh.
    None when the tool is not built."""
    import json
    import os
    import subprocess
    tool = os.environ.get("BE_MESH_CHECK", "")
    if not tool or not os.path.exists(tool):
        return None
    pts, tris = triangles(pd)
    with open(scratch, "wb") as f:
        np.array([len(pts), len(tris)], "<i8").tofile(f)
        np.ascontiguousarray(pts, "<f8").tofile(f)
        np.ascontiguousarray(tris, "<i8").tofile(f)
    cmd = [tool, scratch]
    if points is not None:
        with open(scratch + ".pts", "wb") as f:
            np.array([len(points)], "<i8").tofile(f)
            np.ascontiguousarray(points, "<f8").tofile(f)
        cmd += [scratch + ".pts", repr(float(tolerance))]
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    os.remove(scratch)
    if points is not None:
        os.remove(scratch + ".pts")
    if r.returncode != 0:
        raise RuntimeError("mesh_check failed: " + r.stderr)
    return json.loads(r.stdout)
