"""A run records everything it was trained on; loading and resuming build from the record."""

from __future__ import annotations

import shutil

import pytest
import yaml

from mademos.cli import main
from mademos.config import load_yaml
from mademos.envs import registry
from mademos.envs.config import RewardConfig
from mademos.errors import ConfigError
from mademos.loaded_run import load_run
from mademos.robot import Robot
from mademos.training import train_config

QUICK = ["--num-envs", "4", "--steps", "96", "--set", "runner.progress=false"]


def test_the_record_holds_the_whole_env_the_code_and_its_version(finished_run):
    saved = load_yaml(finished_run("ppo") / "config.yaml")
    assert saved["env_name"] == "quadruped_flat"
    env = saved["env"]
    assert env["commands"]["forward_velocity"] == 0.6  # from configs/envs/quadruped_flat.yaml
    assert env["gait"]["joints"]["FL_calf_joint"] == {"amplitude": 0.25, "phase": 0.0}
    assert env["rewards"]["scales"]["tracking_lin_vel"] == 1.0 and env["terrain"] is None
    assert saved["record"]["mademos_version"] == "0.1.0"
    assert saved["record"]["git_commit"] is None or len(saved["record"]["git_commit"]) >= 40


def test_a_run_keeps_its_env_when_the_registry_changes(finished_run, tmp_path, monkeypatch):
    configs = tmp_path / "envs"
    shutil.copytree(registry.env_config_dir(), configs)
    changed = configs / "quadruped_flat.yaml"
    text = changed.read_text().replace("forward_velocity: 0.6", "forward_velocity: 1.1")
    changed.write_text(text)
    monkeypatch.setattr(registry, "env_config_dir", lambda: configs)
    assert registry.env_config("quadruped_flat").commands.forward_velocity == 1.1
    run = load_run(finished_run("ppo"))
    env = run.make_env(2, view="robots")
    env.reset(seed=0)
    assert env.commands.values[:, 0].tolist() == [0.6, 0.6]  # what it trained on
    env.close()


def test_a_run_keeps_its_pose_when_the_robots_pose_file_changes(finished_run, monkeypatch):
    recorded = load_run(finished_run("ppo")).config.env
    assert recorded.default_angles == Robot.bundled_pose("quadruped")["default_angles"]
    assert recorded.feet == ["FL_foot", "FR_foot", "RL_foot", "RR_foot"]
    pose_file = Robot.bundled_pose

    def bent(name):
        pose = pose_file(name)
        pose["default_angles"] = {m: a * 0.9 for m, a in pose["default_angles"].items()}
        return pose

    monkeypatch.setattr(Robot, "bundled_pose", staticmethod(bent))
    env = load_run(finished_run("ppo")).make_env(1, view="robots")
    expected = [recorded.default_angles[m] for m in env.robot.motors]
    assert Robot.bundled("quadruped").default_pose.tolist() != expected  # the file changed
    assert env.default_pose.tolist() == expected  # the run did not
    env.close()


def test_resume_with_set_rewrites_the_record_and_says_so(finished_run, tmp_path, capsys):
    run = shutil.copytree(finished_run("ppo"), tmp_path / "run")
    before = load_yaml(run / "config.yaml")
    args = ["train", "--resume", str(run), "--steps", "768"]
    assert main([*args, "--set", "env.commands.forward_velocity=0.4"]) == 0
    said = capsys.readouterr().err
    velocity = before["env"]["commands"]["forward_velocity"]
    assert (
        f"resumes with changed settings (env.commands.forward_velocity {velocity!r} -> 0.4)" in said
    )
    after = load_yaml(run / "config.yaml")
    assert after["env"]["commands"]["forward_velocity"] == 0.4
    assert after["runner"]["total_steps"] == 768
    assert after["record"] == before["record"]  # the code that started it
    resumed = load_run(run)
    assert resumed.config.env.commands.forward_velocity == 0.4
    assert resumed.checkpoint["iteration"] == 2


def test_set_reaches_any_env_value_and_keeps_the_rest(tmp_path):
    assignments = {
        "env.terrain.min_step": 0.03,
        "env.rewards.scales.torques": -2e-4,
        "env.gait.joints.left_knee.amplitude": 0.1,
    }
    config = train_config.resolve("demos", "humanoid_terrain", assignments=assignments)
    assert config.env.terrain.min_step == 0.03
    assert config.env.terrain.max_step == 0.08  # the rest from humanoid_terrain.yaml
    scales = config.env.rewards.scales
    assert scales == {**RewardConfig().scales, "torques": -2e-4}
    assert config.env.gait.joints["left_knee"].amplitude == 0.1
    assert config.env.gait.joints["left_knee"].phase == 0.5  # humanoid_flat.yaml's


def test_mademos_config_prints_what_config_accepts_and_reproduces(tmp_path, capsys):
    args = ["--algo", "mappo", "--env", "quadruped_terrain", "--seed", "3"]
    assert main(["config", *args, "--set", "env.terrain.min_step=0.07"]) == 0
    printed = capsys.readouterr().out
    (tmp_path / "run.yaml").write_text(printed)
    expected = train_config.resolve(
        "mappo",
        "quadruped_terrain",
        flags={"runner.seed": 3},
        assignments={"env.terrain.min_step": 0.07},
    )
    again = train_config.resolve(config_path=tmp_path / "run.yaml")
    assert again == expected
    assert again.algo == "mappo" and again.env.terrain.min_step == 0.07
    assert "record" not in yaml.safe_load(printed)
    run = tmp_path / "trained"
    trained = ["train", "--config", str(tmp_path / "run.yaml"), *QUICK, "--run-dir", str(run)]
    assert main(trained) == 0
    assert load_run(run).config.env == expected.env


def test_a_run_recorded_before_runs_kept_their_env_loads_with_a_warning(finished_run, tmp_path):
    run = shutil.copytree(finished_run("ppo"), tmp_path / "old")
    saved = load_yaml(run / "config.yaml")
    saved.pop("record")
    old = {**saved, "env": saved.pop("env_name"), "env_config": {"episode_length_s": 5.0}}
    old.pop("env_name", None)
    (run / "config.yaml").write_text(yaml.safe_dump(old))
    with pytest.warns(UserWarning, match="rebuilt from today's registry"):
        config = train_config.from_record(old, where="old/config.yaml")
    assert config.env_name == "quadruped_flat" and config.env.episode_length_s == 5.0
    assert config.env.commands.forward_velocity == 0.6


def test_a_setting_inside_a_part_the_env_lacks_is_refused_naming_the_part(capsys):
    args = ["config", "--algo", "ppo", "--env", "quadruped_flat"]
    assert main([*args, "--set", "env.terrain.min_step=0.07"]) == 2
    said = capsys.readouterr().err
    assert "--set env.terrain.min_step: quadruped_flat has no terrain (env.terrain is null)" in said
    config = train_config.resolve("ppo", "quadruped_flat", assignments={"env.terrain": {}})
    assert config.env.terrain is not None  # the whole part, on purpose
    asked = {"env.held_object.mass": 1.0}
    with pytest.raises(ConfigError, match="has no held_object"):
        train_config.resolve("demos", "humanoid_terrain", assignments=asked)
