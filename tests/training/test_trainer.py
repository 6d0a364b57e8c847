"""The trainer: learning on an easy env, run directories, resume, load_run, bad configs."""

from __future__ import annotations

import csv
import json
import shutil
from pathlib import Path

import numpy as np
import pytest
import torch

from mademos import ConfigError, MademosError
from mademos.algos.acceleration import network_precision
from mademos.cli import main
from mademos.config import build, load_yaml
from mademos.envs.locomotion import LocomotionEnv
from mademos.run import evaluate, load_run
from mademos.training import train_config
from mademos.training.checkpoint import load, save_atomic
from mademos.training.train_config import COMPILE_MIN_ITERATIONS
from mademos.training.trainer import Trainer, pick_device
from tests.conftest import FLOAT32

EASY = {"env.episode_length_s": 5.0}
TIMING = {"steps_per_s", "collect_s", "update_s"}


def config(algo, num_envs=16, iterations=2, **assignments):
    steps = 24 * num_envs * iterations
    flags = {"runner.num_envs": num_envs, "runner.total_steps": steps, "runner.progress": False}
    return train_config.resolve(
        algo, "quadruped_flat", flags=flags, assignments={**FLOAT32, **EASY, **assignments}
    )


def copied_run(finished_run, algo, tmp_path):
    """A copy of the session's finished `algo` run that this test may change."""
    return Path(shutil.copytree(finished_run(algo), tmp_path / "run"))


def rows(run_dir):
    with open(run_dir / "metrics.csv", newline="") as handle:
        return list(csv.DictReader(handle))


# CI-sized learning: 30 iterations of 64 robots (46k steps) with a fixed, larger learning
# rate; the paper-sized checks are the slow tier (tests/test_learning.py). This early the total
# reward sits near its clip at zero, so the task's own term is the signal.
FAST = {"ppo.desired_kl": 0.0, "ppo.learning_rate": 1e-3}


@pytest.fixture(scope="module")
def short_runs(tmp_path_factory):
    """short_runs(algo, demos_lambda=None) -> the metrics rows of a CI-sized run, trained once
    per module."""
    cache: dict = {}

    def get(algo, demos_lambda=None):
        if (algo, demos_lambda) not in cache:
            extra = {} if demos_lambda is None else {"ppo.demos_lambda": demos_lambda}
            run = tmp_path_factory.mktemp(f"{algo}-{demos_lambda}") / "run"
            trainer = Trainer(config(algo, num_envs=64, iterations=30, **FAST, **extra), run)
            trainer.train()
            trainer.close()
            cache[algo, demos_lambda] = rows(run)
        return cache[algo, demos_lambda]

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
    penalized, free = short_runs("demos"), short_runs("demos", demos_lambda=0.0)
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


def test_load_run_gives_the_trained_actor_and_honours_each_mask_entry(tmp_path):
    trainer = Trainer(config("demos", iterations=1), tmp_path / "run")
    trainer.train()
    trainer.close()
    loaded = load_run(tmp_path / "run")
    assert loaded.config == trainer.config
    assert loaded.checkpoint == {"iteration": 1, "env_steps": 384}
    env = loaded.make_env(3, view="robots")
    obs, _ = env.reset(seed=0)
    env.close()
    merged = torch.as_tensor(obs)
    with torch.no_grad():
        normalized = trainer.actor_critic.obs_normalizer(merged)
        expected = trainer.actor_critic.actor(normalized).numpy()
        outputs = trainer.actor_critic.actor.branch_outputs(normalized).numpy()  # [3, branches, 12]
    actions = loaded.policy(obs)
    np.testing.assert_allclose(actions, expected, rtol=1e-6, atol=1e-6)
    loaded.actor_critic.actor.mask[1, 5] = 0.0  # cut branch 1's output to motor 5
    cut = loaded.policy(obs)
    np.testing.assert_allclose(actions[:, 5] - cut[:, 5], outputs[:, 1, 5], rtol=1e-5, atol=1e-6)
    others = np.arange(12) != 5
    np.testing.assert_array_equal(cut[:, others], actions[:, others])


def test_evaluating_a_flat_run_on_a_terrain_row_fails_clearly(finished_run, capsys):
    run = finished_run("ppo")
    with pytest.raises(MademosError, match="env 'quadruped_flat': terrain_level needs"):
        evaluate(load_run(run), num_envs=2, seconds=0.1, terrain_level=1)
    assert main(["eval", str(run), "--num-envs", "2", "--terrain-level", "1"]) == 2
    assert "terrain curriculum" in capsys.readouterr().err


