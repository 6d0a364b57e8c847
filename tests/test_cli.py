"""The `mademos` command line: output formats and exit status 2 on bad input."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from mademos.cli import main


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
