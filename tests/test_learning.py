"""The slow tier (`pytest -m slow`, about 15 minutes on 2 cores; CI runs it after the suite):
the paper-sized learning checks. Each trains with the defaults (compiled, `auto` precision) at
a budget where docs/BENCHMARKS.md measured walking, then judges the policy by the independent
walking measure of `mademos eval`: mean forward velocity while upright over a whole 20 s
episode of 32 fresh robots, and the fraction of them still upright at its end."""

from __future__ import annotations

import pytest

from mademos.loaded_run import load_run
from mademos.training import train_config
from mademos.training.trainer import Trainer
from mademos.workflows.evaluation import evaluate


def walks(algo: str, env: str, steps: int, run_dir) -> dict[str, float]:
    flags = {"runner.total_steps": steps, "runner.progress": False}
    trainer = Trainer(train_config.resolve(algo, env, flags=flags), run_dir)
    trainer.train()
    trainer.close()
    return evaluate(load_run(run_dir), num_envs=32)


@pytest.mark.slow
@pytest.mark.parametrize(
    ("algo", "env", "steps"),
    [
        ("demos", "quadruped_flat", 1_843_200),  # 150 iterations of 512 robots x 24 steps
        ("ppo", "quadruped_flat", 1_843_200),
        ("demos", "humanoid_flat", 6_144_000),  # 500 iterations
    ],
)
def test_walks(algo, env, steps, tmp_path):
    result = walks(algo, env, steps, tmp_path / "run")
    assert result["forward_velocity"] >= 0.8 * result["target_velocity"], result
    assert result["survival_rate"] >= 0.9, result
