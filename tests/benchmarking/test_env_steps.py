"""`mademos bench`: the figures it reports are consistent and in the documented JSON shape."""

from __future__ import annotations

import json

import pytest

from mademos.benchmarking import env_steps as bench
from mademos.benchmarking.env_steps import bench_env
from mademos.cli import main
from mademos.envs.locomotion import LocomotionEnv
from mademos.envs.sim import BatchedSim


class FakeClock:
    """A perf_counter that moves only when told: physics 4 ms and the rest of a step 1 ms."""

    def __init__(self):
        self.now = 0.0

    def perf_counter(self):
        return self.now


def test_bench_env_times_physics_and_the_whole_step_apart(monkeypatch):
    clock = FakeClock()
    monkeypatch.setattr(bench, "time", clock)
    physics, step = BatchedSim.step, LocomotionEnv.step

    def slow_physics(sim, ctrl):
        clock.now += 0.004
        return physics(sim, ctrl)

    def slow_step(env, actions):
        result = step(env, actions)
        clock.now += 0.001
        return result

    monkeypatch.setattr(BatchedSim, "step", slow_physics)
    monkeypatch.setattr(LocomotionEnv, "step", slow_step)
    result = bench_env("quadruped_flat", num_envs=8, threads=1, seconds=0.05)
    # 10 steps of 8 robots: 40 ms of physics in 50 ms
    assert result.raw_steps_per_s == pytest.approx(8 / 0.004)
    assert result.env_steps_per_s == pytest.approx(8 / 0.005)
    assert result.ratio == pytest.approx(0.8)


def test_bench_json_keys(capsys):
    args = ["bench", "--envs", "humanoid_flat", "--num-envs", "4", "--seconds", "0.1", "--json"]
    assert main(args) == 0
    (row,) = json.loads(capsys.readouterr().out)
    assert set(row) == {"env", "num_envs", "threads", "raw_steps_per_s", "env_steps_per_s", "ratio"}
    assert row["env"] == "humanoid_flat" and row["num_envs"] == 4 and row["threads"] == 2


def test_bench_unknown_env_exits_2(capsys):
    assert main(["bench", "--envs", "hexapod"]) == 2
    assert "unknown env 'hexapod'" in capsys.readouterr().err
