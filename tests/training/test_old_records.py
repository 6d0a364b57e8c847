"""Runs recorded by earlier versions load as they trained: each old form is upgraded to
today's, and today's forms pass unchanged."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from mademos.algos.normalizer import RunningNormalizer
from mademos.envs import make
from mademos.training import train_config
from mademos.training.old_records import (
    upgrade_collector_state,
    upgrade_config,
    upgrade_env_state,
    upgrade_policy_state,
)
from tests.envs.test_locomotion import RESUMED, stepped


def test_demos_settings_recorded_in_ppo_and_at_the_top_move_to_demos():
    old = {
        "algo": "demos",
        "env_name": "quadruped_flat",
        "ppo": {"learning_rate": 1e-3, "demos_lambda": 0.05, "demos_p": 1.0},
        "connection_threshold": 0.06,
        "decouple_at": 1000,
    }
    new = upgrade_config(old, "old run")
    assert new["ppo"] == {"learning_rate": 1e-3}
    assert new["demos"] == {"weight": 0.05, "p": 1.0, "threshold": 0.06, "decouple_at": 1000}
    assert "connection_threshold" not in new and "decouple_at" not in new
    assert old["ppo"]["demos_p"] == 1.0  # the record itself is left alone
    config = train_config.from_record(old, "old run")
    assert (config.demos.weight, config.demos.p, config.ppo.learning_rate) == (0.05, 1.0, 1e-3)


def test_a_baselines_old_demos_settings_are_dropped_and_todays_config_passes_unchanged():
    ppo = {"algo": "ppo", "ppo": {"demos_lambda": 0.01, "demos_p": 2.0}, "decouple_at": 0}
    assert upgrade_config(ppo, "old run") == {"algo": "ppo", "ppo": {}}
    today = {"algo": "demos", "demos": {"p": 1.0}, "ppo": {"epochs": 5}}
    assert upgrade_config(today, "run") == today


def test_a_flat_env_state_from_before_parts_restores_as_todays():
    env = make("quadruped_terrain", num_envs=3, seed=0, **RESUMED)
    env.reset(seed=0)
    env.motor_stuck("FL_calf_joint", -1.2)
    stepped(env, 5, seed=1)
    state = env.state_dict()
    episode, randomization = state["episode"], state["randomization"]
    flat = {  # how checkpoints before the parts held it
        "sim_state": state["sim"]["state"],
        "sensordata": state["sim"]["sensordata"],
        **episode,
        "command": state["commands"]["values"],
        "randomized": randomization["drawn"],
        "variant": randomization["variant"],
        "variant_friction": randomization["friction"],
        "variant_mass": randomization["mass"],
        "obs_noise": state["malfunctions"]["noise"],
        "stuck_motors": state["malfunctions"]["stuck"],
        "stuck_angle": state["malfunctions"]["angle"],
        "levels": state["curriculum"]["levels"],
        "rng": state["rng"],
    }
    assert upgrade_env_state(state) is state
    other = make("quadruped_terrain", num_envs=3, seed=4, **RESUMED)
    other.load_state_dict(upgrade_env_state(flat))
    np.testing.assert_array_equal(stepped(other, 5, seed=2), stepped(env, 5, seed=2))
    env.close()
    other.close()


def test_an_episode_state_from_before_own_actions_and_reset_next_gets_zeros():
    env = make("quadruped_flat", num_envs=2, seed=0)
    env.reset(seed=0)
    env.step(np.full((2, env.robot.num_motors), 0.2))
    state = env.state_dict()
    old = {
        **state,
        "episode": {
            k: v for k, v in state["episode"].items() if k not in ("own_actions", "reset_next")
        },
    }
    upgraded = upgrade_env_state(old)
    assert np.all(upgraded["episode"]["own_actions"] == 0)
    assert upgraded["episode"]["reset_next"].dtype == bool
    other = make("quadruped_flat", num_envs=2, seed=3)
    other.load_state_dict(upgraded)
    np.testing.assert_array_equal(other.episode.actions, env.episode.actions)
    env.close()
    other.close()


def test_a_normalizers_0_dim_count_is_upgraded_and_loads():
    saved = RunningNormalizer(4)
    saved.update(torch.randn(10, 4))
    old = {f"obs_normalizer.{k}": v for k, v in saved.state_dict().items()}
    old["obs_normalizer.count"] = old["obs_normalizer.count"].reshape(())
    holder = torch.nn.Module()
    holder.obs_normalizer = RunningNormalizer(4)
    with pytest.raises(RuntimeError):
        holder.load_state_dict(old)
    holder.load_state_dict(upgrade_policy_state(old))
    assert torch.equal(holder.obs_normalizer.count, saved.count)


def test_a_collector_state_from_before_the_collector_kept_its_own():
    obs, returns, lengths = torch.zeros(2, 3), torch.ones(2), torch.full((2,), 4)
    old = {"obs": obs, "episodes": {"returns": returns, "lengths": lengths}}
    state = upgrade_collector_state(old)
    assert state["obs"] is obs and state["episode_returns"] is returns
    assert state["episode_lengths"] is lengths
    assert upgrade_collector_state({"collector": {"a": 1}}) == {"a": 1}