def test_exported_agent_policy_uses_only_its_own_observation(finished_run):
    run = finished_run("mappo")
    loaded = load_run(run)
    policy = loaded.agent_policy()
    env = loaded.make_env(2)
    obs, _ = env.reset(seed=0)
    joint = loaded.policy(obs)
    for agent in env.agents:
        action = policy(agent, obs[agent][0])
        assert action.shape == (3,)
        np.testing.assert_allclose(action, joint[agent][0], atol=1e-5)
    with pytest.raises(ValueError, match="unknown agent"):
        policy("tail", obs["FL_leg"][0])
    env.close()


@pytest.mark.parametrize("algo", ["demos", "ppo", "mappo"])
def test_the_policy_answers_each_env_view_in_its_own_form(algo, finished_run):
    run = load_run(finished_run(algo))
    agents_env, robots_env = run.make_env(3), run.make_env(3, view="robots")
    single = run.parallel_env()
    obs, _ = agents_env.reset(seed=0)
    global_obs, _ = robots_env.reset(seed=0)
    one, _ = single.reset(seed=0)
    actions = run.policy(obs)
    assert {a: v.shape for a, v in actions.items()} == {
        a: (3, agents_env.action_space(a).shape[0]) for a in agents_env.agents
    }
    robot_actions = run.policy(global_obs)
    np.testing.assert_allclose(
        agents_env.actions.combine(actions, 3), robot_actions, rtol=1e-5, atol=1e-6
    )
    single_actions = run.policy(one)
    assert all(single_actions[a].shape == single.action_space(a).shape for a in single.agents)
    single.step(single_actions)
    agents_env.step(actions)
    robots_env.step(robot_actions)
    with pytest.raises(ValueError, match="one observation per agent"):
        run.policy({"FL_leg": obs["FL_leg"]})
    with pytest.raises(ValueError, match=r"global observations of shape \[N, 41\]"):
        run.policy(global_obs[:, :5])
    with pytest.raises(ValueError, match="view must be"):
        run.make_env(1, view="robot")
    for env in (agents_env, robots_env, single):
        env.close()


def test_wrong_action_types_are_one_clear_error(finished_run):
    run = load_run(finished_run("demos"))
    agents_env, robots_env, single = run.make_env(2), run.make_env(2, "robots"), run.parallel_env()
    agents_env.reset(seed=0)
    robots_env.reset(seed=0)
    single.reset(seed=0)
    with pytest.raises(TypeError, match="the multi-agent env takes a dict of actions"):
        agents_env.step(np.zeros((2, 12)))
    with pytest.raises(TypeError, match=r"takes robot actions as one array of shape \(2, 12\)"):
        robots_env.step({"FL_leg": np.zeros((2, 12))})
    with pytest.raises(TypeError, match="step takes a dict of actions, one per agent"):
        single.step(np.zeros(12))
    for env in (agents_env, robots_env, single):
        env.close()


def test_checkpoints_are_loaded_safely(tmp_path):
    bad = tmp_path / "broken.pt"
    bad.write_bytes(b"not a checkpoint")
    with pytest.raises(MademosError, match="not a readable mademos checkpoint"):
        load(bad)
    with pytest.raises(MademosError, match="no such checkpoint"):
        load(tmp_path / "missing.pt")


def test_a_failing_logger_never_stops_training(tmp_path, monkeypatch):
    wandb = pytest.importorskip("wandb")

    def broken(*args, **kwargs):
        raise RuntimeError("no network")

    monkeypatch.setattr(wandb, "init", broken)
    with pytest.warns(UserWarning, match="wandb logging switched off"):
        trainer = Trainer(config("ppo", iterations=1, **{"runner.logger": "wandb"}), tmp_path / "r")
    trainer.train()
    trainer.close()
    assert len(rows(tmp_path / "r")) == 1


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--algo", "sac"], "invalid choice: 'sac'"),
        (["--env", "hexapod_flat"], "unknown env 'hexapod_flat'"),
        (["--set", "ppo.learning_rate=-1e-3"], "learning_rate must be positive"),
        (["--set", "ppo.lerning_rate=1e-3"], "unknown key 'lerning_rate'"),
        (["--set", "env.sim.substeps=0"], "substeps"),
        (["--set", "env_config.terrain.min_step=0.02"], "unknown key 'env_config'"),
        (["--set", "env=quadruped_flat"], "config.env: expected a mapping of env settings"),
        (["--set", "env.terrain.min_step=0.5"], "need 0 <= min_step <= max_step"),
        (["--set", "runner.precision=float16"], "precision must be one of"),
        (["--set", "runner.rollout_threads=-1"], "rollout_threads must be at least 0"),
        (
            ["--num-envs", "16", "--set", "ppo.minibatches=1000"],
            "ppo.minibatches 1000 is more than the rollout's 384 samples",
        ),
        (["--set", "actor_hidden=[256, 0]"], "actor_hidden must be a non-empty list"),
        (["--resume", "/nonexistent/run"], "not a mademos run directory (no config.yaml)"),
    ],
)
def test_bad_configs_fail_clearly_before_any_work(args, message, tmp_path, capsys):
    with pytest.raises(SystemExit) as exit_info:
        code = main(["train", "--run-dir", str(tmp_path / "r"), "--steps", "100", *args])
        raise SystemExit(code)
    assert exit_info.value.code == 2
    assert message in capsys.readouterr().err
    assert not (tmp_path / "r" / "checkpoints").exists()


