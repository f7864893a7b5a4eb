"""Finds the render view on a screenshot of the Qt client (the largest area of the demo's
background color) and compares it with the demo's own image of that view: the fibers (red
and green direction colors), hull (blue-grey) and plane outline (yellow) must each cover a
share of the view within a factor 2 of the demo's (the GUI's view has another size and aspect,
so pixels are not compared one to one).
Usage: screen_check.py SCREEN.png DEMO.png [--quiet]; exit 0 when it matches."""
import sys

import numpy as np
from PIL import Image

BACKGROUND = np.array([0.12, 0.12, 0.15]) * 255


def classes(img):
    r, g, b = (img[..., i] for i in range(3))
    return {
        "red": (r > 120) & (r > 2 * g) & (r > 2 * b),
        "green": (g > 100) & (g > 1.3 * r) & (g > 1.5 * b),
        "yellow": (r > 150) & (g > 150) & (b < 80),
        "hull": (b > r + 15) & (b > 80) & (b < 235),
    }


screen = np.asarray(Image.open(sys.argv[1]).convert("RGB")).astype(int)
demo = np.asarray(Image.open(sys.argv[2]).convert("RGB")).astype(int)
quiet = "--quiet" in sys.argv
bg = np.abs(screen - BACKGROUND).max(axis=2) <= 3
rows, cols = np.flatnonzero(bg.mean(axis=1) > 0.2), np.flatnonzero(bg.mean(axis=0) > 0.2)
if len(rows) < 100 or len(cols) < 100:
    if not quiet:
        print("FAIL: no render view with the demo's background on the screen")
    sys.exit(1)
view = screen[rows[0]:rows[-1] + 1, cols[0]:cols[-1] + 1]
got = {k: float(v.mean()) for k, v in classes(view).items()}
want = {k: float(v.mean()) for k, v in classes(demo).items()}
ok = all(0.5 * want[k] <= got[k] <= 2.0 * want[k] for k in want)
if not quiet or ok:
    print("GUI view %dx%d at (%d, %d): %s; demo image: %s" % (
        view.shape[1], view.shape[0], cols[0], rows[0],
        " ".join("%s %.4f" % kv for kv in got.items()),
        " ".join("%s %.4f" % kv for kv in want.items())))
if not ok and not quiet:
    print("FAIL: the GUI's view does not look like the demo's image")
sys.exit(0 if ok else 1)
