"""Which OpenGL backend MuJoCo renders offscreen with, chosen before MuJoCo is imported.

MuJoCo reads `MUJOCO_GL` once, when first imported. A user's choice is never overridden; on a
machine with a display MuJoCo's own default (GLFW) is kept; headless, EGL is preferred (Mesa
ships it, GPU or not) and OSMesa is the fallback. A `DISPLAY` that does not open (a stale one
after an ssh session, say) counts as headless: GLFW would end the process on it.
"""

from __future__ import annotations

import ctypes
import os
import sys
from collections.abc import Mapping, MutableMapping

# backend name for MUJOCO_GL -> the shared libraries that provide it
HEADLESS_BACKENDS = {
    "egl": ("libEGL.so.1", "libEGL.so"),
    "osmesa": ("libOSMesa.so.8", "libOSMesa.so.6", "libOSMesa.so"),
}
INSTALL_HINT = "apt-get install libegl1 libegl-mesa0 (EGL) or libosmesa6 (OSMesa)"


def loadable(names: tuple[str, ...]) -> bool:
    """Whether any of the shared libraries `names` can be loaded."""
    for name in names:
        try:
            ctypes.CDLL(name)
        except OSError:
            continue
        return True
    return False


def x_display_opens(name: str) -> bool:
    """Whether the X display `name` (a `DISPLAY` value) accepts a connection."""
    try:
        xlib = ctypes.CDLL("libX11.so.6")
    except OSError:
        return False
    xlib.XOpenDisplay.argtypes, xlib.XOpenDisplay.restype = [ctypes.c_char_p], ctypes.c_void_p
    xlib.XCloseDisplay.argtypes = [ctypes.c_void_p]
    display = xlib.XOpenDisplay(name.encode())
    if not display:
        return False
    xlib.XCloseDisplay(display)
    return True


def x_display_set_and_opens(environ: Mapping[str, str]) -> bool:
    """Whether `environ` names an X display (`DISPLAY`) that accepts a connection."""
    return bool(environ.get("DISPLAY")) and x_display_opens(environ["DISPLAY"])


def display_available(environ: Mapping[str, str] = os.environ) -> bool:
    """Whether a window can open: on Linux a Wayland session or an X display that opens;
    macOS and Windows always."""
    if not sys.platform.startswith("linux"):
        return True
    if environ.get("WAYLAND_DISPLAY"):
        return True
    return x_display_set_and_opens(environ)


def choose_mujoco_gl(environ: MutableMapping[str, str] = os.environ) -> str | None:
    """Sets `MUJOCO_GL` in `environ` to the first headless backend that loads, unless it is set
    already or an X display opens. Returns the backend in force (None: MuJoCo's default)."""
    if "MUJOCO_GL" in environ:
        return environ["MUJOCO_GL"]
    if x_display_set_and_opens(environ):
        return None
    for backend, libraries in HEADLESS_BACKENDS.items():
        if loadable(libraries):
            environ["MUJOCO_GL"] = backend
            return backend
    return None
