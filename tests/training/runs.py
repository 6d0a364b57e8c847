"""Small training configs and run-directory readers shared by the trainer, resume, run and
CLI tests."""

from __future__ import annotations

import csv
import shutil
from pathlib import Path

from mademos.training import train_config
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
