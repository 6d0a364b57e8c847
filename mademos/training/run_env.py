"""A run's env, built from its record: the one function that training, resuming, evaluation,
decoupling, robustness, transfer and export all build it with."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from mademos.algos.registry import algorithm
from mademos.config import build, merge, to_dict
from mademos.envs.config import EnvConfig
from mademos.envs.locomotion import LocomotionEnv
from mademos.envs.multiagent import BatchedMultiAgentEnv
from mademos.training.train_config import TrainConfig


def run_env(
    config: TrainConfig, num_envs: int | None = None, **overrides: Any
) -> BatchedMultiAgentEnv:
    """The run's multi-agent env: its recorded env config with nested `overrides` merged in
    (e.g. `terrain=None`, `sim={"nthread": 1}`), `num_envs` robots (default: the run's)."""
    env_config = config.env
    if overrides:
        merged = merge(to_dict(config.env), overrides)
        env_config = build(EnvConfig, merged, where=f"env '{config.env_name}'")
    env = LocomotionEnv(
        env_config,
        num_envs=num_envs or config.runner.num_envs,
        seed=config.runner.seed,
        name=Path(config.env_name).stem,
    )
    return BatchedMultiAgentEnv(env, algorithm(config.algo).action_mode)
