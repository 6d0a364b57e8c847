"""The velocity commands the robots follow: (vx, vy, yaw rate) per robot, in the base frame.

A fixed forward velocity by default; with `random`, commands are drawn from their ranges at
every reset and every `resample_s` seconds of an episode.
"""

from __future__ import annotations

import numpy as np

from mademos.envs.config import CommandConfig


class Commands:
    """The commands of N robots.

    Args:
        config: the command settings.
        num_envs: N.
        dt: control period [s] (for the resampling interval).

    Attributes:
        values: [N, 3] the current (vx [m/s], vy [m/s], yaw rate [rad/s]) of every robot.
    """

    def __init__(self, config: CommandConfig, num_envs: int, dt: float):
        self.config = config
        self.values = np.zeros((num_envs, 3))
        self.interval = max(1, round(config.resample_s / dt))

    def draw(self, count: int, rng: np.random.Generator) -> np.ndarray:
        """[count, 3] new commands: the fixed one, or random ones from the ranges."""
        c = self.config
        if not c.random:
            return np.tile([c.forward_velocity, 0.0, 0.0], (count, 1))
        return np.stack(
            [
                rng.uniform(*c.vx_range, count),
                rng.uniform(*c.vy_range, count),
                rng.uniform(*c.yaw_range, count),
            ],
            axis=1,
        )

    def reset(self, ids: np.ndarray, rng: np.random.Generator) -> None:
        """New commands for robots `ids` [K] starting an episode."""
        self.values[ids] = self.draw(len(ids), rng)

    def resample_due(self, episode_step: np.ndarray, rng: np.random.Generator) -> None:
        """Random commands only: new ones for robots whose episode step [N] is at the
        resampling interval."""
        if not self.config.random:
            return
        due = np.flatnonzero(episode_step % self.interval == 0)
        if len(due):
            self.values[due] = self.draw(len(due), rng)

    def state_dict(self) -> dict[str, np.ndarray]:
        return {"values": self.values.copy()}

    def load_state_dict(self, state: dict[str, np.ndarray]) -> None:
        self.values[:] = state["values"]
