"""Offscreen frames of one robot of a batched simulation, from a camera that follows it.

Headless frames come from Mesa's software rasterizer, whose cost is the heightfield's
triangles: the terrain's 0.05 m field (1921 x 1121 points, 4.3M triangles) took 0.25 s a
frame at any picture size. So the camera draws a render-only copy of the model whose
heightfield is a window of the same points around the robot (`TerrainWindow`), moved with it.
"""

from __future__ import annotations

import copy
import math
import sys
from dataclasses import dataclass

import mujoco
import numpy as np

RENDER_SIZE = (480, 640)  # height, width
FULL = mujoco.mjtState.mjSTATE_FULLPHYSICS
WINDOW_POINTS = 321  # a side of the drawn heightfield window: 16 m at 0.05 m
RECENTRE_AT = 0.25  # of the window's side: how far the robot may stray from its centre


def follow_robot(camera: mujoco.MjvCamera) -> None:
    """Points `camera` at the robot's base (body 1) from behind and above, following it."""
    camera.type = mujoco.mjtCamera.mjCAMERA_TRACKING
    camera.trackbodyid = 1
    camera.distance, camera.azimuth, camera.elevation = 2.0, 135.0, -20.0


class TerrainWindow:
    """A render-only copy of `model` whose heightfields show at most `points` x `points` of
    their grid around a point: the same grid points, so the same triangles, as the full field.

    The window is placed so that its offset from the full field's centre is a whole number
    of the ground texture's periods: the checkers stay where the full field has them.

    Args:
        model: the compiled model; it is not changed.
        points: grid points along a side of the window (a shorter side of a field is kept).
    """

    def __init__(self, model: mujoco.MjModel, points: int = WINDOW_POINTS):
        if points < 2:
            raise ValueError(f"a heightfield window needs >= 2 points a side, got {points}")
        self.model = copy.deepcopy(model)
        self.fields: list[_Field] = []
        for geom in np.flatnonzero(model.geom_type == mujoco.mjtGeom.mjGEOM_HFIELD):
            field = int(model.geom_dataid[geom])
            shape = int(model.hfield_nrow[field]), int(model.hfield_ncol[field])
            window = min(shape[0], points), min(shape[1], points)
            if window == shape:
                continue
            start = model.hfield_adr[field]
            heights = model.hfield_data[start : start + shape[0] * shape[1]].reshape(shape).copy()
            step = 2 * float(model.hfield_size[field][0]) / (shape[1] - 1)
            self.fields.append(
                _Field(int(geom), field, heights, step, window, model.geom_pos[geom][:2].copy())
            )
            self.model.hfield_nrow[field], self.model.hfield_ncol[field] = window
            self.model.hfield_size[field][:2] = (
                (window[1] - 1) * step / 2,
                (window[0] - 1) * step / 2,
            )
        self.period = self._texture_period()

    def _texture_period(self) -> int:
        """Grid points per repeat of the ground's texture (1 where nothing repeats)."""
        if not self.fields:
            return 1
        field = self.fields[0]
        material = self.model.geom_matid[field.geom]
        if material < 0 or not self.model.mat_texuniform[material]:
            return 1
        # MuJoCo maps a texture once per 2 / texrepeat metres (render_gl3.c, settexture)
        repeat = float(self.model.mat_texrepeat[material][0])
        return max(1, round(2.0 / (repeat * field.step))) if repeat > 0 else 1

    def follow(self, xy: np.ndarray) -> list[int]:
        """Centres each window on `xy` [2] (world metres) where the point has strayed more
        than RECENTRE_AT of its side from the window's centre; returns the ids of the
        heightfields whose data changed."""
        moved = []
        for f in self.fields:
            # rows run along y, columns along x; index 0 is at the field's centre
            offsets = [(xy[axis] - f.centre[axis]) / f.step for axis in (1, 0)]
            corner = tuple(
                self._first_point(offset, full, size)
                for offset, full, size in zip(offsets, f.heights.shape, f.window, strict=True)
            )
            if f.corner is not None and all(
                abs(new - old) <= RECENTRE_AT * size
                for new, old, size in zip(corner, f.corner, f.window, strict=True)
            ):
                continue
            f.corner = corner
            (row, col), (rows, cols) = corner, f.window
            start = self.model.hfield_adr[f.field]
            self.model.hfield_data[start : start + rows * cols] = f.heights[
                row : row + rows, col : col + cols
            ].ravel()
            full_rows, full_cols = f.heights.shape
            self.model.geom_pos[f.geom][:2] = f.centre + f.step * np.array(
                [
                    col + (cols - 1) / 2 - (full_cols - 1) / 2,
                    row + (rows - 1) / 2 - (full_rows - 1) / 2,
                ]
            )
            moved.append(f.field)
        return moved

    def _first_point(self, offset: float, full: int, size: int) -> int:
        """The window's first grid index along an axis of `full` points, its `size` points
        centred near `offset` (grid steps from the full field's centre) and a whole number of
        texture periods from the full field's centre."""
        if size == full:
            return 0
        period, last = self.period, full - size
        first = (full - 1) / 2 - (size - 1) / 2 + round(offset / period) * period
        # near an edge, the nearest whole period that keeps the window on the field
        if first < 0:
            first += math.ceil(-first / period) * period
        elif first > last:
            first -= math.ceil((first - last) / period) * period
        return int(np.clip(round(first), 0, last))


