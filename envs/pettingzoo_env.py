"""A PettingZoo `ParallelEnv` over one robot: branches are agents, the reward is shared.

Same semantics as the batched multi-agent env (global or local action mode), with one robot and
no leading batch dimension, for use with other MARL tools. Agents leave `agents` when the
robot's episode ends; call `reset` to start the next one.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from pettingzoo import ParallelEnv

from mademos.envs.locomotion import LocomotionEnv
from mademos.envs.multiagent import ActionMode, BatchedMultiAgentEnv
from mademos.envs.registry import env_config, make
from mademos.envs.rendering import RobotCamera
from mademos.envs.step_info import final_observations, robot_info
from mademos.errors import ConfigError
from mademos.gl_backend import display_available


class MademosParallelEnv(ParallelEnv):
    """One robot of a registered env as a PettingZoo parallel env.

    Args:
        env: a `LocomotionEnv` with num_envs=1.
        action_mode: `global` (each agent acts on all motors, actions summed) or `local`.
        render_mode: None, `rgb_array` (offscreen frames) or `human` (MuJoCo's viewer; needs
            a display).
    """

    metadata = {  # noqa: RUF012
        "name": "mademos",
        "render_modes": ["human", "rgb_array"],
        "is_parallelizable": True,
    }

    def __init__(
        self, env: LocomotionEnv, action_mode: ActionMode = "global", render_mode: str | None = None
    ):
        if env.num_envs != 1:
            raise ValueError(f"MademosParallelEnv runs one robot, got num_envs={env.num_envs}")
        if render_mode not in (None, *self.metadata["render_modes"]):
            raise ConfigError(
                f"render_mode must be None, 'human' or 'rgb_array', got '{render_mode}'"
            )
        if render_mode == "human" and not display_available():
            raise ConfigError(
                "render_mode='human' opens MuJoCo's viewer, which needs a display, and there "
                "is none (no Wayland session, and DISPLAY is unset or does not open); use "
                "render_mode='rgb_array' for frames, or `mademos render` for a video"
            )
        self.batched = BatchedMultiAgentEnv(env, action_mode)
        self.render_mode = render_mode
        # PettingZoo's convention: a versioned name per env
        self.metadata = {**self.metadata, "name": f"mademos_{env.name}_v0"}
        self._viewer: Any = None
        self.possible_agents = list(self.batched.possible_agents)
        self.agents: list[str] = []
        self.state_space = self.batched.state_space
        self._camera = RobotCamera(env.model)

    def observation_space(self, agent: str):
        return self.batched.observation_space(agent)

    def action_space(self, agent: str):
        return self.batched.action_space(agent)

    def reset(self, seed: int | None = None, options: dict | None = None):
        obs, _ = self.batched.reset(seed=seed, options=options)
        self.agents = list(self.possible_agents)
        return {a: o[0] for a, o in obs.items()}, {a: {} for a in self.agents}

    def step(self, actions: dict[str, np.ndarray]):
        if not self.agents:
            raise RuntimeError("the episode has ended: call reset() before step()")
        if not isinstance(actions, Mapping):
            raise TypeError(
                f"step takes a dict of actions, one per agent {self.agents}, got "
                f"{type(actions).__name__}"
            )
        batched = {a: np.asarray(action, dtype=np.float64)[None] for a, action in actions.items()}
        obs, reward, terminated, truncated, info = self.batched.step_robots(batched)
        terminated, truncated = bool(terminated[0]), bool(truncated[0])
        done = terminated or truncated
        if done and "final_obs" in info:
            # the batched env already reset the robot; report the episode's last observation
            obs = final_observations(info)
        row = obs[0]
        agents, agent_info = self.agents, robot_info(info)
        result = (
            {a: row[index] for a, index in self.batched.observation_index.items()},
            dict.fromkeys(agents, reward.item(0)),
            dict.fromkeys(agents, terminated),
            dict.fromkeys(agents, truncated),
            {a: dict(agent_info) for a in agents},
        )
        if done:
            self.agents = []
        return result

    def state(self) -> np.ndarray:
        return self.batched.state()[0]

    def render(self) -> np.ndarray | None:
        """An RGB frame [H, W, 3] uint8 following the robot (offscreen MuJoCo rendering), or in
        `human` mode the robot shown in MuJoCo's viewer (None)."""
        if self.render_mode is None:
            return None
        state = self.batched.env.sim.state[0]
        if self.render_mode == "human":
            self._show(state)
            return None
        return self._camera.frame(state)

    def _show(self, state: np.ndarray) -> None:
        import mujoco
        import mujoco.viewer

        model = self.batched.env.model
        if self._viewer is None:
            self._viewer_data = mujoco.MjData(model)
            self._viewer = mujoco.viewer.launch_passive(model, self._viewer_data)
        mujoco.mj_setState(model, self._viewer_data, state, mujoco.mjtState.mjSTATE_FULLPHYSICS)
        mujoco.mj_forward(model, self._viewer_data)
        self._viewer.sync()

    def close(self) -> None:
        if self._viewer is not None:
            self._viewer.close()
            self._viewer = None
        self._camera.close()
        self.batched.close()

    @property
    def unwrapped(self) -> MademosParallelEnv:
        return self


def parallel_env(
    name: str,
    action_mode: ActionMode = "global",
    render_mode: str | None = None,
    max_cycles: int | None = None,
    **overrides: Any,
) -> MademosParallelEnv:
    """A PettingZoo ParallelEnv over one robot of env `name` (registered, `terrain` with
    `urdf=PATH`, or an env YAML file). `seed` may be passed as an override; `max_cycles`
    (PettingZoo's name) truncates episodes after that many steps (the env's
    `episode_length_s` otherwise)."""
    seed = overrides.pop("seed", None)
    overrides["sim"] = {"nthread": 1, **overrides.get("sim", {})}
    if max_cycles is not None:
        if max_cycles < 1:
            raise ConfigError(f"max_cycles must be at least 1, got {max_cycles}")
        overrides["episode_length_s"] = max_cycles * env_config(name, overrides).dt
    env = make(name, num_envs=1, seed=seed, **overrides)
    return MademosParallelEnv(env, action_mode=action_mode, render_mode=render_mode)
