"""`mademos decouple`: measure a DEMOS run's connection strengths on fresh deterministic
rollouts of its final policy, cut the weak connections, and write the decoupled policy into
the run (`checkpoints/decoupled.pt`, `decoupling.json`, `plots/decoupling.png`).

Shapes: N robots, b branches, n motors.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import torch

from mademos.algos.acceleration import torch_threads
from mademos.algos.decoupling import decouple, subset_names
from mademos.algos.demos import ConnectionMeter, relative_strength
from mademos.algos.registry import algorithm
from mademos.errors import MademosError
from mademos.run import POLICY_THREADS, LoadedRun, load_run
from mademos.training import checkpoint as checkpoints
from mademos.training.atomic import atomic_open
from mademos.training.plots import decoupling_heatmap
from mademos.training.run_dir import DECOUPLED, RunDir


@dataclass
class Measurement:
    """C [b, b] and S [b, n] of a policy over its deterministic rollouts, and the n motors'
    names."""

    strength: torch.Tensor
    motor: torch.Tensor
    motors: list[str]


def measure_connections(
    run: LoadedRun, num_envs: int = 64, steps: int | None = None, seed: int = 1
) -> Measurement:
    """Runs the run's deterministic policy (its mask applied) on `num_envs` robots of its own
    env for `steps` control steps (default: one episode) and measures C and S over every
    step, as in training but without exploration noise."""
    actor, normalizer = run.actor_critic.actor, run.actor_critic.obs_normalizer
    meter = ConnectionMeter(actor.branch_motors, run.config.ppo.demos_p)
    env = run.make_env(num_envs)  # the multi-agent view: each agent acts on every motor
    motors = list(env.robot.motors)
    try:
        obs, _ = env.reset(seed=seed)
        for _ in range(steps or env.env.max_episode_steps):
            with torch.no_grad(), torch_threads(POLICY_THREADS):
                outputs = actor.branch_outputs(normalizer(torch.as_tensor(env.merge(obs))))
                meter.add(*meter.measure(outputs))
            actions = {a: outputs[:, i].double().numpy() for i, a in enumerate(env.agents)}
            obs, *_ = env.step(actions)
    finally:
        env.close()
    return Measurement(meter.strength(), meter.motor(), motors)


def decouple_run(
    run_dir: str | Path,
    eta: float | None = None,
    eta_motor: float | None = None,
    num_envs: int = 64,
    steps: int | None = None,
    seed: int = 1,
) -> dict[str, Any]:
    """Decouples the run's last checkpoint and writes the result into the run; returns the
    record (also saved as decoupling.json and inside the decoupled checkpoint).

    Args:
        eta: the branch-level threshold on C_ij / C_jj (default: the run's
            `connection_threshold`, the paper's 0.04).
        eta_motor: the motor-level threshold on S_im / S_m for motors on several branches
            (None: no motor-level rule).
    """
    files = RunDir(run_dir)
    run = load_run(run_dir)
    if not algorithm(run.config.algo).measures_connections:
        raise MademosError(
            f"decouple {files.path}: a {run.config.algo} run has no connections between "
            "branches to cut; decoupling needs a demos run"
        )
    eta = run.config.connection_threshold if eta is None else eta
    if eta < 0 or (eta_motor is not None and eta_motor < 0):
        raise MademosError(f"decouple: thresholds must be >= 0, got eta {eta}, motor {eta_motor}")
    measured = measure_connections(run, num_envs, steps, seed)
    actor = run.actor_critic.actor
    relative = relative_strength(measured.strength)
    result = decouple(
        relative, actor.branch_motors, eta, measured.motor, eta_motor, mask=actor.mask
    )
    agents, motors = actor.agents, measured.motors
    record = {
        "eta": eta,
        "eta_motor": eta_motor,
        "num_envs": num_envs,
        "steps": steps,
        "seed": seed,
        "iteration": run.checkpoint["iteration"],
        "env_steps": run.checkpoint["env_steps"],
        "branches": list(agents),
        "relative_strength": relative.tolist(),
        "strength": measured.strength.tolist(),
        "removed": [[agents[i], agents[j]] for i, j in result.removed],
        "removed_motors": [[agents[i], motors[m]] for i, m in result.removed_motors],
        "subsets": subset_names(result.subsets, agents),
        "mask": result.mask.tolist(),
    }
    payload = checkpoints.load(files.checkpoint("last"))
    payload["policy"]["actor.mask"] = result.mask.clone()
    payload["decoupling"] = record
    checkpoints.save_atomic(payload, files.checkpoint(DECOUPLED))
    with atomic_open(files.decoupling_path) as handle:
        json.dump(record, handle, indent=2)
    decoupling_heatmap(
        np.asarray(record["relative_strength"]),
        result.mask.numpy(),
        actor.branch_motors.numpy(),
        agents,
        eta,
        files.plot("decoupling.png"),
    )
    return record