@dataclass
class _Field:
    """One windowed heightfield: its geom, its id, the full heights [nrow, ncol], the grid
    step [m], the window's (rows, columns), the full geom's centre (x, y) [m] and the
    window's first (row, column), None until placed."""

    geom: int
    field: int
    heights: np.ndarray
    step: float
    window: tuple[int, int]
    centre: np.ndarray
    corner: tuple[int, int] | None = None


class Offscreen:
    """An OpenGL context, MuJoCo's render context and a scene: frames [H, W, 3] of a model."""

    def __init__(self, model: mujoco.MjModel, height: int, width: int):
        self.gl: mujoco.GLContext | None = mujoco.GLContext(width, height)
        self.gl.make_current()
        self.context = mujoco.MjrContext(model, mujoco.mjtFontScale.mjFONTSCALE_150)
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN, self.context)
        self.scene = mujoco.MjvScene(model, maxgeom=10000)
        # shadows and reflections take two thirds of a software-rasterized frame
        for flag in (mujoco.mjtRndFlag.mjRND_SHADOW, mujoco.mjtRndFlag.mjRND_REFLECTION):
            self.scene.flags[flag] = False
        self.option, self.perturb = mujoco.MjvOption(), mujoco.MjvPerturb()
        self.rect = mujoco.MjrRect(0, 0, width, height)
        self.pixels = np.empty((height, width, 3), dtype=np.uint8)

    def upload_hfield(self, model: mujoco.MjModel, field: int) -> None:
        """Sends heightfield `field`'s changed data to the GPU (or Mesa)."""
        self.gl.make_current()
        mujoco.mjr_uploadHField(model, self.context, field)

    def render(
        self, model: mujoco.MjModel, data: mujoco.MjData, camera: mujoco.MjvCamera
    ) -> np.ndarray:
        """The frame [H, W, 3] uint8 of `data` seen from `camera`."""
        self.gl.make_current()
        mujoco.mjv_updateScene(
            model, data, self.option, self.perturb, camera, mujoco.mjtCatBit.mjCAT_ALL, self.scene
        )
        mujoco.mjr_render(self.rect, self.scene, self.context)
        mujoco.mjr_readPixels(self.pixels, None, self.rect, self.context)
        return np.flipud(self.pixels).copy()  # OpenGL's rows run bottom-up

    def close(self) -> None:
        """Frees the render context, then the OpenGL one (idempotent)."""
        if self.gl is None:
            return
        # MuJoCo frees a render context's objects in whichever OpenGL context is current
        self.gl.make_current()
        self.context.free()
        self.gl.free()
        self.gl = None

    def __del__(self) -> None:
        # at interpreter exit the GL bindings may already be gone; the process frees it all
        if not sys.is_finalizing():
            self.close()


class RobotCamera:
    """Renders robots of a model from their physics states (headless: EGL or OSMesa).

    Args:
        model: the compiled model (its robot's base is body 1).
        window_points: grid points along a side of the drawn heightfield (`TerrainWindow`).
    """

    def __init__(self, model: mujoco.MjModel, window_points: int = WINDOW_POINTS):
        self.model = model
        self.window_points = window_points
        self._terrain: TerrainWindow | None = None
        self._screen: Offscreen | None = None
        self._data: mujoco.MjData | None = None

    def frame(self, state: np.ndarray) -> np.ndarray:
        """An RGB frame [H, W, 3] uint8 of the robot in physics state `state` [nstate]."""
        if self._screen is None:
            self._terrain = TerrainWindow(self.model, self.window_points)
            self._screen = Offscreen(self._terrain.model, *RENDER_SIZE)
            self._data = mujoco.MjData(self._terrain.model)
        model, data = self._terrain.model, self._data
        mujoco.mj_setState(model, data, state, FULL)
        mujoco.mj_forward(model, data)
        moved = self._terrain.follow(data.xpos[1][:2])
        for field in moved:
            self._screen.upload_hfield(model, field)
        if moved:
            mujoco.mj_kinematics(model, data)  # the ground geom's pose, from its new position
        camera = mujoco.MjvCamera()
        follow_robot(camera)
        return self._screen.render(model, data, camera)

    def __getstate__(self) -> dict:
        # an OpenGL context does not pickle: made again on use
        return {"model": self.model, "window_points": self.window_points}

    def __setstate__(self, saved: dict) -> None:
        self.__init__(saved["model"], saved["window_points"])

    def close(self) -> None:
        if self._screen is not None:
            self._screen.close()
            self._screen = None
