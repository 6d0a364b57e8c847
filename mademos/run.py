"""Using a finished (or running) run: `load_run`, evaluation, and per-agent policy export."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import torch

from mademos import checkpoint as checkpoints
from mademos.algos.actors import CentralizedActor
from mademos.algos.ppo import ActorCritic
from mademos.config import build
from mademos.envs.multiagent import BatchedMultiAgentEnv, merge_observations
from mademos.errors import MademosError
from mademos.policies import make_policy
from mademos.train_config import TrainConfig
from mademos.trainer import make_env


@dataclass
class LoadedRun:
    """A run loaded from its directory.

    Attributes:
        config: the run's resolved TrainConfig.
        make_env: make_env(num_envs, **env overrides) -> the run's BatchedMultiAgentEnv.
        policy: policy(obs_dict) -> actions [N, motors], deterministic (the action mean, with
            DEMOS masks applied).
        actor_critic: the networks and normalizers.
        checkpoint: the checkpoint's iteration and env steps.
    """

    config: TrainConfig
    make_env: Callable[..., BatchedMultiAgentEnv]
    policy: Callable[[Mapping[str, np.ndarray]], np.ndarray]
    actor_critic: ActorCritic
    checkpoint: dict[str, int]

    def agent_policy(self) -> Callable[[str, np.ndarray], np.ndarray]:
        """The branch policies as `policy(agent, obs) -> action` for one robot (numpy in, numpy
        out), each agent seeing only its own local observation; its action lives in the agent's
        action space of the run's action mode (all motors for demos, its own for mappo)."""
        actor = self.actor_critic.actor
        if isinstance(actor, CentralizedActor):
            raise MademosError(
                "a centralized ppo actor needs every agent's observation; "
                "it has no per-agent policy to export"
            )
        env = self.make_env(1)
        normalizer = self.actor_critic.obs_normalizer
        index = {a: torch.as_tensor(i) for a, i in env.observation_index.items()}
        env.close()

        def policy(agent: str, obs: np.ndarray) -> np.ndarray:
            if agent not in index:
                raise ValueError(f"unknown agent '{agent}'; agents: {list(index)}")
            local = torch.as_tensor(np.asarray(obs, dtype=np.float32).reshape(1, -1))
            i = index[agent]
            if local.shape[1] != len(i):
                raise ValueError(f"agent '{agent}' observes {len(i)} values, got {local.shape[1]}")
            full = torch.zeros(1, normalizer.mean.shape[0])
            full[:, i] = local
            with torch.no_grad():
                means = actor.agent_means(normalizer(full))  # only agent's own inputs matter
            return means[agent][0].numpy().astype(np.float64)

        return policy


def checkpoint_path(run_dir: Path, name: str) -> Path:
    folder = Path(run_dir) / "checkpoints"
    candidate = folder / (name if name.endswith(".pt") else f"{name}.pt")
    if not candidate.exists() and name.isdigit():
        candidate = folder / f"iter_{int(name):06d}.pt"
    return candidate


def load_run(run_dir: str | Path, checkpoint: str = "last") -> LoadedRun:
    """Loads a run directory: its config, an env factory and a deterministic policy.

    Args:
        run_dir: the directory `mademos train` wrote.
        checkpoint: `last`, an iteration number, or a checkpoint file name.
    """
    run_dir = Path(run_dir)
    if not (run_dir / "config.yaml").is_file():
        raise MademosError(f"{run_dir}: not a mademos run directory (no config.yaml)")
    path = checkpoint_path(run_dir, checkpoint)
    payload = checkpoints.load(path)
    with checkpoints.reading(path):
        config = build(TrainConfig, payload["config"], where=f"{path} config")

    def env_factory(num_envs: int = 1, **overrides: Any) -> BatchedMultiAgentEnv:
        return make_env(config, num_envs, **overrides)

    probe = env_factory(1)
    actor_critic = make_policy(config, probe)
    observation_index = dict(probe.observation_index)
    probe.close()
    with checkpoints.reading(path):
        actor_critic.load_state_dict(payload["policy"])
    actor_critic.eval()
    obs_dim = actor_critic.obs_normalizer.mean.shape[0]

    def policy(observations: Mapping[str, np.ndarray]) -> np.ndarray:
        merged = merge_observations(observations, observation_index, obs_dim)
        with torch.no_grad():
            obs = torch.as_tensor(merged, dtype=torch.float32)
            mean = actor_critic.actor(actor_critic.obs_normalizer(obs))
        return mean.numpy().astype(np.float64)

    info = {"iteration": int(payload["iteration"]), "env_steps": int(payload["env_steps"])}
    return LoadedRun(config, env_factory, policy, actor_critic, info)


def evaluate(
    run: LoadedRun,
    num_envs: int = 64,
    seconds: float | None = None,
    seed: int = 1,
    terrain_level: int | None = None,
    **env_overrides: Any,
) -> dict[str, float]:
    """Runs the deterministic policy for one episode (or `seconds`) on `num_envs` robots,
    started on the curriculum's starting rows or, with `terrain_level`, all on that row.

    Returns the mean forward velocity over the steps robots were up, the target velocity, the
    fraction of robots that reached the end without falling, and the mean return.
    """
    multi = run.make_env(num_envs, **env_overrides)
    env = multi.env  # robot-level actions: the policy already sums the agents' outputs
    try:
        options = None if terrain_level is None else {"terrain_level": terrain_level}
        try:
            obs, _ = env.reset(seed=seed, options=options)
        except ValueError as err:
            raise MademosError(f"env '{run.config.env}': {err}") from err
        steps = env.max_episode_steps if seconds is None else round(seconds / env.dt)
        fell = np.zeros(num_envs, dtype=bool)
        velocity, returns, alive_steps = np.zeros(num_envs), np.zeros(num_envs), np.zeros(num_envs)
        target = float(env.command[:, 0].mean())
        for _ in range(steps):
            obs, reward, terminated, _, info = env.step(run.policy(multi.split(obs)))
            alive = ~fell
            velocity += np.where(alive, info["forward_velocity"], 0.0)
            returns += np.where(alive, reward, 0.0)
            alive_steps += alive
            fell |= terminated
        return {
            "forward_velocity": float(velocity.sum() / max(alive_steps.sum(), 1.0)),
            "target_velocity": target,
            "survival_rate": float((~fell).mean()),
            "episode_return": float(returns.mean()),
        }
    finally:
        env.close()
