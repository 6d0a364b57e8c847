"""mademos: DEMOS (decentralized motor skill learning) for legged robots, on PettingZoo."""

import os

# Offscreen rendering without a display: MuJoCo picks its OpenGL backend when first imported.
if "MUJOCO_GL" not in os.environ and not os.environ.get("DISPLAY"):
    os.environ["MUJOCO_GL"] = "osmesa"

from mademos.errors import ConfigError, MademosError, UrdfError
from mademos.robot import Motor, Robot

__all__ = ["ConfigError", "MademosError", "Motor", "Robot", "UrdfError"]
__version__ = "0.1.0"
