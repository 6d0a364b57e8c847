"""Branches as agents over a batched env: dict-of-agents observations and actions, each value
with a leading batch dimension N. This is the multi-agent API all three algorithms train on.

Two action modes (paper, Preliminary):
- `global`: every agent's action is over all motors; the robot's action is the sum
  a = a_1 + ... + a_n (DEMOS; centralized PPO concatenates the agents' observations).
- `local`: every agent's action is over its own branch's motors; actions are scattered to their
  motors and a motor shared by overlapping branches gets the sum of its owners' outputs (MAPPO).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Literal

import gymnasium as gym
import numpy as np

from mademos.envs.locomotion import LocomotionEnv
from mademos.errors import UnknownAgentError

ActionMode = Literal["global", "local"]
ACTION_MODES = ("global", "local")


def merge_observations(
    observations: Mapping[str, np.ndarray], index: Mapping[str, np.ndarray], dim: int
) -> np.ndarray:
    """The union [N, dim] of the agents' observations {agent: [N, d_i]}, each written at its
    `index` in the global observation (overlapping entries agree)."""
    first = next(iter(observations.values()))
    merged = np.empty((first.shape[0], dim), dtype=first.dtype)
    for agent, where in index.items():
        merged[:, where] = observations[agent]
    return merged


class BranchActions:
    """How per-agent actions combine into the robot's action.

    Attributes:
        agents: branch names, in order.
        motor_index: agent -> [m_i] indices of the motors its action covers (all motors in
            global mode, its branch's motors in local mode).
        low, high: agent -> [m_i] per-motor action bounds.
    """

    def __init__(self, env: LocomotionEnv, mode: ActionMode):
        if mode not in ACTION_MODES:
            raise ValueError(f"action_mode must be one of {ACTION_MODES}, got '{mode}'")
        self.mode, self.num_motors = mode, env.robot.num_motors
        self.agents = list(env.robot.branches)
        every = np.arange(self.num_motors)
        self.motor_index = {
            agent: every if mode == "global" else env.robot.motor_indices(agent)
            for agent in self.agents
        }
        self.size = {a: len(i) for a, i in self.motor_index.items()}
        self._agent_set = set(self.agents)
        # global: every agent adds to all motors; local: each adds into its own motors, so a
        # motor on several branches gets the sum of its owners' outputs
        self._targets = {a: None if mode == "global" else i for a, i in self.motor_index.items()}
        self.low = {a: env.action_low[i] for a, i in self.motor_index.items()}
        self.high = {a: env.action_high[i] for a, i in self.motor_index.items()}
        # each agent's own branch motors: where they sit in its action, and in the robot's
        branch = {a: env.robot.motor_indices(a) for a in self.agents}
        self._own = {
            a: (branch[a] if mode == "global" else np.arange(len(branch[a])), branch[a])
            for a in self.agents
        }

    def own_outputs(self, actions: Mapping[str, np.ndarray], batch: int) -> np.ndarray:
        """[N, n]: on each motor, its branch's own output (branches sharing no motor)."""
        own = np.zeros((batch, self.num_motors))
        for agent, (within, motors) in self._own.items():
            own[:, motors] = np.asarray(actions[agent])[:, within]
        return own

    def space(self, agent: str) -> gym.spaces.Box:
        return gym.spaces.Box(
            self.low[agent].astype(np.float32), self.high[agent].astype(np.float32)
        )

    def combine(self, actions: Mapping[str, np.ndarray], batch: int) -> np.ndarray:
        """Robot actions [N, n] from {agent: [N, m_i]}: summed (global) or scattered (local)."""
        if not isinstance(actions, Mapping):
            raise TypeError(
                f"the multi-agent env takes a dict of actions, one [N, m_i] array per agent "
                f"{self.agents}, got {type(actions).__name__}; robot actions [N, n] go to the "
                "batched env below it"
            )
        if actions.keys() != self._agent_set:
            missing = [a for a in self.agents if a not in actions]
            unknown = [a for a in actions if a not in self._agent_set]
            raise ValueError(
                f"actions must have one entry per agent {self.agents}; "
                f"missing {missing}, unknown {unknown}"
            )
        total = np.zeros((batch, self.num_motors))
        for agent, index in self._targets.items():
            action = np.asarray(actions[agent])
            if action.shape != (batch, self.size[agent]):
                raise ValueError(
                    f"action of agent '{agent}' must have shape {(batch, self.size[agent])}, "
                    f"got {action.shape}"
                )
            if index is None:
                total += action
            else:
                total[:, index] += action
        # one sum is the quick test; an overflowing sum of finite totals is no error
        if not math.isfinite(total.sum()) and not np.isfinite(total).all():
            bad = [a for a in self.agents if not np.isfinite(actions[a]).all()]
            if bad:
                raise ValueError(f"actions of agents {bad} contain NaN or inf")
            largest = {a: float(np.abs(actions[a]).max()) for a in self.agents}
            raise ValueError(
                "the sum of the agents' actions overflows; largest magnitudes: "
                + ", ".join(f"{a} {v:.3g}" for a, v in largest.items())
            )
        return total


class BatchedMultiAgentEnv:
    """A dict-of-agents view over a batched `LocomotionEnv` with a shared reward.

    Attributes:
        env: the underlying batched env (its malfunctions, terrain, physics...).
        agents, possible_agents: branch names.
        num_envs: N.
        robot: the `Robot`.
        layout: the global and per-branch observation layout.
        state_dim: size of the privileged state.
        observation_index: agent -> indices of its local observation in the global one.
    """

    def __init__(self, env: LocomotionEnv, action_mode: ActionMode = "global"):
        self.env, self.action_mode = env, action_mode
        self.num_envs, self.robot, self.layout = env.num_envs, env.robot, env.layout
        self.state_dim = env.state_dim
        self.actions = BranchActions(env, action_mode)
        self.possible_agents = list(self.actions.agents)
        self.agents = list(self.possible_agents)
        self.observation_index = env.layout.branch_index
        self._observation_spaces = {
            agent: gym.spaces.Box(-np.inf, np.inf, (len(index),), np.float32)
            for agent, index in self.observation_index.items()
        }
        self._action_spaces = {agent: self.actions.space(agent) for agent in self.agents}
        self.state_space = env.single_state_space

    def observation_space(self, agent: str) -> gym.spaces.Box:
        """One robot's local observation space of `agent`."""
        if agent not in self._observation_spaces:
            raise UnknownAgentError(agent, self.possible_agents)
        return self._observation_spaces[agent]

    def action_space(self, agent: str) -> gym.spaces.Box:
        """One robot's action space of `agent` (per-motor bounds)."""
        if agent not in self._action_spaces:
            raise UnknownAgentError(agent, self.possible_agents)
        return self._action_spaces[agent]

    def split(self, obs: np.ndarray) -> dict[str, np.ndarray]:
        """{agent: [N, d_i]} local observations from global observations [N, D]."""
        return {agent: obs[:, index] for agent, index in self.observation_index.items()}

    def merge(self, observations: Mapping[str, np.ndarray]) -> np.ndarray:
        """The global observation [N, D] (what a centralized actor sees); see
        `merge_observations`."""
        return merge_observations(observations, self.observation_index, self.env.layout.global_dim)

    def reset(self, seed: int | None = None, options: dict | None = None):
        """Returns ({agent: obs [N, d_i]}, {agent: info})."""
        obs, info = self.env.reset(seed=seed, options=options)
        return self.split(obs), {agent: info for agent in self.agents}

    def step(self, actions: Mapping[str, np.ndarray]):
        """Takes {agent: [N, m_i]}; returns five dicts keyed by agent: observations [N, d_i],
        rewards [N] (shared), terminations [N], truncations [N], infos (the env's step info,
        including the global `final_obs` rows of robots that were reset)."""
        obs, reward, terminated, truncated, info = self.step_robots(actions)
        return (
            self.split(obs),
            dict.fromkeys(self.agents, reward),
            dict.fromkeys(self.agents, terminated),
            dict.fromkeys(self.agents, truncated),
            dict.fromkeys(self.agents, info),
        )

    def step_robots(self, actions: Mapping[str, np.ndarray]):
        """Takes {agent: [N, m_i]}; returns the robots' step: (global observations [N, D],
        reward [N], terminated [N], truncated [N], info)."""
        combined = self.actions.combine(actions, self.num_envs)  # checks the actions first
        if self.env.config.last_action == "own":
            self.env.report_own_actions(self.actions.own_outputs(actions, self.num_envs))
        return self.env.step(combined)

    def state(self) -> np.ndarray:
        """Privileged state [N, state_dim] for centralized critics."""
        return self.env.state()

    def close(self) -> None:
        self.env.close()
