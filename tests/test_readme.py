"""The README's Python examples, run as written: a loaded run's envs and policy compose."""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from mademos.envs.locomotion import LocomotionEnv

README = Path(__file__).resolve().parents[1] / "README.md"


def python_blocks() -> list[str]:
    return re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.DOTALL)


def test_the_readme_has_its_four_python_examples():
    blocks = python_blocks()
    assert len(blocks) == 4
    assert "parallel_env(" in blocks[0] and "load_run(" in blocks[1]
    assert "decouple_run(" in blocks[2] and "TorchRLEnv(" in blocks[3]


def test_the_readme_examples_step_a_loaded_run_for_full_episodes(
    finished_run, tmp_path, monkeypatch
):
    monkeypatch.chdir(tmp_path)
    shutil.copytree(finished_run("demos"), tmp_path / "runs" / "quadruped_flat-demos")
    first, second, *_ = python_blocks()
    exec(first, {})
    steps, episodes_ended = {1: 0, 16: 0}, {1: 0, 16: 0}
    step = LocomotionEnv.step

    def counting_step(env, actions):
        result = step(env, actions)
        if env.num_envs in steps:
            steps[env.num_envs] += 1
            episodes_ended[env.num_envs] += int(np.count_nonzero(result[2] | result[3]))
        return result

    monkeypatch.setattr(LocomotionEnv, "step", counting_step)
    namespace: dict = {}
    exec(second, namespace)
    assert steps[16] == 2000 and episodes_ended[16] >= 2 * 16  # every robot, both loops
    assert episodes_ended[1] == 1 and namespace["env"].agents == []  # PettingZoo: one episode


def test_the_readme_decoupling_example_writes_the_decoupled_run(
    finished_run, tmp_path, monkeypatch
):
    monkeypatch.chdir(tmp_path)
    run = shutil.copytree(finished_run("demos"), tmp_path / "runs" / "quadruped_flat-demos")
    namespace: dict = {}
    exec(python_blocks()[2], namespace)
    assert (run / "checkpoints" / "decoupled.pt").is_file()
    assert namespace["run"].subsets == namespace["record"]["subsets"]
    assert namespace["robot_action"].shape == (16, 12)


def test_the_readme_example_of_other_tools_runs():
    pytest.importorskip("supersuit")
    pytest.importorskip("stable_baselines3")
    namespace: dict = {}
    exec(python_blocks()[3], namespace)
    assert namespace["obs"].shape == (8, 14)
    assert namespace["rollout"]["left_leg", "observation"].shape == (256, 10, 1, 20)


def test_the_readme_example_of_other_tools_runs_as_a_script(tmp_path):
    """Saved as a file and run in a fresh interpreter, without a `__main__` guard, as a user
    would: SuperSuit's worker processes must not re-import the script (they did, and hung,
    once importing torchrl had switched the process to spawn)."""
    pytest.importorskip("supersuit")
    pytest.importorskip("stable_baselines3")
    script = tmp_path / "example.py"
    script.write_text(python_blocks()[3])
    done = subprocess.run(
        [sys.executable, str(script)], cwd=tmp_path, capture_output=True, text=True, timeout=600
    )
    assert done.returncode == 0, done.stderr[-3000:]
