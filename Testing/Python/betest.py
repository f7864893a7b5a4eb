"""Shared helpers for the pvpython / pvbatch tests of BundleExplorer.

Environment (set by Testing/ParaView.cmake): BE_PLUGIN (path of BundleExplorer.so),
BE_BASELINE_DIR, BE_OUTPUT_DIR (candidate images and scratch files), BE_FIXTURE_DIR.
"""
import os
import sys

PLUGIN = os.environ.get("BE_PLUGIN", "")
BASELINES = os.environ.get("BE_BASELINE_DIR", "")
OUTPUT = os.environ.get("BE_OUTPUT_DIR", "/tmp/be-test-output")
FIXTURES = os.environ.get("BE_FIXTURE_DIR", "")
os.makedirs(OUTPUT, exist_ok=True)

_failures = []


def load_plugin(ns, remote=False):
    """Loads the plugin on the client (and the server when remote) into namespace ns."""
    from paraview.simple import LoadPlugin
    if not PLUGIN or not os.path.exists(PLUGIN):
        fail("BE_PLUGIN does not name the built plugin: %r" % PLUGIN)
        finish()
    LoadPlugin(PLUGIN, remote=False, ns=ns)
    if remote:
        LoadPlugin(PLUGIN, remote=True, ns=ns)


def check(cond, msg):
    if not cond:
        fail(msg)
    return cond


def fail(msg):
    print("FAIL:", msg, flush=True)
    _failures.append(msg)


def _release_views():
    # Tearing down render windows at interpreter exit raised GLXBadContext under Xvfb;
    # deleting the views first ends the session cleanly.
    try:
        from paraview import simple
        for v in list(simple.GetViews()):
            simple.Delete(v)
    except Exception as e:  # never mask the test result
        print("warning: could not release views:", e, flush=True)


def finish():
    if not os.environ.get("BE_GUI"):  # the Qt client owns its views
        _release_views()
    if _failures:
        print("%d check(s) failed" % len(_failures), flush=True)
        if os.environ.get("BE_GUI"):
            # sys.exit inside the Qt client's --script ends paraview before its Python shell
            # hands the script's output to stdout: every FAIL line would be lost. The GUI
            # harness reads the verdict from that output instead.
            return
        sys.exit(1)
    # Returning (not sys.exit) lets pvbatch under MPI reach MPI_Finalize on every rank.
    print("all checks passed", flush=True)


def plain_view(background, size=None, view=None):
    """A render view for images that tests compare: a fixed BACKGROUND (ParaView's color
    palette off, so no user setting changes it), no orientation axes, SIZE (pixels) when
    given. VIEW: set up an existing view (the Qt client's own) instead of creating one."""
    from paraview.simple import CreateRenderView
    if view is None:
        view = CreateRenderView()
    if size is not None:
        view.ViewSize = list(size)
    view.OrientationAxesVisibility = 0
    try:
        view.UseColorPaletteForBackground = 0
    except AttributeError:  # older ParaView: the background is used as it is
        pass
    view.Background = list(background)
    return view


def fetch(proxy):
    """The data object of a pipeline proxy, gathered to the client."""
    from paraview import servermanager
    return servermanager.Fetch(proxy)


def read_png(path):
    from vtkmodules.vtkIOImage import vtkPNGReader
    from vtkmodules.util.numpy_support import vtk_to_numpy
    r = vtkPNGReader()
    r.SetFileName(path)
    r.Update()
    img = r.GetOutput()
    w, h, _ = img.GetDimensions()
    a = vtk_to_numpy(img.GetPointData().GetScalars())
    return a.reshape(h, w, -1)[:, :, :3].astype(float)


def compare_image(candidate, name, tolerance=2.0, max_bad_fraction=0.01):
    """Compares a rendered PNG against Testing/Baselines/NAME.png.

    Fails when the baseline is missing (the candidate stays in BE_OUTPUT_DIR for review), when
    the image is blank, or when more than max_bad_fraction of the pixels differ by more than
    40 (of 255) in some channel, or the mean absolute difference exceeds tolerance."""
    import numpy as np
    cand = read_png(candidate)
    if cand.std() < 3.0:
        fail("%s: rendered image is blank (std %.2f)" % (candidate, cand.std()))
        return False
    base_path = os.path.join(BASELINES, name + ".png")
    if not os.path.exists(base_path):
        fail("missing baseline %s (candidate: %s)" % (base_path, candidate))
        return False
    base = read_png(base_path)
    if base.shape != cand.shape:
        fail("%s: size %s differs from baseline %s" % (name, cand.shape, base.shape))
        return False
    diff = np.abs(base - cand)
    bad = float((diff.max(axis=2) > 40).mean())
    mean = float(diff.mean())
    print("image %s: mean abs diff %.3f, bad pixels %.4f" % (name, mean, bad), flush=True)
    return check(mean <= tolerance and bad <= max_bad_fraction,
                 "%s differs from baseline: mean %.3f (tol %.3f), bad %.4f (tol %.4f); candidate %s"
                 % (name, mean, tolerance, bad, max_bad_fraction, candidate))
