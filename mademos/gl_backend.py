"""Which OpenGL backend MuJoCo renders offscreen with, chosen before MuJoCo is imported.

MuJoCo reads `MUJOCO_GL` once, when first imported. A user's choice is never overridden; on a
machine with a display MuJoCo's own default (GLFW) is kept; headless, EGL is preferred (Mesa
ships it, GPU or not) and OSMesa is the fallback.
"""

from __future__ import annotations

import ctypes
import os
from collections.abc import MutableMapping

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


def choose_mujoco_gl(environ: MutableMapping[str, str] = os.environ) -> str | None:
    """Sets `MUJOCO_GL` in `environ` to the first headless backend that loads, unless it is set
    already or there is a display. Returns the backend in force (None: MuJoCo's default)."""
    if "MUJOCO_GL" in environ or environ.get("DISPLAY"):
        return environ.get("MUJOCO_GL")
    for backend, libraries in HEADLESS_BACKENDS.items():
        if loadable(libraries):
            environ["MUJOCO_GL"] = backend
            return backend
    return None
