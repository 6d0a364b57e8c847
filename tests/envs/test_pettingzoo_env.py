"""PettingZoo's own checks on every registered env, in both action modes, and what the env
reports when an episode ends."""

from __future__ import annotations

import numpy as np
import pytest
from pettingzoo.test import api_test, parallel_api_test, parallel_seed_test, render_test
from pettingzoo.utils.conversions import parallel_to_aec

from mademos.envs import make, parallel_env, registered
from mademos.errors import ConfigError

CASES = [(name, mode) for name in registered() for mode in ("global", "local")]
pytestmark = pytest.mark.filterwarnings("ignore:.*(infinity|recommend agents).*:UserWarning")


@pytest.mark.parametrize(("name", "mode"), CASES)
def test_parallel_api(name, mode):
    parallel_api_test(parallel_env(name, action_mode=mode, seed=0), num_cycles=60)


@pytest.mark.parametrize(("name", "mode"), CASES)
def test_aec_api(name, mode):
    api_test(parallel_to_aec(parallel_env(name, action_mode=mode, seed=0)), num_cycles=20)


@pytest.mark.parametrize(("name", "mode"), CASES)
def test_seeded_resets_are_reproducible(name, mode):
    parallel_seed_test(lambda: parallel_env(name, action_mode=mode))


@pytest.mark.parametrize(("name", "mode"), CASES)
def test_rgb_array_rendering(name, mode):
    def make(render_mode=None):
        # render_test first builds the env with "human" only to read its render modes
        mode_we_have = render_mode if render_mode == "rgb_array" else None
        return parallel_to_aec(parallel_env(name, action_mode=mode, render_mode=mode_we_have))

    render_test(make)


def test_observations_are_float32_in_their_spaces():
    env = parallel_env("humanoid_flat", action_mode="local", seed=0)
    obs, infos = env.reset(seed=3)
    assert (
        set(obs) == set(env.possible_agents) == {"left_arm", "right_arm", "left_leg", "right_leg"}
    )
    for _ in range(5):
        for agent, value in obs.items():
            assert value.dtype == np.float32 and env.observation_space(agent).contains(value)
        actions = {a: env.action_space(a).sample() for a in env.agents}
        obs, rewards, _, _, infos = env.step(actions)
    assert len({rewards[a] for a in env.agents}) == 1  # the reward is shared
    assert env.state().shape == env.state_space.shape
    assert "reward_terms" in infos["left_leg"]
    env.close()


def test_agents_leave_when_the_episode_ends():
    env = parallel_env("quadruped_flat", seed=0, episode_length_s=0.06)
    env.reset(seed=0)
    zero = {a: np.zeros(env.action_space(a).shape) for a in env.possible_agents}
    for _ in range(2):
        _, _, _, truncations, _ = env.step(zero)
        assert not any(truncations.values()) and env.agents
    _, _, _, truncations, _ = env.step(zero)
    assert all(truncations.values()) and env.agents == []
    with pytest.raises(RuntimeError, match="reset"):
        env.step(zero)
    env.reset()
    assert env.agents == env.possible_agents
    env.close()


@pytest.mark.parametrize("mode", ["global", "local"])
def test_the_last_observation_of_an_episode_is_its_true_final_one(mode):
    # a twin batched env with a long episode, stepped in lockstep, never resets: its
    # observation at the terminal step is the episode's true last one
    env = parallel_env("quadruped_flat", action_mode=mode, seed=0, episode_length_s=0.06)
    twin = make("quadruped_flat", num_envs=1, seed=0, sim={"nthread": 1})
    env.reset(seed=0)
    twin.reset(seed=0)
    rng = np.random.default_rng(0)
    for _ in range(3):
        actions = {a: rng.uniform(-0.5, 0.5, env.action_space(a).shape) for a in env.agents}
        obs, _, _, truncations, _ = env.step(actions)
        batched = {a: action[None] for a, action in actions.items()}
        expected, *_ = twin.step(env.batched.actions.combine(batched, 1))
        for agent, index in env.batched.observation_index.items():
            np.testing.assert_array_equal(obs[agent], expected[0, index])
    assert all(truncations.values())
    # ... and not the observation of the next episode, which the batched env already holds
    after_reset = env.batched.split(env.batched.env.episode.obs)
    for agent in env.possible_agents:
        assert not np.allclose(obs[agent], after_reset[agent][0])
    env.close()
    twin.close()


def test_rendered_frames_show_the_robot_and_follow_its_motion():
    env = parallel_env("humanoid_flat", render_mode="rgb_array", seed=0)
    env.reset(seed=0)
    first = env.render()
    assert first.dtype == np.uint8 and first.shape[2] == 3
    assert first.std() > 10  # not a blank or constant image
    bend = {a: np.full(env.action_space(a).shape, 0.3, dtype=np.float32) for a in env.agents}
    for _ in range(8):  # every joint bent away from the standing pose, still upright
        env.step(bend)
    assert env.agents
    moved = env.render()
    changed = np.abs(moved.astype(int) - first.astype(int)).max(axis=2) > 30
    assert changed.mean() > 0.005  # the limbs moved in the picture
    env.close()


def test_max_cycles_truncates_episodes_as_pettingzoo_envs_do():
    env = parallel_env("quadruped_flat", max_cycles=7)
    env.reset(seed=0)
    steps = 0
    while env.agents:
        *_, truncations, _ = env.step({a: np.zeros(env.action_space(a).shape) for a in env.agents})
        steps += 1
    assert steps == 7 and all(truncations.values())
    assert env.metadata["name"] == "mademos_quadruped_flat_v0"
    env.close()
    with pytest.raises(ConfigError, match="max_cycles must be at least 1"):
        parallel_env("quadruped_flat", max_cycles=0)


def test_human_rendering_without_a_display_is_one_clear_error(monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    with pytest.raises(ConfigError, match="needs a display"):
        parallel_env("quadruped_flat", render_mode="human")
    with pytest.raises(ConfigError, match="render_mode must be"):
        parallel_env("quadruped_flat", render_mode="video")
