"""The terrain curriculum moves robots up after a long walk and down after a short one."""

from __future__ import annotations

import numpy as np

from mademos.envs.curriculum import Curriculum
from mademos.envs.terrain import Terrain, TerrainConfig


def make(num_envs=6, init_level_max=2):
    terrain = Terrain(TerrainConfig(levels=4, tile_size=4.0))
    return Curriculum(terrain, num_envs, np.random.default_rng(0), init_level_max)


def test_initial_levels_and_types():
    curriculum = make(num_envs=10, init_level_max=1)
    assert set(curriculum.levels.tolist()) <= {0, 1}
    np.testing.assert_array_equal(curriculum.types, np.arange(10) % 5)


def test_moves_up_down_or_stays():
    curriculum = make()
    curriculum.levels[:] = 1
    ids = np.array([0, 1, 2])
    # walked: beyond half a tile (2 m) / less than half the commanded 10 m / in between
    curriculum.update(ids, walked=np.array([2.5, 1.0, 6.0]), commanded=np.array([10.0, 10.0, 10.0]))
    assert curriculum.levels[:3].tolist() == [2, 0, 2]
    curriculum.levels[3] = 0
    curriculum.update(np.array([3]), walked=np.array([0.0]), commanded=np.array([10.0]))
    assert curriculum.levels[3] == 0  # never below the easiest row


def test_solving_the_hardest_row_sends_the_robot_to_a_random_row():
    curriculum = make()
    curriculum.levels[:] = 3
    curriculum.update(np.arange(6), walked=np.full(6, 3.0), commanded=np.full(6, 1.0))
    assert (curriculum.levels <= 3).all() and (curriculum.levels >= 0).all()


def test_origins_follow_level_and_type():
    curriculum = make()
    curriculum.levels[:] = [0, 1, 2, 3, 0, 1]
    origins = curriculum.origins(np.array([2, 3]))
    np.testing.assert_allclose(origins, curriculum.terrain.origins[[2, 3], [2, 3]])
