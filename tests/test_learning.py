"""Paper-sized learning check (`pytest -m slow`, about 3 minutes on 2 cores): ppo walks on
quadruped_flat by the benchmark's measure. CI runs the CI-sized version in test_trainer.py."""

from __future__ import annotations

import pytest

from mademos import train_config
from mademos.run import evaluate, load_run
from mademos.trainer import Trainer


@pytest.mark.slow
def test_ppo_walks_on_quadruped_flat(tmp_path):
    flags = {"runner.total_steps": 2_500_000, "runner.progress": False}
    trainer = Trainer(train_config.resolve("ppo", "quadruped_flat", flags=flags), tmp_path / "run")
    trainer.train()
    trainer.close()
    result = evaluate(load_run(tmp_path / "run"), num_envs=32)
    assert result["forward_velocity"] >= 0.8 * result["target_velocity"]
    assert result["survival_rate"] >= 0.9
