"""mademos: DEMOS (decentralized motor skill learning) for legged robots, on PettingZoo."""

from mademos.errors import ConfigError, MademosError, UrdfError
from mademos.robot import Motor, Robot

__all__ = ["ConfigError", "MademosError", "Motor", "Robot", "UrdfError"]
__version__ = "0.1.0"
