"""Ctrl-C and SIGTERM: a run stops at an iteration boundary and resumes exactly."""

from __future__ import annotations

import csv
import os
import signal

import pytest
import torch

from mademos.cli import main
from mademos.training import train_config
from mademos.training.checkpoint import load
from mademos.training.collector import RolloutCollector
from mademos.training.stop_signals import StopRequest
from mademos.training.trainer import Trainer

TIMING = {"steps_per_s", "collect_s", "update_s"}
# 0.3 s episodes: every robot's episode ends in every iteration (24 steps of 0.02 s), so
# episode statistics, resets and the env's random generator all take part in the comparison
SHORT_EPISODES = {"env.episode_length_s": 0.3, "runner.save_interval": 50}
ITERATIONS = 4


def config(algo="demos"):
    flags = {
        "runner.num_envs": 16,
        "runner.total_steps": 24 * 16 * ITERATIONS,
        "runner.progress": False,
    }
    return train_config.resolve(
        algo, "quadruped_terrain", flags=flags, assignments=dict(SHORT_EPISODES)
    )


def metrics(run_dir):
    with open(run_dir / "metrics.csv", newline="") as handle:
        return [{k: v for k, v in row.items() if k not in TIMING} for row in csv.DictReader(handle)]


def uninterrupted(run_dir, algo="demos"):
    trainer = Trainer(config(algo), run_dir)
    trainer.train()
    trainer.close()
    return metrics(run_dir)


def assert_same_parameters(run_a, run_b):
    a = load(run_a / "checkpoints" / "last.pt")
    b = load(run_b / "checkpoints" / "last.pt")
    for name, tensor in a["policy"].items():
        assert torch.equal(tensor, b["policy"][name]), name
    assert (a["env"]["sim"]["state"] == b["env"]["sim"]["state"]).all()


def signal_after(calls: int, number=signal.SIGINT):
    """A wrapper factory: the wrapped function sends `number` to this process on call `calls`."""
    count = {"n": 0}

    def wrap(function):
        def wrapped(*args, **kwargs):
            count["n"] += 1
            if count["n"] == calls:
                os.kill(os.getpid(), number)
            return function(*args, **kwargs)

        return wrapped

    return wrap


@pytest.mark.parametrize("where", ["rollout", "update"])
def test_a_signal_mid_iteration_stops_at_its_end_and_resume_is_exact(where, tmp_path):
    expected = uninterrupted(tmp_path / "reference")
    assert all(float(row["episodes"]) > 0 for row in expected)

    run = tmp_path / "run"
    trainer = Trainer(config(), run)
    if where == "rollout":  # step 10 of iteration 2's 24
        trainer.collector._rollout_step = signal_after(24 + 10)(trainer.collector._rollout_step)
    else:  # minibatch 7 of iteration 2's 20
        trainer.ppo.minibatch_losses = signal_after(20 + 7)(trainer.ppo.minibatch_losses)
    trainer.train()
    trainer.close()
    assert trainer.stopped
    assert load(run / "checkpoints" / "last.pt")["iteration"] == 2
    assert len(metrics(run)) == 2

    resumed = Trainer(trainer.config, run, resume=True)
    resumed.train()
    resumed.close()
    assert not resumed.stopped
    assert metrics(run) == expected
    assert_same_parameters(run, tmp_path / "reference")


def test_sigterm_through_the_cli_exits_130_and_resume_is_exact(tmp_path, monkeypatch, capsys):
    args = [
        "--algo",
        "ppo",
        "--env",
        "quadruped_terrain",
        "--num-envs",
        "16",
        "--steps",
        str(24 * 16 * ITERATIONS),
        *[f"--set={k}={v}" for k, v in {**SHORT_EPISODES, "runner.progress": False}.items()],
    ]
    reference, run = tmp_path / "reference", tmp_path / "run"
    assert main(["train", *args, "--run-dir", str(reference)]) == 0
    step = RolloutCollector._rollout_step
    monkeypatch.setattr(
        RolloutCollector, "_rollout_step", signal_after(24 * 2 + 5, signal.SIGTERM)(step)
    )
    with pytest.raises(SystemExit) as stopped:
        main(["train", *args, "--run-dir", str(run)])
    assert stopped.value.code == 130
    assert f"stopped at iteration 3 with a checkpoint; continue with --resume {run}" in (
        capsys.readouterr().err
    )
    monkeypatch.setattr(RolloutCollector, "_rollout_step", step)
    assert main(["train", "--resume", str(run)]) == 0
    assert metrics(run) == metrics(reference)
    assert_same_parameters(run, reference)


def test_a_second_signal_stops_at_once():
    before = signal.getsignal(signal.SIGINT)
    with StopRequest() as stop:
        os.kill(os.getpid(), signal.SIGINT)
        assert stop.requested and stop.signal_name == "SIGINT"
        with pytest.raises(KeyboardInterrupt):
            os.kill(os.getpid(), signal.SIGTERM)
    assert signal.getsignal(signal.SIGINT) is before  # the handlers are put back


def test_a_run_killed_before_its_first_iteration_resumes(tmp_path):
    run = tmp_path / "run"
    Trainer(config("ppo"), run).close()  # killed right after starting
    assert load(run / "checkpoints" / "last.pt")["iteration"] == 0
    assert main(["train", "--resume", str(run)]) == 0
    assert [row["iteration"] for row in metrics(run)] == ["1", "2", "3", "4"]


def test_a_run_killed_before_its_first_checkpoint_starts_again_in_place(tmp_path, capsys):
    run = tmp_path / "run"
    Trainer(config("ppo"), run).close()
    for leftover in (run / "checkpoints").iterdir():  # as if killed while building the env
        leftover.unlink()
    assert main(["train", "--run-dir", str(run)]) == 2
    assert "is not empty; use --resume" in capsys.readouterr().err
    assert main(["train", "--resume", str(run)]) == 0
    assert "stopped before its first checkpoint; starting it again" in capsys.readouterr().err
    assert [row["iteration"] for row in metrics(run)] == ["1", "2", "3", "4"]
