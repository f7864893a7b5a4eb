"""Saves the X root window ($DISPLAY) as a PNG: xshot.py OUT.png. Debian's Python with PIL;
plain Xlib through ctypes (no xwd/ImageMagick in the image)."""
import ctypes
import ctypes.util
import sys

from PIL import Image


class XImage(ctypes.Structure):
    _fields_ = [("width", ctypes.c_int), ("height", ctypes.c_int), ("xoffset", ctypes.c_int),
                ("format", ctypes.c_int), ("data", ctypes.c_void_p), ("byte_order", ctypes.c_int),
                ("bitmap_unit", ctypes.c_int), ("bitmap_bit_order", ctypes.c_int),
                ("bitmap_pad", ctypes.c_int), ("depth", ctypes.c_int), ("bytes_per_line", ctypes.c_int),
                ("bits_per_pixel", ctypes.c_int)]


x = ctypes.cdll.LoadLibrary(ctypes.util.find_library("X11"))
x.XOpenDisplay.restype = ctypes.c_void_p
x.XDefaultRootWindow.restype = ctypes.c_ulong
x.XDefaultRootWindow.argtypes = [ctypes.c_void_p]
x.XGetImage.restype = ctypes.POINTER(XImage)
x.XGetImage.argtypes = [ctypes.c_void_p, ctypes.c_ulong, ctypes.c_int, ctypes.c_int, ctypes.c_uint,
                        ctypes.c_uint, ctypes.c_ulong, ctypes.c_int]
x.XDisplayWidth.argtypes = x.XDisplayHeight.argtypes = [ctypes.c_void_p, ctypes.c_int]
d = x.XOpenDisplay(None)
if not d:
    sys.exit("cannot open the display")
w, h = x.XDisplayWidth(d, 0), x.XDisplayHeight(d, 0)
img = x.XGetImage(d, x.XDefaultRootWindow(d), 0, 0, w, h, 0xFFFFFFFF, 2).contents  # ZPixmap
if img.bits_per_pixel != 32:
    sys.exit("unexpected %d bits per pixel" % img.bits_per_pixel)
raw = ctypes.string_at(img.data, img.bytes_per_line * h)
Image.frombuffer("RGB", (w, h), raw, "raw", "BGRX", img.bytes_per_line, 1).save(sys.argv[1])
