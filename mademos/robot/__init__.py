"""The robot model, the bottom of mademos above its errors and config tools: a URDF read safely
(`urdf`), its kinematic tree cut into branches (`branches`), and `Robot` with its motors, limits
and standing pose (`model`), plus the bundled robots' URDFs and poses (`assets/`). No MuJoCo,
no torch."""

from mademos.robot.model import BUNDLED, Motor, Robot

__all__ = ["BUNDLED", "Motor", "Robot"]
