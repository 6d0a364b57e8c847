"""Resuming a run: it continues exactly, refuses what does not fit, and a run killed at any
point (mid-iteration, mid-write) keeps a usable checkpoint."""

from __future__ import annotations

import csv
import shutil

import pytest
import torch

from mademos import MademosError
from mademos.cli import main
from mademos.training.checkpoint import load, save_atomic
from mademos.training.trainer import Trainer
from tests.training.runs import TIMING, config, copied_run, rows


def test_resume_gives_the_same_next_iteration(tmp_path):
    run = tmp_path / "run"
    cfg = config("demos", iterations=3, **{"runner.save_interval": 2})
    first = Trainer(cfg, run)
    for _ in range(2):
        first.run_iteration()
    first.save()
    shutil.copytree(run, tmp_path / "stopped")
    expected = first.run_iteration()
    expected_params = [p.detach().clone() for p in first.actor_critic.parameters()]
    first.close()

    resumed = Trainer(cfg, tmp_path / "stopped", resume=True)
    assert resumed.iteration == 2
    got = resumed.run_iteration()
    for key in expected.keys() - TIMING:
        assert got[key] == pytest.approx(expected[key], nan_ok=True), key
    for a, b in zip(expected_params, resumed.actor_critic.parameters(), strict=True):
        assert torch.equal(a, b)
    resumed.close()


def test_resume_drops_metrics_written_after_the_checkpoint(tmp_path):
    run = tmp_path / "run"
    trainer = Trainer(config("ppo", iterations=3, **{"runner.save_interval": 2}), run)
    for _ in range(2):
        trainer.run_iteration()
    trainer.save()
    trainer.run_iteration()  # logged, but the run "dies" before the next checkpoint
    trainer.close()
    assert len(rows(run)) == 3
    resumed = Trainer(trainer.config, run, resume=True)
    resumed.train()
    resumed.close()
    assert [r["iteration"] for r in rows(run)] == ["1", "2", "3"]


def test_resume_directory_from_another_env_is_refused(finished_run, capsys):
    run = finished_run("ppo")
    assert main(["train", "--resume", str(run), "--env", "humanoid_flat"]) == 2
    assert "is a quadruped_flat run" in capsys.readouterr().err


def test_an_exception_mid_run_keeps_the_last_boundary_checkpoint(tmp_path, monkeypatch):
    run = tmp_path / "run"
    trainer = Trainer(config("ppo", iterations=5, **{"runner.save_interval": 2}), run)
    original = trainer.run_iteration

    def fails():
        if trainer.iteration == 3:
            raise KeyboardInterrupt  # raised by code, not a signal: nothing half-done is saved
        return original()

    monkeypatch.setattr(trainer, "run_iteration", fails)
    with pytest.raises(KeyboardInterrupt):
        trainer.train()
    trainer.close()
    assert load(run / "checkpoints" / "last.pt")["iteration"] == 2
    resumed = Trainer(trainer.config, run, resume=True)
    resumed.train()
    resumed.close()
    assert [r["iteration"] for r in rows(run)] == ["1", "2", "3", "4", "5"]


def test_resume_keeps_metrics_whole_when_killed_while_rewriting_them(tmp_path, monkeypatch):
    run = tmp_path / "run"
    trainer = Trainer(config("ppo", iterations=3, **{"runner.save_interval": 2}), run)
    trainer.train()
    trainer.close()
    before = (run / "metrics.csv").read_text()

    def killed(self, rows):
        raise OSError("killed")

    monkeypatch.setattr(csv.DictWriter, "writerows", killed)
    with pytest.raises(OSError, match="killed"):
        Trainer(trainer.config, run, resume=True)
    assert (run / "metrics.csv").read_text() == before


@pytest.mark.parametrize(
    ("change", "message", "evaluable"),
    [
        (lambda p: p.pop("optimizer"), "the checkpoint has no entry 'optimizer'", True),
        (
            lambda p: p["policy"].update({next(iter(p["policy"])): torch.zeros(3, 3)}),
            "the checkpoint does not fit this run: Error(s) in loading state_dict",
            False,
        ),
    ],
)
def test_a_damaged_checkpoint_is_one_clear_line(
    change, message, evaluable, finished_run, tmp_path, capsys
):
    run = copied_run(finished_run, "demos", tmp_path)
    payload = load(run / "checkpoints" / "last.pt")
    change(payload)
    save_atomic(payload, run / "checkpoints" / "last.pt")
    assert main(["train", "--resume", str(run)]) == 2
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1
    assert main(["eval", str(run), "--num-envs", "2"]) == (0 if evaluable else 2)
    if not evaluable:  # evaluation needs the policy, not the optimizer
        assert message in capsys.readouterr().err


def test_resume_with_another_number_of_robots_is_refused(finished_run, capsys):
    run = finished_run("ppo")
    assert main(["train", "--resume", str(run), "--num-envs", "4"]) == 2
    assert "resumes with the 16 robots it was started with" in capsys.readouterr().err


def test_a_write_killed_midway_leaves_the_last_checkpoint_usable(tmp_path, monkeypatch):
    run = tmp_path / "run"
    trainer = Trainer(config("ppo", iterations=2), run)
    trainer.run_iteration()
    trainer.save()
    trainer.run_iteration()

    def dies_midway(obj, handle, *args, **kwargs):
        handle.write(b"partial")
        raise OSError("killed")

    monkeypatch.setattr(torch, "save", dies_midway)
    with pytest.raises(OSError, match="killed"):
        trainer.save()
    trainer.close()
    assert load(run / "checkpoints" / "last.pt")["iteration"] == 1


def test_checkpoints_are_loaded_safely(tmp_path):
    bad = tmp_path / "broken.pt"
    bad.write_bytes(b"not a checkpoint")
    with pytest.raises(MademosError, match="not a readable mademos checkpoint"):
        load(bad)
    with pytest.raises(MademosError, match="no such checkpoint"):
        load(tmp_path / "missing.pt")
