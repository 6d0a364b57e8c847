"""Domain randomization: model variants (friction, added base mass) drawn once per seed with
one assigned to each robot per episode, random pushes, and noise on the initial joint angles.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from mademos.envs.config import DomainRandConfig
from mademos.envs.sim import BatchedSim


class Randomization:
    """The randomization of N robots in `sim`.

    Args:
        config: the randomization settings.
        sim: the batched simulator, built with `1 + config.variants` model variants.
        dt: control period [s] (for the push interval).

    Attributes:
        drawn: whether the variants have been drawn (at the first reset, and again at a
            seeded one).
    """

    def __init__(self, config: DomainRandConfig, sim: BatchedSim, dt: float):
        self.config, self.sim = config, sim
        self.push_interval = max(1, round(config.push_interval_s / dt))
        self.drawn = False

    def draw_variants(self, rng: np.random.Generator) -> None:
        """Re-draws every variant but the nominal first one."""
        c = self.config
        self.sim.randomize_variants(rng, c.friction_range, c.added_mass_range)
        self.drawn = True

    def reset(self, ids: np.ndarray, rng: np.random.Generator) -> None:
        """Robots `ids` [K] start an episode on a variant drawn at random."""
        if len(self.sim.variants) > 1:
            self.sim.assign_variants(ids, rng.integers(len(self.sim.variants), size=len(ids)))

    def initial_joints(
        self, default_pose: np.ndarray, count: int, rng: np.random.Generator
    ) -> np.ndarray:
        """[count, n] starting joint angles: the standing pose [n] plus uniform noise."""
        noise = self.config.init_joint_noise
        return default_pose + rng.uniform(-noise, noise, size=(count, len(default_pose)))

    def push_due(self, episode_step: np.ndarray, rng: np.random.Generator) -> None:
        """Kicks the base of robots whose episode step [N] is at the push interval: a random
        horizontal velocity change of at most `push_velocity`."""
        c = self.config
        if c.push_interval_s <= 0:
            return
        pushed = np.flatnonzero(episode_step % self.push_interval == 0)
        if len(pushed):
            qvel = self.sim.slices["qvel"]
            kick = rng.uniform(-c.push_velocity, c.push_velocity, size=(len(pushed), 2))
            self.sim.state[pushed, qvel.start : qvel.start + 2] += kick

    def state_dict(self) -> dict[str, Any]:
        """The variants' drawn values and which robot is on which."""
        variants = self.sim.variants
        return {
            "drawn": self.drawn,
            "variant": self.sim.variant.copy(),
            "friction": np.stack([v.geom_friction[:, 0] for v in variants]),
            "mass": np.stack([v.body_mass.copy() for v in variants]),
        }

    def load_state_dict(self, state: dict[str, Any]) -> None:
        for variant, friction, mass in zip(
            self.sim.variants, state["friction"], state["mass"], strict=True
        ):
            variant.geom_friction[:, 0] = friction
            variant.body_mass[:] = mass
        robots = np.arange(self.sim.num_envs)
        self.sim.assign_variants(robots, np.asarray(state["variant"]))
        self.drawn = bool(state["drawn"])
