"""Terrain curriculum (as in legged_gym): a robot that walked far enough moves to a harder row,
one that walked less than half its commanded distance moves to an easier one; robots that
solve the hardest row go to a random row so that every level keeps being visited."""

from __future__ import annotations

import numpy as np

from mademos.envs.terrain import Terrain


class Curriculum:
    """Per-robot terrain level (row) and tile type (column).

    Attributes:
        levels: [N] current row of each robot.
        types: [N] column (tile type) of each robot; fixed for a robot's life.
    """

    def __init__(
        self, terrain: Terrain, num_envs: int, rng: np.random.Generator, init_level_max: int
    ):
        self.terrain = terrain
        rows, cols = terrain.origins.shape[:2]
        self.max_level = rows - 1
        self.init_level_max = min(init_level_max, self.max_level)
        self.types = np.arange(num_envs) % cols
        self.reseed(rng)

    def reseed(self, rng: np.random.Generator) -> None:
        """Starts over: a new random generator and fresh initial levels."""
        self.rng = rng
        self.levels = rng.integers(0, self.init_level_max + 1, size=len(self.types))

    def origins(self, ids: np.ndarray) -> np.ndarray:
        """[K, 3] start positions of robots `ids` on their current tiles."""
        return self.terrain.origins[self.levels[ids], self.types[ids]]

    def update(self, ids: np.ndarray, walked: np.ndarray, commanded: np.ndarray) -> None:
        """Moves robots `ids` [K] after an episode.

        Args:
            walked: [K] distance from their start [m].
            commanded: [K] distance the velocity target asked for over a full episode [m].
        """
        up = walked > self.terrain.config.tile_size / 2
        down = (walked < 0.5 * np.abs(commanded)) & ~up
        levels = self.levels[ids] + up.astype(np.int64) - down.astype(np.int64)
        solved = levels > self.max_level
        levels[solved] = self.rng.integers(0, self.max_level + 1, size=int(solved.sum()))
        self.levels[ids] = np.clip(levels, 0, self.max_level)

    def state_dict(self) -> dict[str, np.ndarray]:
        """The robots' levels (the tile types are fixed, the generator is the env's)."""
        return {"levels": self.levels.copy()}

    def load_state_dict(self, state: dict[str, np.ndarray]) -> None:
        self.levels[:] = state["levels"]
