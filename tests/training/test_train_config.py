"""The training config: torch's threads chosen by minibatch size, and an env file's training
settings under everything the user gives."""

from __future__ import annotations

import pytest
import torch

from mademos.algos.ppo import PPOConfig
from mademos.defaults import TRAIN_STEPS
from mademos.errors import ConfigError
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


def env_file(tmp_path, train):
    """An env YAML on the bundled quadruped's flat env with this `train:` section."""
    path = tmp_path / "long_quadruped.yaml"
    path.write_text(f"extends: quadruped_flat\ntrain: {train}\n")
    return str(path)


def test_an_env_files_training_settings_are_defaults_that_anything_given_overrides(tmp_path):
    env = env_file(tmp_path, "{runner: {total_steps: 123456}, ppo: {learning_rate: 0.0005}}")
    own = train_config.resolve("demos", env)
    assert own.runner.total_steps == 123456 and own.ppo.learning_rate == 0.0005
    assert own.runner.num_envs == train_config.RunnerConfig().num_envs  # the rest: defaults
    given = tmp_path / "given.yaml"
    given.write_text("ppo: {learning_rate: 0.002}\n")
    told = train_config.resolve(
        "demos",
        env,
        config_path=given,
        flags={"runner.total_steps": 99},
        assignments={"runner.seed": 3},
    )
    assert (told.runner.total_steps, told.ppo.learning_rate, told.runner.seed) == (99, 0.002, 3)
    plain = train_config.resolve("demos", "quadruped_flat")
    assert plain.runner.total_steps == TRAIN_STEPS
    assert plain.ppo.learning_rate == PPOConfig().learning_rate


@pytest.mark.parametrize(
    "train, message",
    [
        ("5", "must be a mapping of training settings"),
        ("{env_name: humanoid_flat}", "cannot name env_name"),
        ("{runner: {total_step: 5}}", "total_step"),
    ],
)
def test_a_bad_training_section_is_refused_naming_the_env(tmp_path, train, message):
    with pytest.raises(ConfigError, match=message):
        train_config.resolve("demos", env_file(tmp_path, train))
