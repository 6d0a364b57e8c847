"""`mademos bench --train`: training throughput against env-only stepping."""

from __future__ import annotations

import json

import pytest

from mademos.benchmarking.training import bench_training, format_table
from mademos.cli import main
from mademos.training import trainer


@pytest.fixture(autouse=True)
def no_compiling(monkeypatch):
    # benchmarks train with the defaults, which compile; these checks are about the figures
    monkeypatch.setattr(trainer, "COMPILE_MIN_ITERATIONS", 10**9)


def test_training_is_measured_against_env_only_stepping():
    result = bench_training("demos", "quadruped_flat", num_envs=8, rounds=2)
    assert result.env_steps_per_s > 0 and result.train_steps_per_s > 0
    assert result.collect_s > 0 and result.update_s > 0
    assert result.ratio == pytest.approx(result.train_steps_per_s / result.env_steps_per_s)
    assert not result.compiled
    assert "quadruped_flat" in format_table([result])


def test_cli_bench_train_json(capsys):
    args = ["bench", "--train", "ppo,mappo", "--envs", "quadruped_flat", "--num-envs", "8"]
    assert main([*args, "--rounds", "1", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert [r["algo"] for r in rows] == ["ppo", "mappo"]
    assert {"env_steps_per_s", "train_steps_per_s", "ratio", "bfloat16", "compiled"} <= set(rows[0])


def test_cli_bench_train_rejects_unknown_algorithm(capsys):
    with pytest.raises(SystemExit) as exit_info:
        main(["bench", "--train", "sac"])
    assert exit_info.value.code == 2
    assert "--train: unknown sac; choose from demos, ppo, mappo" in capsys.readouterr().err


def test_cli_bench_train_takes_config_overrides(capsys):
    args = ["bench", "--train", "ppo", "--envs", "quadruped_flat", "--num-envs", "8"]
    plain = ["--set", "runner.precision=float32", "--rounds", "1", "--json"]
    assert main([*args, *plain]) == 0
    assert json.loads(capsys.readouterr().out)[0]["bfloat16"] is False
    assert main([*args, "--set", "ppo.lerning_rate=1"]) == 2
    assert "unknown key 'lerning_rate'" in capsys.readouterr().err
