"""Terrain generation: tile types, difficulty, heights, and MuJoCo agreeing with height_at."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from mademos.envs.terrain import Terrain, TerrainConfig, with_room_to_walk

BORDER = 40  # cells: 2 m at the default 5 cm


def small(**kw) -> Terrain:
    return Terrain(TerrainConfig(levels=3, tile_size=4.0, platform=1.0, border=2.0, **kw))


def tile_heights(terrain: Terrain, level: int, col: int) -> np.ndarray:
    c = terrain.cells
    i0, j0 = BORDER + level * c, BORDER + col * c
    return terrain.heights[i0 : i0 + c, j0 : j0 + c]


def test_grid_shape_origins_and_flat_border():
    terrain = small()
    assert terrain.heights.shape == (3 * 80 + 1 + 2 * BORDER, 5 * 80 + 1 + 2 * BORDER)
    assert terrain.size == pytest.approx((24.0, 16.0))
    np.testing.assert_allclose(terrain.origins[1, 2, :2], [12.0, 8.0])
    for level in range(3):
        for col in range(5):
            centre = tile_heights(terrain, level, col)[40, 40]
            assert terrain.origins[level, col, 2] == centre
    inner = terrain.heights[BORDER:-BORDER, BORDER:-BORDER]
    assert np.abs(terrain.heights).sum() == pytest.approx(np.abs(inner).sum())


def test_the_border_widens_to_hold_a_walk_out_of_an_outer_platform():
    config = TerrainConfig(tile_size=8.0, platform=2.0, border=8.0)
    # 15 m from the platform's edge: 4 m of the tile left beyond it's 3 m, so 12 m of border
    assert with_room_to_walk(config, 15.0).border == 12.0
    assert with_room_to_walk(config, 14.2).border == 12.0  # whole metres, rounded up
    assert with_room_to_walk(config, 10.0) is config  # 8 m already holds it


def test_tiles_meet_at_height_zero():
    terrain = small(types=["slope_up", "slope_down", "stairs_up", "stairs_down"])
    for col, kind in enumerate(terrain.config.types):
        tile = tile_heights(terrain, 2, col)
        edges = np.concatenate([tile[0], tile[-1], tile[:, 0], tile[:, -1]])
        np.testing.assert_allclose(edges, 0.0, atol=1e-12, err_msg=kind)
    up, down = terrain.origins[2, [0, 2], 2], terrain.origins[2, [1, 3], 2]
    assert np.all(up < 0) and np.all(down > 0)  # pits for rising tiles, hills for falling ones


def test_level_zero_is_nearly_flat_and_difficulty_grows():
    terrain = small()
    for col, kind in enumerate(terrain.config.types):
        spans = [np.ptp(tile_heights(terrain, level, col)) for level in range(3)]
        assert spans[0] <= spans[1] <= spans[2], kind
        assert spans[2] > spans[0]


def test_slopes_rise_or_fall_at_the_configured_gradient():
    terrain = small(types=["slope_up", "slope_down"])
    up, down = tile_heights(terrain, 2, 0), tile_heights(terrain, 2, 1)
    # from the platform edge (0.5 m) to the tile edge (2 m): 1.5 m at gradient 0.4
    assert up.min() == pytest.approx(-0.4 * (1.5 - 0.025), abs=1e-9)
    assert down.max() == pytest.approx(0.4 * (1.5 - 0.025), abs=1e-9)
    assert up.max() == 0.0 and down.min() == 0.0
    row = up[40, 40:]  # from the platform outwards
    assert np.all(np.diff(row) >= 0)


def test_stairs_are_steps_of_the_configured_height():
    terrain = small(types=["stairs_up", "stairs_down"])
    up = tile_heights(terrain, 2, 0)
    levels = np.unique(np.round(up, 6))
    np.testing.assert_allclose(np.diff(levels), 0.15)
    assert up.max() == 0.0 and tile_heights(terrain, 2, 1).min() == 0.0


def test_stair_height_grows_from_min_step_to_max_step():
    terrain = small(types=["stairs_up"], min_step=0.02, max_step=0.08)
    for level, height in enumerate([0.02, 0.05, 0.08]):
        steps = np.unique(np.round(tile_heights(terrain, level, 0), 6))
        np.testing.assert_allclose(np.diff(steps), height)


def test_rough_amplitude_at_level_zero_is_min_rough():
    terrain = small(types=["rough"], min_rough=0.004)
    rough = tile_heights(terrain, 0, 0)
    assert 0.003 < np.abs(rough).max() <= 0.004


def test_rough_ground_is_bounded_random_up_down():
    terrain = small(types=["rough"])
    rough = tile_heights(terrain, 2, 0)
    assert rough.min() < -0.03 and rough.max() > 0.03
    assert np.abs(rough).max() <= 0.06
    assert np.all(rough[38:42, 38:42] == 0.0)  # the start platform stays flat at 0


def test_height_at_interpolates_between_grid_points():
    terrain = small(types=["slope_up"])
    h = terrain.config.horizontal_scale
    x, y = 3.0, 2.0
    j, i = round(x / h), round(y / h)
    assert terrain.height_at(np.array([x, y])) == pytest.approx(terrain.heights[i, j])
    mid = terrain.height_at(np.array([x + h / 2, y]))
    assert mid == pytest.approx((terrain.heights[i, j] + terrain.heights[i, j + 1]) / 2)


def test_mujoco_heightfield_matches_height_at():
    terrain = small(types=["slope_up", "stairs_up"])
    spec = mujoco.MjSpec()
    terrain.add_to_spec(spec, 1.0)
    body = spec.worldbody.add_body(pos=[0, 0, 2])
    body.add_freejoint()
    body.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.05, 0, 0])
    model = spec.compile()
    data = mujoco.MjData(model)
    for xy in [(5.3, 3.7), (8.8, 11.1), (3.0, 12.5)]:  # on tiles, clear of step edges
        mujoco.mj_resetData(model, data)
        data.qpos[:3] = [*xy, 1.0]
        for _ in range(1000):
            mujoco.mj_step(model, data)
        rest = data.qpos[2] - 0.05
        assert rest == pytest.approx(float(terrain.height_at(data.qpos[:2])), abs=0.01)


def test_unknown_tile_type_is_refused():
    with pytest.raises(ValueError, match="unknown tile types"):
        TerrainConfig(types=["lava"])


@pytest.mark.parametrize("bounds", [{"min_step": 0.2}, {"min_rough": -0.01}])
def test_minimum_above_maximum_or_negative_is_refused(bounds):
    with pytest.raises(ValueError, match="need 0 <="):
        TerrainConfig(**bounds)
