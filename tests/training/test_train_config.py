"""The training config's automatic choices: torch's threads by minibatch size."""

from __future__ import annotations

import torch

from mademos.training import train_config
from mademos.training.trainer import Trainer


def config(num_envs, **assignments):
    return train_config.resolve(
        "ppo",
        "quadruped_flat",
        flags={"runner.num_envs": num_envs, "runner.total_steps": 1, "runner.progress": False},
        assignments=assignments,
    )


def test_small_minibatches_train_on_one_thread_and_large_ones_on_torchs_default():
    assert train_config.small_batch_threads(config(16)) == 1  # 96 samples per minibatch
    assert train_config.small_batch_threads(config(512)) == 0  # 3,072: torch's default
    assert train_config.small_batch_threads(config(512, **{"ppo.minibatches": 16})) == 1


def test_a_small_run_sets_one_thread_unless_told(tmp_path, monkeypatch):
    chosen: list[int] = []
    monkeypatch.setattr(torch, "set_num_threads", chosen.append)
    Trainer(config(16), tmp_path / "auto").close()
    Trainer(config(16, **{"runner.torch_threads": 2}), tmp_path / "told").close()
    assert chosen == [1, 2]
