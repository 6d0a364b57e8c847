"""The `mademos` command line: output formats, exit status 2 on bad input before any work, and
what `train`, `config` and `eval` write."""

from __future__ import annotations

import argparse
import json
import subprocess
import sys

import pytest
import torch

from mademos import ConfigError
from mademos.cli import main
from mademos.config import build, load_yaml
from mademos.training import train_config
from tests.training.runs import rows


def test_branches_json_for_the_humanoid(capsys):
    assert main(["branches", "humanoid", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["robot"] == "humanoid"
    assert len(report["motors"]) == 16
    assert {name: len(js) for name, js in report["branches"].items()} == {
        "left_arm": 3,
        "right_arm": 3,
        "left_leg": 5,
        "right_leg": 5,
    }


def test_branches_table_shows_tree_and_branches(capsys):
    assert main(["branches", "quadruped"]) == 0
    out = capsys.readouterr().out
    assert "12 motors, 4 branches" in out
    assert "FL_calf  <- FL_calf_joint (revolute)" in out
    assert "FL_leg" in out and "FL_hip_joint, FL_thigh_joint, FL_calf_joint" in out


def test_branches_accepts_a_urdf_path(write_urdf, capsys):
    path = write_urdf([("left_knee", "revolute", "base", "left_shin")])
    assert main(["branches", str(path), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["branches"] == {"left_leg": ["left_knee"]}


@pytest.mark.parametrize("target", ["nowhere.urdf", "hexapod"])
def test_bad_robot_exits_2_with_one_message(target, tmp_path):
    result = subprocess.run(
        [
            sys.executable,
            "-m",
            "mademos",
            "branches",
            str(tmp_path / target) if "." in target else target,
        ],
        capture_output=True,
        text=True,
    )
    assert result.returncode == 2
    assert result.stderr.startswith("mademos: error:")
    assert "Traceback" not in result.stderr


def test_plot_needs_run_directories(tmp_path, capsys):
    assert main(["plot", str(tmp_path), "--out", str(tmp_path / "x.png")]) == 2
    assert "not a mademos run directory (no config.yaml)" in capsys.readouterr().err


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


@pytest.mark.skipif(torch.cuda.is_available(), reason="asks for a GPU where there is none")
def test_asking_for_a_missing_gpu_fails_before_any_work(tmp_path, capsys):
    code = main(["train", "--run-dir", str(tmp_path / "r"), "--set", "runner.device=cuda"])
    assert code == 2
    assert "runner.device is 'cuda' but no GPU is available" in capsys.readouterr().err
    assert not (tmp_path / "r").exists()


def test_unknown_algorithm_in_resolve():
    with pytest.raises(ConfigError, match="unknown algorithm 'sac'"):
        train_config.resolve("sac", "quadruped_flat")


def test_a_run_directory_that_is_a_file_or_cannot_be_made_is_one_clear_line(tmp_path, capsys):
    afile = tmp_path / "file"
    afile.write_text("x")
    quick = ["--num-envs", "4", "--steps", "96", "--env", "quadruped_flat"]
    assert main(["train", *quick, "--run-dir", str(afile)]) == 2
    assert f"run directory {afile} is a file" in capsys.readouterr().err
    assert main(["train", *quick, "--run-dir", str(afile / "run")]) == 2
    assert f"cannot create run directory {afile / 'run'}" in capsys.readouterr().err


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


def test_cli_trains_evaluates_and_resumes_a_urdf_given_with_urdf(write_urdf, tmp_path, capsys):
    from tests.envs.test_registry import TWO_LEGS

    urdf, run = write_urdf(TWO_LEGS), tmp_path / "run"
    quick = ["--num-envs", "4", "--set", "runner.progress=false"]
    assert main(["train", "--urdf", str(urdf), *quick, "--steps", "90", "--run-dir", str(run)]) == 0
    err = capsys.readouterr().err
    assert "has no reference gait: its style reward is gait_pose" in err
    assert "for 96 steps (90 rounded up to whole iterations)" in err  # 4 robots x 24 steps
    saved = load_yaml(run / "config.yaml")
    assert saved["env_name"] == "terrain" and saved["env"]["robot"] == str(urdf.resolve())
    assert main(["train", "--resume", str(run), "--steps", "192"]) == 0
    assert [r["iteration"] for r in rows(run)] == ["1", "2"]
    capsys.readouterr()
    assert main(["train", "--resume", str(run)]) == 0  # finished: said so, nothing trained
    assert f"{run} is finished (192 steps); --resume {run} --steps N" in capsys.readouterr().err
    assert [r["iteration"] for r in rows(run)] == ["1", "2"]
    assert main(["eval", str(run), "--checkpoint", "7", "--num-envs", "2"]) == 2
    assert "no such checkpoint; the run has 0, 1, 2, last" in capsys.readouterr().err
    assert main(["eval", str(run), "--num-envs", "2", "--json"]) == 0
    assert '"iteration": 2' in capsys.readouterr().out


def test_version(capsys):
    with pytest.raises(SystemExit) as done:
        main(["--version"])
    assert done.value.code == 0
    assert capsys.readouterr().out.strip() == "mademos 0.1.0"


def test_envs_lists_every_registered_env_with_the_sizes_its_env_has(capsys):
    from mademos.envs import make, registered

    assert main(["envs", "--json"]) == 0
    rows = {row["env"]: row for row in json.loads(capsys.readouterr().out)}
    assert sorted(rows) == registered()
    env = make("humanoid_terrain")
    row = rows["humanoid_terrain"]
    assert row["terrain"] and row["robot"] == "humanoid" and row["motors"] == 16
    assert row["global_obs"] == env.layout.global_dim
    for branch, index in env.layout.branch_index.items():
        assert row["branches"][branch] == {
            "obs": len(index),
            "motors": len(env.robot.branches[branch]),
        }
    env.close()
    assert main(["envs"]) == 0
    assert "quadruped_arm_terrain    quadruped_arm  terrain      15   50" in capsys.readouterr().out


def test_every_option_of_every_command_says_what_it_does():
    from mademos.cli import build_parser

    parser = build_parser()
    commands = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    missing = [
        f"{name} {action.option_strings[0]}"
        for name, command in commands.choices.items()
        for action in command._actions
        if action.option_strings and action.help is None
    ]
    assert missing == []
    help_text = commands.choices["eval"].format_help()
    assert "(default: 64)" in help_text and "(default: last)" in help_text


def test_another_librarys_deprecation_is_not_shown_but_ours_is(monkeypatch, recwarn):
    import warnings

    from mademos.commands import envs

    def run(args):
        for module in ("torch.jit._script", "mademos.training.trainer"):
            warnings.warn_explicit(
                f"{module} is old", DeprecationWarning, f"{module}.py", 1, module=module
            )

    monkeypatch.setattr(envs, "run", run)
    assert main(["envs"]) == 0
    assert [str(w.message) for w in recwarn] == ["mademos.training.trainer is old"]


def test_the_readmes_commands_show_no_warning(tmp_path, monkeypatch, recwarn, capsys):
    """A small run through the README's commands, each through the CLI's own warning filters:
    nothing they show is a warning (ours or another library's that the user cannot act on)."""
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    run = str(tmp_path / "run")
    steps = ["--num-envs", "16", "--steps", "768"]
    sweep = ["--levels", "0,0.2", "--num-envs", "4", "--out", str(tmp_path / "rob")]
    commands = [
        ["train", "--algo", "demos", "--env", "quadruped_flat", *steps, "--run-dir", run],
        ["eval", run, "--num-envs", "4"],
        ["decouple", run, "--num-envs", "4", "--steps", "10"],
        ["eval", run, "--checkpoint", "decoupled", "--num-envs", "4"],
        ["export", run, "--checkpoint", "decoupled"],
        ["render", run, "--out", str(tmp_path / "walk.gif"), "--seconds", "0.2"],
        ["play", run, "--out", str(tmp_path / "play.mp4"), "--seconds", "0.2"],
        ["robustness", run, "--malfunction", "noise", "--branch", "FL_leg", *sweep],
        ["plot", run, "--out", str(tmp_path / "curves.png")],
    ]
    try:
        import onnxscript  # noqa: F401
    except ImportError:  # the [interop] extra's; CI has it
        pass
    else:
        commands.append(["export", run, "--format", "onnx", "--out", str(tmp_path / "onnx")])
    for command in commands:
        assert main(command) == 0, command
        shown = [f"{w.filename}:{w.lineno}: {w.message}" for w in recwarn]
        assert shown == [], (command, shown)
    capsys.readouterr()


def test_envs_lists_the_real_robots_envs_without_their_extra(monkeypatch, capsys):
    from mademos.envs import robot_description
    from mademos.robot import catalog

    monkeypatch.setattr(catalog, "PACKAGE", "example-robot-data-not-installed")
    robot_description._describe.cache_clear()  # what an earlier test derived with the package
    assert main(["envs"]) == 0
    out = capsys.readouterr().out
    assert "go1_terrain" in out and "pip install 'mademos[robots]'" in out
    assert "humanoid_terrain" in out
