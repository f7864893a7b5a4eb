"""Helpers for GUI tests that drive the Qt client with real X input: they run inside
`paraview --script=...` (Testing/harness/gui_shot.sh), reach ParaView's Qt widgets through
PyQt5 (Debian python3-pyqt5; the same Qt 5.15 the client uses) and send mouse events with
XTest (Testing/harness/xclick.py) while Qt's event loop keeps running here.

Screen coordinates are those of Xvfb's 1280x1024 screen; render-view pixels are (column, row
from the top) of the view widget; VTK display coordinates have their origin bottom left."""
import os
import subprocess
import time

import numpy as np
from PyQt5 import QtCore, QtGui, QtWidgets

XCLICK = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "harness", "xclick.py")
app = QtWidgets.QApplication.instance()


def _close_welcome():
    # ParaView's welcome dialog is modal: while it is open it runs its own event loop and
    # the test's clicks would land on it.
    w = app.activeModalWidget()
    if w is not None and w.metaObject().className() == "pqWelcomeDialog":
        w.close()


_welcome_timer = QtCore.QTimer()
_welcome_timer.timeout.connect(_close_welcome)
_welcome_timer.start(200)


def spin(seconds):
    """Lets the GUI process events (paint, X input, timers) for a while."""
    end = time.perf_counter() + seconds
    while time.perf_counter() < end:
        app.processEvents(QtCore.QEventLoop.AllEvents, 20)
        time.sleep(0.005)


def wait_for(cond, timeout):
    """Processes events until cond() is true; returns whether it became true."""
    end = time.perf_counter() + timeout
    while time.perf_counter() < end:
        app.processEvents(QtCore.QEventLoop.AllEvents, 20)
        if cond():
            return True
        time.sleep(0.005)
    return bool(cond())


def xinput(*args):
    """Runs xclick.py with args while the GUI keeps processing the events it sends."""
    proc = subprocess.Popen(["/usr/bin/python3", XCLICK] + [str(a) for a in args])
    while proc.poll() is None:
        app.processEvents(QtCore.QEventLoop.AllEvents, 20)
        time.sleep(0.005)
    spin(0.3)
    return proc.returncode


def widgets(class_name=None, object_name=None):
    out = []
    for w in app.allWidgets():
        if class_name and w.metaObject().className() != class_name:
            continue
        if object_name and w.objectName() != object_name:
            continue
        out.append(w)
    return out


def render_widget():
    """The active render view's OpenGL widget (the only one in these tests)."""
    ws = [w for w in widgets("QVTKOpenGLNativeWidget") if w.isVisible()]
    if len(ws) != 1:
        raise RuntimeError("expected one visible render view widget, found %d" % len(ws))
    return ws[0]


def screen_pos(widget, col, row):
    """Screen position of pixel (col, row) of widget."""
    p = widget.mapToGlobal(QtCore.QPoint(int(col), int(row)))
    return p.x(), p.y()


def grab(widget):
    """What the render view shows now, as an (rows, cols, 3) uint8 array, row 0 at the top."""
    img = widget.grabFramebuffer().convertToFormat(QtGui.QImage.Format_RGB888)
    w, h, bpl = img.width(), img.height(), img.bytesPerLine()
    buf = np.frombuffer(img.constBits().asstring(h * bpl), np.uint8).reshape(h, bpl)
    return buf[:, :3 * w].reshape(h, w, 3).copy()


def bring_into_view(widget):
    """Raises the dock panel holding widget and scrolls it on screen; True when visible."""
    p = widget.parentWidget()
    while p is not None:
        if isinstance(p, QtWidgets.QDockWidget):
            p.show()
            p.raise_()
        p = p.parentWidget()
    spin(0.5)
    p = widget.parentWidget()
    while p is not None:
        if isinstance(p, QtWidgets.QScrollArea):
            # scroll vertically only (ensureWidgetVisible also scrolls a narrow panel sideways)
            top = widget.mapTo(p.widget(), QtCore.QPoint(0, 0)).y()
            bar = p.verticalScrollBar()
            if top < bar.value() or top + widget.height() > bar.value() + p.viewport().height():
                bar.setValue(max(0, top - p.viewport().height() // 2))
            break
        p = p.parentWidget()
    spin(0.5)
    return widget.isVisible() and not widget.visibleRegion().isEmpty()


def click_widget(widget):
    """A real left click (XTest) on the centre of widget."""
    x, y = screen_pos(widget, widget.width() // 2, widget.height() // 2)
    return xinput(x, y)


def action(object_name):
    """A QAction of the main window by object name (e.g. actionEditUndo), or None."""
    for w in app.topLevelWidgets():
        found = w.findChild(QtWidgets.QAction, object_name)
        if found is not None:
            return found
    return None


def save(img, path):
    """Saves an (rows, cols, 3) array (row 0 at the top) as a PNG."""
    a = np.ascontiguousarray(np.clip(img, 0, 255).astype(np.uint8))
    h, w = a.shape[:2]
    QtGui.QImage(a.data, w, h, 3 * w, QtGui.QImage.Format_RGB888).copy().save(path)
