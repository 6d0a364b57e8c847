"""`mademos bench`: the figures it reports are consistent and in the documented JSON shape."""

from __future__ import annotations

import json

import pytest

from mademos.bench import bench_env
from mademos.cli import main


def test_bench_env_reports_both_rates_and_their_ratio():
    result = bench_env("quadruped_flat", num_envs=8, threads=1, seconds=0.2)
    assert result.env_steps_per_s > 0 and result.raw_steps_per_s >= result.env_steps_per_s
    assert result.ratio == pytest.approx(result.env_steps_per_s / result.raw_steps_per_s)
    assert 0 < result.ratio <= 1


def test_bench_json_keys(capsys):
    args = ["bench", "--envs", "humanoid_flat", "--num-envs", "4", "--seconds", "0.1", "--json"]
    assert main(args) == 0
    (row,) = json.loads(capsys.readouterr().out)
    assert set(row) == {"env", "num_envs", "threads", "raw_steps_per_s", "env_steps_per_s", "ratio"}
    assert row["env"] == "humanoid_flat" and row["num_envs"] == 4 and row["threads"] == 2


def test_bench_unknown_env_exits_2(capsys):
    assert main(["bench", "--envs", "hexapod"]) == 2
    assert "unknown env 'hexapod'" in capsys.readouterr().err
