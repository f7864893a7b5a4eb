"""Clicks the left mouse button at screen positions on $DISPLAY (XTest), and types text:
xclick.py X Y [X Y ...] [--type TEXT] [--drag X0 Y0 X1 Y1 [STEPS]].
--drag presses the left button at X0 Y0, moves to X1 Y1 in STEPS (default 20) motion events
with the button held, and releases it there (after the clicks, before the text).
Used by gui_shot.sh to close ParaView's welcome dialog and open a panel tab on Xvfb's fixed
1280x1024 screen, and by the GUI tests (Testing/Python/guitest.py) to click and drag in the
render view."""
import ctypes
import ctypes.util
import sys
import time

x = ctypes.cdll.LoadLibrary(ctypes.util.find_library("X11"))
t = ctypes.cdll.LoadLibrary(ctypes.util.find_library("Xtst"))
x.XOpenDisplay.restype = ctypes.c_void_p
x.XFlush.argtypes = [ctypes.c_void_p]
t.XTestFakeMotionEvent.argtypes = [ctypes.c_void_p, ctypes.c_int, ctypes.c_int, ctypes.c_int, ctypes.c_ulong]
t.XTestFakeButtonEvent.argtypes = [ctypes.c_void_p, ctypes.c_uint, ctypes.c_int, ctypes.c_ulong]
d = x.XOpenDisplay(None)
if not d:
    sys.exit("cannot open the display")
args = sys.argv[1:]
text = ""
if "--type" in args:
    text = args[args.index("--type") + 1]
    args = args[:args.index("--type")]
drag = []
if "--drag" in args:
    drag = [int(v) for v in args[args.index("--drag") + 1:]]
    args = args[:args.index("--drag")]
    if len(drag) not in (4, 5):
        sys.exit("--drag needs X0 Y0 X1 Y1 [STEPS]")
pts = [int(v) for v in args]
t.XTestFakeKeyEvent.argtypes = [ctypes.c_void_p, ctypes.c_uint, ctypes.c_int, ctypes.c_ulong]
x.XKeysymToKeycode.argtypes = [ctypes.c_void_p, ctypes.c_ulong]
x.XStringToKeysym.restype = ctypes.c_ulong
x.XStringToKeysym.argtypes = [ctypes.c_char_p]
for px, py in zip(pts[0::2], pts[1::2]):
    t.XTestFakeMotionEvent(d, -1, px, py, 0)
    x.XFlush(d)
    time.sleep(0.2)
    t.XTestFakeButtonEvent(d, 1, 1, 0)
    x.XFlush(d)
    time.sleep(0.1)
    t.XTestFakeButtonEvent(d, 1, 0, 0)
    x.XFlush(d)
    time.sleep(1.0)
if drag:
    x0, y0, x1, y1 = drag[:4]
    steps = drag[4] if len(drag) == 5 else 20
    t.XTestFakeMotionEvent(d, -1, x0, y0, 0)
    x.XFlush(d)
    time.sleep(0.3)
    t.XTestFakeButtonEvent(d, 1, 1, 0)
    x.XFlush(d)
    time.sleep(0.3)
    for k in range(1, steps + 1):
        t.XTestFakeMotionEvent(d, -1, round(x0 + (x1 - x0) * k / steps), round(y0 + (y1 - y0) * k / steps), 0)
        x.XFlush(d)
        time.sleep(0.05)
    time.sleep(0.3)
    t.XTestFakeButtonEvent(d, 1, 0, 0)
    x.XFlush(d)
    time.sleep(0.5)
for ch in text:  # lower-case letters and digits only
    code = x.XKeysymToKeycode(d, x.XStringToKeysym(ch.encode()))
    t.XTestFakeKeyEvent(d, code, 1, 0)
    t.XTestFakeKeyEvent(d, code, 0, 0)
    x.XFlush(d)
    time.sleep(0.1)
time.sleep(1.0)
