"""`mademos describe`: the derived description as an env YAML a user edits and trains on."""

from __future__ import annotations

import subprocess
import sys

import yaml

from mademos.cli import main
from mademos.config import to_dict
from mademos.envs.registry import env_config
from tests.real_robots import needs_real_robots, quadruped_urdf


def test_it_prints_an_env_yaml_that_builds_the_same_env(capsys, tmp_path):
    needs_real_robots()
    assert main(["describe", "go1"]) == 0
    text = capsys.readouterr().out
    assert text.startswith("# Derived by mademos")
    assert "legs: FR_leg (foot FR_foot" in text and "FR_calf_joint: " in text
    described = yaml.safe_load(text)
    for part in ("branches", "feet", "default_angles", "base_height", "gait", "termination"):
        assert part in described
    assert set(described["sim"]["motor_gains"]["FR_calf_joint"]) == {"kp", "kd", "armature"}
    path = tmp_path / "my_go1.yaml"
    path.write_text(text)
    assert to_dict(env_config(str(path))) == to_dict(
        env_config("go1_terrain", {"domain_rand": {"variants": 0, "push_interval_s": 0.0}})
    )


def test_an_edited_yaml_wins(capsys, tmp_path):
    needs_real_robots()
    main(["describe", "go1", "--flat"])
    described = yaml.safe_load(capsys.readouterr().out)
    assert "terrain" not in described
    described["default_angles"]["FL_thigh_joint"] = 0.9
    path = tmp_path / "edited.yaml"
    path.write_text(yaml.safe_dump(described))
    config = env_config(str(path))
    assert config.default_angles["FL_thigh_joint"] == 0.9 and config.terrain is None


def test_a_urdf_without_legs_exits_2_with_one_message(tmp_path):
    path = tmp_path / "arm.urdf"
    path.write_text(quadruped_urdf(legs=False))
    result = subprocess.run(
        [sys.executable, "-m", "mademos", "describe", str(path)], capture_output=True, text=True
    )
    assert result.returncode == 2
    assert result.stderr.startswith("mademos: error:") and "has no legs" in result.stderr
    assert "Traceback" not in result.stderr


def test_a_bundled_robot_points_to_its_hand_written_files(capsys):
    assert main(["describe", "humanoid"]) == 2
    assert "humanoid.yaml" in capsys.readouterr().err


def test_an_env_yaml_naming_joints_the_robot_lacks_exits_2(capsys, tmp_path):
    needs_real_robots()
    path = tmp_path / "bad.yaml"
    path.write_text("robot: go1\ndefault_angles: {left_knee: 0.3}\n")
    assert (
        main(["train", "--env", str(path), "--steps", "1", "--run-dir", str(tmp_path / "r")]) == 2
    )
    err = capsys.readouterr().err
    assert err.startswith("mademos: error:") and "left_knee" in err
