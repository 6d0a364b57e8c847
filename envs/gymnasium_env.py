"""The registered envs in Gymnasium: one robot as a `gymnasium.Env` (the centralized
observation, every motor's action), and the batched env as its vector entry point.

`import mademos` registers every env NAME as `mademos/NAME-v0` (`mademos.env_names`):

    gymnasium.make("mademos/humanoid_terrain-v0")                      # one robot
    gymnasium.make_vec("mademos/humanoid_terrain-v0", num_envs=512,
                       vectorization_mode="vector_entry_point")        # the batched env

Keyword arguments of `make` / `make_vec` are env config overrides (`terrain=None`, ...).
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np

from mademos.envs.locomotion import LocomotionEnv
from mademos.envs.registry import make
from mademos.envs.step_info import final_observations, robot_info


class SingleRobotEnv(gym.Env):
    """One robot of a registered env: observation [D] float32, action [n] (every motor, in
    action units), the shared reward. A finished episode returns its last observation; call
    `reset` for the next.

    Args:
        name: the registered env.
        render_mode: None or `rgb_array`.
        normalize_actions: the action space is [-1, 1] on every motor, mapped linearly onto
            the motor's range (what Stable-Baselines3 and most single-agent libraries expect).
        overrides: env config overrides.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 50}  # noqa: RUF012

    def __init__(
        self,
        name: str,
        render_mode: str | None = None,
        normalize_actions: bool = False,
        **overrides: Any,
    ):
        sim = {"nthread": 1, **overrides.pop("sim", {})}
        self.batched: LocomotionEnv = make(
            name, num_envs=1, render_mode=render_mode, sim=sim, **overrides
        )
        self.render_mode = render_mode
        self.observation_space = self.batched.single_observation_space
        self.action_space = self.batched.single_action_space
        # action units = offset + scale * a: the identity, or [-1, 1] onto the motor's range
        low, high = self.action_space.low.astype(np.float64), self.action_space.high
        self._offset, self._scale = np.zeros_like(low), np.ones_like(low)
        if normalize_actions:
            self._offset, self._scale = (high + low) / 2, (high - low) / 2
            self.action_space = gym.spaces.Box(-1.0, 1.0, low.shape, np.float32)
        self.metadata = {**self.metadata, "render_fps": round(1.0 / self.batched.dt)}

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        obs, info = self.batched.reset(seed=seed, options=options)
        return obs[0], info

    def step(self, action: np.ndarray):
        action = self._offset + self._scale * np.asarray(action, dtype=np.float64)
        obs, reward, terminated, truncated, info = self.batched.step(action[None])
        if terminated[0] or truncated[0]:
            obs = final_observations(info)  # the batched env has already reset the robot
        return obs[0], float(reward[0]), bool(terminated[0]), bool(truncated[0]), robot_info(info)

    def render(self) -> np.ndarray | None:
        frames = self.batched.render()
        return None if frames is None else frames[0]

    def close(self) -> None:
        self.batched.close()


def batched(name: str, num_envs: int = 1, render_mode: str | None = None, **overrides: Any):
    """The vector entry point: the batched env of `num_envs` robots."""
    seed = overrides.pop("seed", None)
    return make(name, num_envs=num_envs, seed=seed, render_mode=render_mode, **overrides)
