"""Offscreen frames of one robot of a batched simulation, from a camera that follows it."""

from __future__ import annotations

import mujoco
import numpy as np

RENDER_SIZE = (480, 640)  # height, width
FULL = mujoco.mjtState.mjSTATE_FULLPHYSICS


def follow_robot(camera: mujoco.MjvCamera) -> None:
    """Points `camera` at the robot's base (body 1) from behind and above, following it."""
    camera.type = mujoco.mjtCamera.mjCAMERA_TRACKING
    camera.trackbodyid = 1
    camera.distance, camera.azimuth, camera.elevation = 2.0, 135.0, -20.0


class RobotCamera:
    """Renders robots of a model from their physics states (headless: EGL or OSMesa).

    Args:
        model: the compiled model (its robot's base is body 1).
    """

    def __init__(self, model: mujoco.MjModel):
        self.model = model
        self._renderer: mujoco.Renderer | None = None
        self._data: mujoco.MjData | None = None

    def frame(self, state: np.ndarray) -> np.ndarray:
        """An RGB frame [H, W, 3] uint8 of the robot in physics state `state` [nstate]."""
        if self._renderer is None:
            self._renderer = mujoco.Renderer(self.model, *RENDER_SIZE)
            self._data = mujoco.MjData(self.model)
        data = self._data
        mujoco.mj_setState(self.model, data, state, FULL)
        mujoco.mj_forward(self.model, data)
        camera = mujoco.MjvCamera()
        follow_robot(camera)
        self._renderer.update_scene(data, camera)
        # headless frames come from Mesa's software rasterizer, where shadows and reflections
        # take two thirds of a frame on the terrain's heightfield (0.75 s -> 0.22 s a frame)
        for flag in (mujoco.mjtRndFlag.mjRND_SHADOW, mujoco.mjtRndFlag.mjRND_REFLECTION):
            self._renderer.scene.flags[flag] = False
        return self._renderer.render()

    def __getstate__(self) -> dict:
        return {"model": self.model}  # an OpenGL context does not pickle: made again on use

    def __setstate__(self, saved: dict) -> None:
        self.__init__(saved["model"])

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
