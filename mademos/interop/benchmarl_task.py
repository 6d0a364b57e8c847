"""Every registered env as a BenchMARL task (the `[interop]` extra), over `TorchRLEnv`: the
batched robots are BenchMARL's vectorized env (num_envs robots in one MuJoCo rollout), one
group per branch agent, the privileged `state` for centralized critics (MAPPO), continuous
actions.

    from benchmarl.algorithms import MappoConfig
    from benchmarl.experiment import Experiment, ExperimentConfig
    from benchmarl.models.mlp import MlpConfig
    from mademos.interop.benchmarl_task import MademosTask

    task = MademosTask.HUMANOID_TERRAIN.get_task()   # or .get_task({"action_mode": "local"})
    Experiment(task, MappoConfig.get_from_yaml(), MlpConfig.get_from_yaml(), seed=0,
               config=ExperimentConfig.get_from_yaml()).run()

A task's config: `action_mode` (`global`: every agent over all motors, summed, as DEMOS and
PPO act; `local`: each agent over its branch's motors) and `overrides` (env config keys, as
`mademos.envs.make` takes them). BenchMARL's own task configs live in its package's YAML files;
these tasks need none, so `get_task()` without a config gives the defaults.
"""

from __future__ import annotations

import copy
from collections.abc import Callable
from typing import Any

import torch
from benchmarl.environments.common import Task, TaskClass
from torchrl.data import Composite
from torchrl.envs import EnvBase

from mademos.env_names import registered
from mademos.envs.multiagent import ACTION_MODES
from mademos.errors import ConfigError
from mademos.interop.torchrl_env import TorchRLEnv

DEFAULT_CONFIG: dict[str, Any] = {"action_mode": "global", "overrides": {}}


class MademosTaskClass(TaskClass):
    """One registered env (`name`, lower case) with `config` as above."""

    def __init__(self, name: str, config: dict[str, Any] | None):
        unknown = set(config or {}) - set(DEFAULT_CONFIG)
        if unknown:
            raise ConfigError(
                f"BenchMARL task {name.lower()}: unknown config keys {sorted(unknown)}; "
                f"expected {sorted(DEFAULT_CONFIG)}"
            )
        config = {**copy.deepcopy(DEFAULT_CONFIG), **(config or {})}
        if config["action_mode"] not in ACTION_MODES:
            raise ConfigError(
                f"BenchMARL task {name.lower()}: action_mode must be one of "
                f"{list(ACTION_MODES)}, got {config['action_mode']!r}"
            )
        super().__init__(name, config)

    def get_env_fun(
        self, num_envs: int, continuous_actions: bool, seed: int | None, device: Any
    ) -> Callable[[], EnvBase]:
        if torch.device(device).type != "cpu":
            raise ConfigError(f"mademos envs simulate on the CPU; sampling_device was {device}")
        name, config = self.name.lower(), copy.deepcopy(self.config)
        return lambda: TorchRLEnv(
            name, num_envs, config["action_mode"], seed=seed, **config["overrides"]
        )

    def supports_continuous_actions(self) -> bool:
        return True

    def supports_discrete_actions(self) -> bool:
        return False

    def max_steps(self, env: EnvBase) -> int:
        return int(env.env.env.max_episode_steps)

    def has_render(self, env: EnvBase) -> bool:
        return False

    def group_map(self, env: EnvBase) -> dict[str, list[str]]:
        return {agent: [agent] for agent in env.agents}

    def observation_spec(self, env: EnvBase) -> Composite:
        spec = env.full_observation_spec_unbatched.clone()
        del spec["state"]
        return spec

    def info_spec(self, env: EnvBase) -> Composite | None:
        return None

    def state_spec(self, env: EnvBase) -> Composite | None:
        return Composite(state=env.full_observation_spec_unbatched["state"].clone())

    def action_spec(self, env: EnvBase) -> Composite:
        return env.full_action_spec_unbatched

    def action_mask_spec(self, env: EnvBase) -> Composite | None:
        return None

    @staticmethod
    def env_name() -> str:
        return "mademos"


class _MademosTasks(Task):
    @staticmethod
    def associated_class() -> type[TaskClass]:
        return MademosTaskClass

    def get_task(self, config: dict[str, Any] | None = None) -> TaskClass:
        return MademosTaskClass(self.name, config)


MademosTask = _MademosTasks("MademosTask", [name.upper() for name in registered()])
MademosTask.__doc__ = "The envs registered when this module was imported, as BenchMARL tasks."
