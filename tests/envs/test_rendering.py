"""Offscreen frames: the heightfield window draws the full field's own grid around the robot
(rendering runs in CI under Mesa's EGL, never skips)."""

from __future__ import annotations

import subprocess
import sys
import textwrap

import mujoco
import numpy as np
import pytest

from mademos.envs.rendering import FULL, RECENTRE_AT, RobotCamera, TerrainWindow
from mademos.envs.terrain import Terrain, TerrainConfig

POINTS = 101  # a 5 m window of the 0.05 m grid


def terrain_model() -> mujoco.MjModel:
    """A free box (body 1) over a 24 m x 16 m terrain of 481 x 321 points."""
    spec = mujoco.MjSpec()
    terrain = Terrain(TerrainConfig(levels=3, tile_size=4.0, platform=1.0, border=2.0))
    terrain.add_to_spec(spec, friction=1.0)
    body = spec.worldbody.add_body(name="base", pos=[0, 0, 1])
    body.add_freejoint()
    body.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.2, 0.1, 0.1], rgba=[0.8, 0.4, 0.1, 1])
    return spec.compile()


def state_at(model: mujoco.MjModel, x: float, y: float) -> np.ndarray:
    data = mujoco.MjData(model)
    data.qpos[:3] = x, y, 1.0
    state = np.empty(mujoco.mj_stateSize(model, FULL))
    mujoco.mj_getState(model, data, state, FULL)
    return state


def drawn_points(model: mujoco.MjModel, geom: int) -> tuple[np.ndarray, np.ndarray]:
    """World (x, y) [rows, cols, 2] and data [rows, cols] of a heightfield geom's grid."""
    field = model.geom_dataid[geom]
    rows, cols = model.hfield_nrow[field], model.hfield_ncol[field]
    half_x, half_y = model.hfield_size[field][:2]
    x = model.geom_pos[geom][0] + np.linspace(-half_x, half_x, cols)
    y = model.geom_pos[geom][1] + np.linspace(-half_y, half_y, rows)
    start = model.hfield_adr[field]
    data = model.hfield_data[start : start + rows * cols].reshape(rows, cols)
    return np.stack(np.meshgrid(x, y), axis=-1), data


def test_the_window_is_the_full_fields_own_grid_points_around_the_robot():
    model = terrain_model()
    window = TerrainWindow(model, POINTS)
    geom = window.fields[0].geom
    window.follow(np.array([9.3, 6.1]))
    full_xy, full_data = drawn_points(model, geom)
    xy, data = drawn_points(window.model, geom)
    assert data.shape == (POINTS, POINTS)
    row, col = window.fields[0].corner
    np.testing.assert_allclose(xy, full_xy[row : row + POINTS, col : col + POINTS], atol=1e-9)
    np.testing.assert_array_equal(data, full_data[row : row + POINTS, col : col + POINTS])
    assert np.abs(xy[POINTS // 2, POINTS // 2] - [9.3, 6.1]).max() < 0.5  # centred, to a period
    assert window.model.geom_pos[geom][2] == model.geom_pos[geom][2]
    assert window.model.hfield_size[0][2:].tolist() == model.hfield_size[0][2:].tolist()
    assert model.hfield_nrow[0] == 321  # the simulated model keeps its field


def test_the_window_keeps_the_checkers_where_the_full_field_has_them():
    model = terrain_model()
    window = TerrainWindow(model, POINTS)
    assert window.period == 20  # texrepeat 2: a texture every metre, 20 points of 0.05 m
    for x, y in [(9.3, 6.1), (3.0, 12.7), (20.2, 2.2)]:
        window.follow(np.array([x, y]))
        shift = window.model.geom_pos[window.fields[0].geom][:2] - model.geom_pos[0][:2]
        np.testing.assert_allclose(shift, np.round(shift), atol=1e-9)  # whole metres


def test_the_window_moves_only_when_the_robot_strays_and_stays_inside_the_field():
    window = TerrainWindow(terrain_model(), POINTS)
    assert window.follow(np.array([9.3, 6.1])) == [0]
    stray = RECENTRE_AT * (POINTS - 1) * 0.05
    assert window.follow(np.array([9.3 + 0.5 * stray, 6.1])) == []
    assert window.follow(np.array([9.3 + 2.0 * stray, 6.1])) == [0]
    window.follow(np.array([-50.0, 99.0]))  # off the field: on it, within a period of its edge
    row, col = window.fields[0].corner
    assert 321 - POINTS - window.period < row <= 321 - POINTS
    assert 0 <= col < window.period


def test_a_frame_near_the_robot_equals_the_full_fields():
    model = terrain_model()
    state = state_at(model, 9.3, 6.1)
    windowed = RobotCamera(model)
    full = RobotCamera(model, window_points=10**6)
    try:
        near, whole = windowed.frame(state), full.frame(state)
        assert full._terrain.fields == []  # a field smaller than the window is drawn whole
    finally:
        windowed.close()
        full.close()
    assert near.shape == whole.shape == (480, 640, 3)
    lower = slice(240, None)  # the ground around the robot; the far edge differs
    assert np.abs(near[lower].astype(int) - whole[lower]).max() <= 2
    assert near.std() > 10  # not blank


def test_cameras_render_and_close_independently():
    model = terrain_model()
    state = state_at(model, 9.3, 6.1)
    first, second = RobotCamera(model), RobotCamera(model)
    picture = first.frame(state)
    second.frame(state)
    second.close()  # frees its own OpenGL objects, not the first camera's
    np.testing.assert_array_equal(first.frame(state), picture)
    first.close()
    first.close()


@pytest.mark.parametrize("points", [0, 1])
def test_a_window_too_small_to_draw_is_refused(points):
    with pytest.raises(ValueError, match="window"):
        TerrainWindow(terrain_model(), points)


def test_a_camera_left_open_at_exit_exits_quietly():
    script = textwrap.dedent(
        """
        from tests.envs.test_rendering import RobotCamera, state_at, terrain_model
        model = terrain_model()
        camera = RobotCamera(model)
        camera.frame(state_at(model, 9.3, 6.1))
        """
    )
    done = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, timeout=120, check=False
    )
    assert done.returncode == 0, done.stderr
    assert "Exception ignored" not in done.stderr
