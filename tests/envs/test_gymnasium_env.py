"""The envs in Gymnasium: the batched env as a `VectorEnv` that Gymnasium's vector wrappers take,
both autoreset modes, `gymnasium.make` / `make_vec`, and Stable-Baselines3's checker."""

from __future__ import annotations

import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.wrappers.vector import (
    ClipAction,
    NormalizeObservation,
    NormalizeReward,
    RecordEpisodeStatistics,
)

import mademos  # noqa: F401  (registers mademos/NAME-v0)
from mademos.envs import make, registered
from mademos.envs.locomotion import LocomotionEnv
from mademos.envs.step_info import final_observations

SHORT = {"episode_length_s": 0.1, "sim": {"nthread": 1}}  # 5 control steps


def zeros(env):
    return np.zeros(env.action_space.shape)


def test_every_registered_env_is_a_gymnasium_id():
    for name in registered():
        assert f"mademos/{name}-v0" in gym.registry


def test_gymnasium_vector_wrappers_run_on_the_batched_env_and_count_its_episodes():
    env = make("quadruped_flat", num_envs=3, seed=0, autoreset_mode="NextStep", **SHORT)
    assert isinstance(env, gym.vector.VectorEnv)
    wrapped = NormalizeReward(ClipAction(NormalizeObservation(RecordEpisodeStatistics(env))))
    wrapped.reset(seed=0)
    episodes = []
    for _ in range(12):  # two episodes of 5 steps, each followed by its reset step
        obs, reward, *_, info = wrapped.step(np.full((3, 12), 50.0))  # clipped into bounds
        if "episode" in info:
            episodes.append(info["episode"]["l"][info["_episode"]].tolist())
    assert episodes == [[5, 5, 5], [5, 5, 5]]
    assert obs.shape == (3, 41) and np.isfinite(obs).all() and np.isfinite(reward).all()
    wrapped.close()


def test_next_step_autoreset_returns_the_last_observation_then_resets_ignoring_the_action():
    env = make("quadruped_flat", num_envs=2, seed=0, autoreset_mode="NextStep", **SHORT)
    env.reset(seed=0)
    for _ in range(5):
        obs, reward, terminated, truncated, info = env.step(zeros(env))
    assert truncated.all() and "final_obs" not in info
    assert (env.episode.episode_step == 5).all()  # not reset yet: obs is the last one
    obs, reward, terminated, truncated, _ = env.step(np.full((2, 12), 3.0))
    assert (env.episode.episode_step == 0).all() and not (terminated | truncated).any()
    assert (reward == 0).all()
    np.testing.assert_allclose(obs[:, 3:5], [[0.0, 1.0]] * 2, atol=1e-6)  # a new clock
    env.close()


def test_same_step_autoreset_follows_gymnasiums_final_observation_convention():
    env = make("quadruped_flat", num_envs=3, seed=0, **SHORT)
    assert env.metadata["autoreset_mode"] == gym.vector.AutoresetMode.SAME_STEP
    env.reset(seed=0)
    env.episode.episode_step[1] = -2  # robot 1 ends two steps later
    for _ in range(5):
        *_, info = env.step(zeros(env))
    assert info["_final_obs"].tolist() == [True, False, True]
    assert info["final_obs"][1] is None and info["final_obs"][0].shape == (41,)
    assert final_observations(info).shape == (2, 41)
    stats = RecordEpisodeStatistics(make("quadruped_flat", num_envs=2, seed=0, **SHORT))
    stats.reset(seed=0)
    for _ in range(5):
        *_, info = stats.step(np.zeros((2, 12)))
    assert info["episode"]["l"].tolist() == [5, 5]
    env.close()


def test_vector_env_attributes_rng_call_and_render():
    env = make("quadruped_flat", num_envs=2, seed=0, render_mode="rgb_array", **SHORT)
    env.reset(seed=3)
    assert env.np_random is env.rng and env.get_attr("dt") == (env.dt, env.dt)
    assert env.call("base_height")[0].shape == (2,)
    env.set_attr("dof_vel_scale_note", [1, 1])
    assert env.dof_vel_scale_note == 1
    with pytest.raises(ValueError, match="one value"):
        env.set_attr("dof_vel_scale_note", [1, 2])
    frames = env.render()
    assert len(frames) == 2 and frames[0].shape == (480, 640, 3) and frames[0].std() > 0
    env.close()
    env.close()  # twice is fine
    assert env.closed


def test_gymnasium_make_is_one_robot_and_make_vec_the_batched_env():
    single = gym.make("mademos/quadruped_flat-v0", episode_length_s=0.1)
    obs, _ = single.reset(seed=0)
    assert obs.shape == (41,) and single.action_space.shape == (12,)
    for _ in range(5):
        obs, reward, _, truncated, info = single.step(np.zeros(12))
    assert truncated and isinstance(reward, float) and "forward_velocity" in info
    assert single.unwrapped.batched.episode.episode_step[0] == 0  # reset inside; obs was the last
    single.close()
    batched = gym.make_vec(
        "mademos/humanoid_flat-v0", num_envs=4, vectorization_mode="vector_entry_point"
    )
    assert isinstance(batched, LocomotionEnv) and batched.num_envs == 4
    assert batched.single_observation_space.shape == (53,)
    batched.close()


def test_normalized_actions_map_minus_one_to_one_onto_each_motors_range():
    plain = gym.make("mademos/quadruped_flat-v0")
    normalized = gym.make("mademos/quadruped_flat-v0", normalize_actions=True)
    space = plain.action_space
    assert normalized.action_space.low.tolist() == [-1.0] * 12
    assert normalized.action_space.high.tolist() == [1.0] * 12
    for plain_action, action in [
        (space.low, -1.0),
        (space.high, 1.0),
        ((space.low + space.high) / 2, 0.0),
    ]:
        a, _ = plain.reset(seed=3)
        b, _ = normalized.reset(seed=3)
        a, *_ = plain.step(plain_action)
        b, *_ = normalized.step(np.full(12, action))
        np.testing.assert_allclose(a, b, rtol=1e-6, atol=1e-6)
    plain.close()
    normalized.close()


def test_stable_baselines3_accepts_the_single_robot_env_and_trains_on_it():
    checker = pytest.importorskip("stable_baselines3.common.env_checker")
    from stable_baselines3 import PPO

    env = gym.make("mademos/quadruped_flat-v0", normalize_actions=True)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # SB3's checker warns of nothing
        checker.check_env(env.unwrapped)
    model = PPO("MlpPolicy", env, n_steps=32, batch_size=32, n_epochs=1, device="cpu")
    model.learn(total_timesteps=64)
    action, _ = model.predict(env.reset(seed=0)[0], deterministic=True)
    assert action.shape == (12,)
    env.close()
