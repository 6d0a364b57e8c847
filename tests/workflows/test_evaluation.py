"""Evaluating a loaded run (mademos.workflows.evaluation, `mademos eval`): the checkpoint, a
terrain row, episodes, broken motors and the return by term."""

from __future__ import annotations

import json

import numpy as np
import pytest

from mademos import MademosError
from mademos.cli import main
from mademos.envs.locomotion import LocomotionEnv
from mademos.loaded_run import load_run
from mademos.training import train_config
from mademos.training.trainer import Trainer
from mademos.workflows.evaluation import evaluate
from tests.conftest import FLOAT32


def test_evaluating_a_flat_run_on_a_terrain_row_fails_clearly(finished_run, capsys):
    run = finished_run("ppo")
    with pytest.raises(MademosError, match="env 'quadruped_flat': terrain_level needs"):
        evaluate(load_run(run), num_envs=2, seconds=0.1, terrain_level=1)
    assert main(["eval", str(run), "--num-envs", "2", "--terrain-level", "1"]) == 2
    assert "terrain curriculum" in capsys.readouterr().err


def test_eval_reports_the_chosen_checkpoint_as_json(finished_run, capsys):
    run = finished_run("ppo")
    assert main(["eval", str(run), "--checkpoint", "0", "--num-envs", "2", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["iteration"] == 0 and report["env_steps"] == 0
    assert report["env"] == "quadruped_flat" and report["num_envs"] == 2 and report["seed"] == 1
    assert 0.0 <= report["survival_rate"] <= 1.0 and report["target_velocity"] == 0.6
    assert main(["eval", str(run), "--checkpoint", "7", "--num-envs", "2"]) == 2
    assert "iter_000007.pt: no such checkpoint" in capsys.readouterr().err
    assert main(["eval", str(run.parent / "missing")]) == 2
    assert "not a mademos run directory" in capsys.readouterr().err


def test_eval_on_a_terrain_row_starts_every_robot_there(tmp_path, capsys, monkeypatch):
    cfg = train_config.resolve(
        "ppo",
        "quadruped_terrain",
        flags={"runner.num_envs": 4, "runner.total_steps": 96, "runner.progress": False},
        assignments=FLOAT32,
    )
    trainer = Trainer(cfg, tmp_path / "run")
    trainer.train()
    trainer.close()
    levels = []
    reset = LocomotionEnv.reset

    def recording_reset(env, seed=None, options=None):
        result = reset(env, seed=seed, options=options)
        levels.append(env.curriculum.levels.copy())
        return result

    monkeypatch.setattr(LocomotionEnv, "reset", recording_reset)
    args = ["eval", str(tmp_path / "run"), "--num-envs", "3", "--json", "--terrain-level"]
    assert main([*args, "4"]) == 0
    assert json.loads(capsys.readouterr().out)["terrain_level"] == 4
    np.testing.assert_array_equal(levels[-1], 4)
    assert main([*args, "99"]) == 2
    assert "terrain_level must be in 0..9, got 99" in capsys.readouterr().err


def test_evaluation_over_episodes_with_a_broken_motor(finished_run):
    run = load_run(finished_run("demos"))
    stuck = [{"kind": "stuck", "motors": ["FL_calf_joint"], "level": 0.4}]
    one = evaluate(run, num_envs=4, seconds=1.0, episodes=1)
    two = evaluate(run, num_envs=4, seconds=1.0, episodes=2)
    broken = evaluate(run, num_envs=4, seconds=1.0, episodes=2, malfunctions=stuck)
    assert two["episode_return"] != one["episode_return"]  # the second episode counts
    assert broken["episode_return"] != two["episode_return"]
    assert all(broken[f"{k}_ci95"] >= 0 for k in ("forward_velocity", "survival_rate"))


def test_the_return_by_term_adds_up_to_the_return(finished_run):
    run = load_run(finished_run("ppo"))
    unclipped = {"rewards": {"only_positive": False}}  # clipping would break the sum
    measured = evaluate(run, num_envs=4, seconds=1.0, by_term=True, **unclipped)
    by_term = {k: v for k, v in measured.items() if k.startswith("return_")}
    assert sorted(by_term) == sorted(
        f"return_{name}" for name in run.make_env(1, view="robots").reward_names
    )
    assert sum(by_term.values()) == pytest.approx(measured["episode_return"], rel=1e-9)
    assert measured["return_tracking_lin_vel"] > 0 > measured["return_torques"]
    assert "return_torques" not in evaluate(run, num_envs=4, seconds=1.0)


def test_eval_cli_breaks_a_motor_and_reports_it(finished_run, capsys):
    run = str(finished_run("demos"))
    args = ["eval", run, "--num-envs", "2", "--episodes", "2", "--json"]
    broken = ["--malfunction", "noise", "--branch", "FL_leg", "--level", "0.2"]
    assert main([*args, *broken]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["malfunction"] == {
        "kind": "noise",
        "motors": [],
        "branch": "FL_leg",
        "level": 0.2,
    }
    assert report["episodes"] == 2


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--motor", "FL_calf_joint"], "describe a --malfunction"),
        (["--malfunction", "stuck", "--level", "0.1"], "needs --motor or --branch"),
        (["--malfunction", "stuck", "--motor", "FL_calf_joint"], "needs --level"),
        (
            ["--malfunction", "stuck", "--motor", "FL_elbow", "--level", "0.1"],
            "unknown motor 'FL_elbow'",
        ),
        (
            ["--malfunction", "stuck", "--motor", "FL_calf_joint", "--level", "9"],
            "outside its range",
        ),
    ],
)
def test_eval_cli_bad_malfunctions_are_one_clear_line(finished_run, extra, message, capsys):
    assert main(["eval", str(finished_run("demos")), "--num-envs", "2", *extra]) == 2
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1
