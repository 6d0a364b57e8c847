"""The terrain curriculum: up after a long walk, down after a short one, stay in between (both
edges of that band), never off the grid, and robots that solve the hardest row spread over all
rows."""

from __future__ import annotations

import numpy as np
import pytest

from mademos.envs.curriculum import Curriculum
from mademos.envs.terrain import Terrain, TerrainConfig

# 4 rows (levels 0..3) of 5 tile types; up: walked > tile_size / 2 = 2 m
TILE = 4.0


def make(num_envs=6, init_level_max=2, seed=0, tile=TILE):
    terrain = Terrain(TerrainConfig(levels=4, tile_size=tile))
    return Curriculum(terrain, num_envs, np.random.default_rng(seed), init_level_max)


def test_initial_levels_and_types():
    curriculum = make(num_envs=200, init_level_max=1)
    assert curriculum.max_level == 3
    # every row up to init_level_max is drawn, none above it
    assert set(curriculum.levels.tolist()) == {0, 1}
    np.testing.assert_array_equal(curriculum.types, np.arange(200) % 5)


def test_initial_levels_are_capped_at_the_hardest_row():
    curriculum = make(num_envs=200, init_level_max=10)
    assert curriculum.init_level_max == 3
    assert set(curriculum.levels.tolist()) == {0, 1, 2, 3}


def test_reseed_draws_the_initial_levels_from_the_new_generator():
    curriculum = make(num_envs=50, init_level_max=2)
    curriculum.levels[:] = 3
    rng = np.random.default_rng(7)
    curriculum.reseed(rng)
    assert curriculum.rng is rng
    expected = np.random.default_rng(7).integers(0, 3, size=50)
    np.testing.assert_array_equal(curriculum.levels, expected)


def test_moves_up_down_or_stays():
    curriculum = make()
    curriculum.levels[:] = 1
    ids = np.array([0, 1, 2])
    # walked: beyond half a tile (2 m) / less than half the commanded 3 m / in between
    curriculum.update(ids, walked=np.array([2.5, 1.0, 1.8]), commanded=np.array([3.0, 3.0, 3.0]))
    assert curriculum.levels[:3].tolist() == [2, 0, 1]
    assert curriculum.levels[3:].tolist() == [1, 1, 1]  # robots not in `ids` do not move
    curriculum.levels[3] = 0
    curriculum.update(np.array([3]), walked=np.array([0.0]), commanded=np.array([10.0]))
    assert curriculum.levels[3] == 0  # never below the easiest row


@pytest.mark.parametrize("sign", [1.0, -1.0])  # a command backwards asks for the same distance
def test_stay_band_edges(sign):
    # commanded 3 m: down below 1.5 m; up above 2 m (half the 4 m tile); both edges stay
    walked = np.array([1.49, 1.5, 1.75, 2.0, 2.01])
    curriculum = make(num_envs=5)
    curriculum.levels[:] = 2
    curriculum.update(np.arange(5), walked=walked, commanded=np.full(5, 3.0 * sign))
    assert curriculum.levels.tolist() == [1, 2, 2, 2, 3]


def test_up_is_beyond_half_of_any_tile_size():
    # a 5 m tile: up above 2.5 m (not 5 - 2 = 3, not 5 // 2 = 2)
    curriculum = make(num_envs=3, tile=5.0)
    curriculum.levels[:] = 1
    walked = np.array([2.4, 2.6, 2.9])
    curriculum.update(np.arange(3), walked=walked, commanded=np.full(3, 1.0))
    assert curriculum.levels.tolist() == [1, 2, 2]


def test_down_from_every_row_is_one_row():
    curriculum = make(num_envs=4)
    curriculum.levels[:] = [0, 1, 2, 3]
    curriculum.update(np.arange(4), walked=np.zeros(4), commanded=np.full(4, 3.0))
    assert curriculum.levels.tolist() == [0, 0, 1, 2]


def test_a_robot_without_a_command_that_stands_still_stays():
    curriculum = make(num_envs=1)
    curriculum.levels[:] = 1
    curriculum.update(np.array([0]), walked=np.array([0.0]), commanded=np.array([0.0]))
    assert curriculum.levels.tolist() == [1]


def test_walking_far_moves_up_even_when_short_of_half_the_command():
    curriculum = make(num_envs=1)
    curriculum.levels[:] = 1
    # 3 m is under half the commanded 10 m, but beyond half a tile: up wins
    curriculum.update(np.array([0]), walked=np.array([3.0]), commanded=np.array([10.0]))
    assert curriculum.levels.tolist() == [2]


def test_reaching_the_hardest_row_is_not_solving_it():
    curriculum = make(num_envs=100)
    curriculum.levels[:] = 2
    curriculum.update(np.arange(100), walked=np.full(100, 3.0), commanded=np.full(100, 1.0))
    assert (curriculum.levels == 3).all()


def test_solving_the_hardest_row_sends_the_robot_to_a_uniformly_random_row():
    num = 4000
    curriculum = make(num_envs=num)
    curriculum.levels[:] = 3
    curriculum.levels[:100] = 1  # these walk far too, but only move up by one
    curriculum.update(np.arange(num), walked=np.full(num, 3.0), commanded=np.full(num, 1.0))
    assert (curriculum.levels[:100] == 2).all()
    counts = np.bincount(curriculum.levels[100:], minlength=4)
    assert len(counts) == 4
    # uniform over all 4 rows, the hardest included: 975 each; the seed is fixed, and a
    # binomial(3900, 1/4) lies within 4 standard deviations (+-108) of it
    np.testing.assert_allclose(counts, 975, atol=108)


def test_solved_rows_come_from_the_curriculum_generator():
    def solved_rows(seed):
        curriculum = make(num_envs=50, seed=seed)
        curriculum.levels[:] = 3
        curriculum.update(np.arange(50), walked=np.full(50, 3.0), commanded=np.full(50, 1.0))
        return curriculum.levels

    np.testing.assert_array_equal(solved_rows(0), solved_rows(0))
    assert not np.array_equal(solved_rows(0), solved_rows(1))


def test_origins_follow_level_and_type():
    curriculum = make()
    curriculum.levels[:] = [3, 0, 1, 2, 0, 1]  # levels differ from the types 0..4, 0
    ids = np.array([0, 2, 5])
    origins = curriculum.origins(ids)
    np.testing.assert_allclose(origins, curriculum.terrain.origins[[3, 1, 1], [0, 2, 0]])
