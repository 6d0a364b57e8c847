"""The trainer: learning on an easy env, what a run directory holds, repeatability,
precision and compilation, logging that fails."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import torch

from mademos.algos.torch_runtime import network_precision
from mademos.cli import main
from mademos.training import train_config
from mademos.training.loggers import wandb_settings
from mademos.training.run_env import run_env
from mademos.training.train_config import COMPILE_MIN_ITERATIONS
from mademos.training.trainer import Trainer, pick_device
from tests.training.runs import TIMING, config, rows

# CI-sized learning: 30 iterations of 64 robots (46k steps) with a fixed, larger learning
# rate; the paper-sized checks are the slow tier (tests/test_learning.py). This early the total
# reward sits near its clip at zero, so the task's own term is the signal.
FAST = {"ppo.desired_kl": 0.0, "ppo.learning_rate": 1e-3}


@pytest.fixture(scope="module")
def short_runs(tmp_path_factory):
    """short_runs(algo, demos_weight=None) -> the metrics rows of a CI-sized run, trained once
    per module."""
    cache: dict = {}

    def get(algo, demos_weight=None):
        if (algo, demos_weight) not in cache:
            extra = {} if demos_weight is None else {"demos.weight": demos_weight}
            run = tmp_path_factory.mktemp(f"{algo}-{demos_weight}") / "run"
            trainer = Trainer(config(algo, num_envs=64, iterations=30, **FAST, **extra), run)
            trainer.train()
            trainer.close()
            cache[algo, demos_weight] = rows(run)
        return cache[algo, demos_weight]

    return get


def early_and_late(metrics, columns, count=5):
    """Means of `columns` over the first and the last `count` iterations (NaN rows skipped)."""
    values = np.array([[float(r[c]) for c in columns] for r in metrics])
    return float(np.nanmean(values[:count])), float(np.nanmean(values[-count:]))


@pytest.mark.parametrize("algo", ["ppo", "demos", "mappo"])
def test_short_training_learns_to_walk_forward_and_falls_less(algo, short_runs):
    metrics = short_runs(algo)
    assert len(metrics) == 30
    early, late = early_and_late(metrics, ["reward/tracking_lin_vel"])
    assert late > 1.4 * early and late > 0.005
    early, late = early_and_late(metrics, ["forward_velocity"])
    assert late > early + 0.05 and late > 0.0
    early, late = early_and_late(metrics, ["fall_rate"])
    assert late < 0.9 and late < early


def test_the_demos_penalty_weakens_off_branch_connections_in_training(short_runs):
    penalized, free = short_runs("demos"), short_runs("demos", demos_weight=0.0)
    columns = [c for c in penalized[0] if c.startswith("connection/")]
    assert len(columns) == 12  # 4 branches, every ordered pair
    early, late = early_and_late(penalized, columns, count=3)
    _, late_free = early_and_late(free, columns, count=3)
    assert late < 0.8 * early
    # learning alone also moves C_ij / C_jj (the own outputs grow), but less
    assert late < 0.9 * late_free


def test_run_directory_contents(tmp_path):
    run = tmp_path / "run"
    trainer = Trainer(
        config("demos", iterations=3, **{"runner.save_interval": 1, "runner.keep_checkpoints": 2}),
        run,
    )
    trainer.train()
    trainer.close()
    assert (run / "config.yaml").is_file()
    assert sorted(p.name for p in (run / "checkpoints").iterdir()) == [
        "iter_000002.pt",
        "iter_000003.pt",
        "last.pt",
    ]
    assert (run / "plots" / "learning_curve.png").stat().st_size > 0
    assert (run / "plots" / "connection_strength.png").stat().st_size > 0
    metrics = rows(run)
    assert [r["iteration"] for r in metrics] == ["1", "2", "3"]
    for column in (
        "reward",
        "episode_length",
        "fall_rate",
        "steps_per_s",
        "loss/surrogate",
        "loss/decentralization",
        "loss/kl",
        "learning_rate",
        "reward/gait_pose",
        "reward/tracking_lin_vel",
        "connection/FL_leg->RR_leg",
    ):
        assert column in metrics[0], column
    assert "connection/FL_leg->FL_leg" not in metrics[0]
    assert main(["plot", str(run), str(run), "--out", str(tmp_path / "curves.png")]) == 0
    assert (tmp_path / "curves.png").stat().st_size > 0


def test_auto_device_is_the_gpu_when_one_is_present(monkeypatch):
    monkeypatch.setattr(torch.cuda, "is_available", lambda: True)
    assert pick_device("auto") == torch.device("cuda")
    assert pick_device("cpu") == torch.device("cpu")
    monkeypatch.setattr(torch.cuda, "is_available", lambda: False)
    assert pick_device("auto") == torch.device("cpu")


def flattened(state, prefix=""):
    """A nested state dict as {"part.key": value}."""
    flat = {}
    for key, value in state.items():
        if isinstance(value, dict) and key != "rng":
            flat.update(flattened(value, f"{prefix}{key}."))
        else:
            flat[f"{prefix}{key}"] = value
    return flat


def test_same_seed_same_run_bit_for_bit(tmp_path):
    # 0.3 s episodes: every robot resets in every iteration, so the env's generator, resets
    # and episode statistics are part of what must repeat
    short = {"env.episode_length_s": 0.3}
    results, trainers = [], []
    for name in ("a", "b"):
        trainer = Trainer(config("demos", iterations=2, **short), tmp_path / name)
        trainer.train()
        trainer.close()
        trainers.append(trainer)
        results.append(
            [{k: v for k, v in r.items() if k not in TIMING} for r in rows(trainer.run_dir)]
        )
    assert results[0] == results[1]
    assert all(float(row["episodes"]) > 0 for row in results[0])
    a, b = (t.actor_critic.state_dict() for t in trainers)
    assert all(torch.equal(a[name], b[name]) for name in a)
    states = [flattened(t.env.env.state_dict()) for t in trainers]
    assert states[0].keys() == states[1].keys()
    for key, value in states[0].items():
        np.testing.assert_array_equal(value, states[1][key], err_msg=key)
    other = Trainer(config("demos", iterations=1, **{**short, "runner.seed": 1}), tmp_path / "c")
    assert other.run_iteration()["reward"] != float(results[0][0]["reward"])
    other.close()


def test_a_trainer_handed_its_env_trains_as_one_that_builds_it(tmp_path):
    short = {"env.episode_length_s": 0.3}
    results = []
    for name in ("built", "handed"):
        run_config = config("mappo", iterations=2, **short)
        env = run_env(run_config) if name == "handed" else None
        trainer = Trainer(run_config, tmp_path / name, env=env)
        assert env is None or trainer.env is env
        trainer.train()  # one after the other: both draw their action noise from torch's seed
        trainer.close()
        results.append(
            [{k: v for k, v in r.items() if k not in TIMING} for r in rows(trainer.run_dir)]
        )
    assert results[0] == results[1]


def test_demos_logs_motor_strength_for_motors_on_several_branches(tmp_path):
    # the humanoid's legs both start at the pelvis; make the hip yaws shared by both legs
    branches = {
        "left_arm": ["left_shoulder_pitch", "left_shoulder_roll", "left_elbow"],
        "right_arm": ["right_shoulder_pitch", "right_shoulder_roll", "right_elbow"],
        "left_leg": [
            "left_hip_yaw",
            "right_hip_yaw",
            "left_hip_roll",
            "left_hip_pitch",
            "left_knee",
            "left_ankle_pitch",
        ],
        "right_leg": [
            "right_hip_yaw",
            "left_hip_yaw",
            "right_hip_roll",
            "right_hip_pitch",
            "right_knee",
            "right_ankle_pitch",
        ],
    }
    flags = {"runner.num_envs": 8, "runner.total_steps": 24 * 8, "runner.progress": False}
    cfg = train_config.resolve(
        "demos", "humanoid_flat", flags=flags, assignments={"env.branches": branches}
    )
    trainer = Trainer(cfg, tmp_path / "run")
    row = trainer.run_iteration()
    trainer.close()
    assert row["strength/left_leg->left_leg"] > 0
    assert "motor_strength/left_leg->right_hip_yaw" in row
    assert "motor_strength/left_arm->left_hip_yaw" in row
    assert not any(k.endswith("->left_knee") and k.startswith("motor_strength") for k in row)


@pytest.mark.parametrize("algo", ["ppo", "demos", "mappo"])
def test_bfloat16_networks_train_with_float32_losses(algo, tmp_path):
    trainer = Trainer(
        config(algo, iterations=2, **{"runner.precision": "bfloat16"}), tmp_path / "run"
    )
    before = [p.detach().clone() for p in trainer.actor_critic.parameters()]
    rows_ = [trainer.run_iteration() for _ in range(2)]
    trainer.close()
    assert trainer.bfloat16
    assert all(np.isfinite(r["loss/surrogate"]) and np.isfinite(r["loss/value"]) for r in rows_)
    assert all(p.dtype == torch.float32 for p in trainer.actor_critic.parameters())
    assert trainer.storage.means.dtype == trainer.storage.values.dtype == torch.float32
    assert any(
        not torch.equal(a, b)
        for a, b in zip(before, trainer.actor_critic.parameters(), strict=True)
    )


@pytest.mark.parametrize("algo", ["ppo", "demos", "mappo"])
def test_bfloat16_losses_and_gradients_are_close_to_float32(algo, tmp_path):
    trainer = Trainer(config(algo, iterations=1), tmp_path / "run")
    trainer.collector.collect()
    trainer.close()
    batch = next(trainer.storage.minibatches(4, 1, torch.Generator().manual_seed(0)))
    results = {}
    for bfloat16 in (False, True):
        trainer.actor_critic.zero_grad(set_to_none=True)
        with network_precision(trainer.device, bfloat16):
            terms = trainer.ppo.losses(batch)
        trainer.ppo.total_loss(terms).backward()
        grads = torch.cat([p.grad.flatten() for p in trainer.actor_critic.parameters()])
        results[bfloat16] = ({k: float(v.detach()) for k, v in terms.items()}, grads)
    (exact, exact_grads), (low, low_grads) = results[False], results[True]
    for name, value in exact.items():
        assert low[name] == pytest.approx(value, rel=0.05, abs=2e-3), name
    cosine = torch.nn.functional.cosine_similarity(exact_grads, low_grads, dim=0)
    assert cosine > 0.99
    assert float(low_grads.norm() / exact_grads.norm()) == pytest.approx(1.0, rel=0.05)


@pytest.mark.parametrize(("iterations", "compiled"), [(3, False), (COMPILE_MIN_ITERATIONS, True)])
def test_only_runs_long_enough_to_earn_back_compiling_are_compiled(iterations, compiled, tmp_path):
    trainer = Trainer(config("ppo", iterations=iterations), tmp_path / "run")
    trainer.close()
    assert trainer.ppo.minibatch_losses.compiled is compiled
    assert trainer.collector.act.compiled is compiled
    assert trainer.collector.rollout_values.compiled is compiled


def test_wandb_settings_leave_wandbs_own_environment_variables_to_it(monkeypatch, tmp_path):
    monkeypatch.setattr(Path, "home", lambda: tmp_path)  # no login here
    run = tmp_path / "run"
    assert wandb_settings({}, run) == {"project": "mademos", "mode": "offline", "dir": str(run)}
    assert wandb_settings({"WANDB_API_KEY": "k"}, run)["mode"] == "online"
    theirs = {"WANDB_MODE": "disabled", "WANDB_PROJECT": "mine", "WANDB_DIR": "/elsewhere"}
    assert wandb_settings(theirs, run) == {}