def test_auto_device_is_the_gpu_when_one_is_present(monkeypatch):
    monkeypatch.setattr(torch.cuda, "is_available", lambda: True)
    assert pick_device("auto") == torch.device("cuda")
    assert pick_device("cpu") == torch.device("cpu")
    monkeypatch.setattr(torch.cuda, "is_available", lambda: False)
    assert pick_device("auto") == torch.device("cpu")


@pytest.mark.skipif(torch.cuda.is_available(), reason="asks for a GPU where there is none")
def test_asking_for_a_missing_gpu_fails_before_any_work(tmp_path, capsys):
    code = main(["train", "--run-dir", str(tmp_path / "r"), "--set", "runner.device=cuda"])
    assert code == 2
    assert "runner.device is 'cuda' but no GPU is available" in capsys.readouterr().err
    assert not (tmp_path / "r").exists()


def test_resume_directory_from_another_env_is_refused(finished_run, capsys):
    run = finished_run("ppo")
    assert main(["train", "--resume", str(run), "--env", "humanoid_flat"]) == 2
    assert "is a quadruped_flat run" in capsys.readouterr().err


def test_unknown_algorithm_in_resolve():
    with pytest.raises(ConfigError, match="unknown algorithm 'sac'"):
        train_config.resolve("sac", "quadruped_flat")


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


def test_a_run_directory_that_is_a_file_or_cannot_be_made_is_one_clear_line(tmp_path, capsys):
    afile = tmp_path / "file"
    afile.write_text("x")
    quick = ["--num-envs", "4", "--steps", "96", "--env", "quadruped_flat"]
    assert main(["train", *quick, "--run-dir", str(afile)]) == 2
    assert f"run directory {afile} is a file" in capsys.readouterr().err
    assert main(["train", *quick, "--run-dir", str(afile / "run")]) == 2
    assert f"cannot create run directory {afile / 'run'}" in capsys.readouterr().err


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


def test_config_file_overrides_and_is_checked(tmp_path, capsys):
    good = tmp_path / "fast.yaml"
    good.write_text("runner:\n  num_envs: 8\nppo:\n  epochs: 2\n")
    cfg = train_config.resolve("ppo", "quadruped_flat", config_path=good)
    assert cfg.runner.num_envs == 8 and cfg.ppo.epochs == 2
    assert cfg.ppo.minibatches == 4 and cfg.actor_hidden == [512, 256, 128]  # defaults stay
    bad = tmp_path / "bad.yaml"
    bad.write_text("runner: [1, 2\n")
    assert main(["train", "--config", str(bad), "--run-dir", str(tmp_path / "r")]) == 2
    assert f"{bad}: invalid YAML" in capsys.readouterr().err


def test_cli_trains_and_writes_a_run_directory(tmp_path, capsys):
    run = tmp_path / "run"
    args = [
        "train",
        "--algo",
        "mappo",
        "--env",
        "quadruped_flat",
        "--num-envs",
        "8",
        "--steps",
        "192",
        "--seed",
        "3",
        "--run-dir",
        str(run),
    ]
    assert main(args) == 0
    assert capsys.readouterr().out.strip() == str(run)
    saved = build(train_config.TrainConfig, load_yaml(run / "config.yaml"), "saved")
    assert (saved.algo, saved.runner.seed, saved.runner.num_envs) == ("mappo", 3, 8)
    assert main(args) == 2  # the directory is taken: resume it instead
    assert "--resume" in capsys.readouterr().err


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


def test_cli_trains_evaluates_and_resumes_a_urdf_given_with_urdf(write_urdf, tmp_path, capsys):
    from tests.envs.test_registry import TWO_LEGS

    urdf, run = write_urdf(TWO_LEGS), tmp_path / "run"
    quick = ["--num-envs", "4", "--set", "runner.progress=false"]
    assert main(["train", "--urdf", str(urdf), *quick, "--steps", "96", "--run-dir", str(run)]) == 0
    assert "has no reference gait: its style reward is gait_pose" in capsys.readouterr().err
    saved = load_yaml(run / "config.yaml")
    assert saved["env_name"] == "terrain" and saved["env"]["robot"] == str(urdf.resolve())
    assert main(["train", "--resume", str(run), "--steps", "192"]) == 0
    assert [r["iteration"] for r in rows(run)] == ["1", "2"]
    assert main(["eval", str(run), "--num-envs", "2", "--json"]) == 0
    assert '"iteration": 2' in capsys.readouterr().out
