"""Branches as agents: summing (global) and scattering (local) actions, trajectories, errors."""

from __future__ import annotations

import numpy as np
import pytest

from mademos.envs import BatchedMultiAgentEnv, make, parallel_env
from mademos.envs.multiagent import BranchActions
from mademos.errors import MademosError

R = "revolute"
WAIST_ROBOT = [
    ("waist", R, "pelvis", "chest"),
    ("left_shoulder", R, "chest", "left_upper"),
    ("left_elbow", R, "left_upper", "left_lower"),
    ("right_shoulder", R, "chest", "right_upper"),
]


@pytest.fixture
def waist_env(write_urdf):
    env = make("terrain", num_envs=2, seed=0, urdf=write_urdf(WAIST_ROBOT), terrain=None)
    yield env
    env.close()


def test_global_mode_sums_every_agents_full_action(waist_env):
    actions = BranchActions(waist_env, "global")
    assert actions.agents == ["left_arm", "right_arm"]
    left = np.array([[1.0, 2.0, 3.0, 4.0], [0.0, 0.0, 0.0, 0.0]])
    right = np.array([[0.5, 0.5, 0.5, 0.5], [1.0, -1.0, 2.0, -2.0]])
    np.testing.assert_allclose(
        actions.combine({"left_arm": left, "right_arm": right}, 2), left + right
    )


def test_local_mode_scatters_and_sums_the_shared_waist(waist_env):
    actions = BranchActions(waist_env, "local")
    motors = waist_env.robot.motors  # waist, left_shoulder, left_elbow, right_shoulder
    assert waist_env.robot.branches == {
        "left_arm": ("waist", "left_shoulder", "left_elbow"),
        "right_arm": ("waist", "right_shoulder"),
    }
    left = np.array([[1.0, 2.0, 3.0]] * 2)
    right = np.array([[10.0, 20.0]] * 2)
    robot = actions.combine({"left_arm": left, "right_arm": right}, 2)
    expected = dict(zip(motors, [1.0 + 10.0, 2.0, 3.0, 20.0], strict=True))
    np.testing.assert_allclose(robot[0], [expected[m] for m in motors])


def test_bounds_are_per_motor():
    env = make("quadruped_flat", num_envs=1, seed=0)
    ma = BatchedMultiAgentEnv(env, "local")
    space = ma.action_space("FL_leg")
    scale = env.config.control.action_scale
    knee = env.robot.joints["FL_calf_joint"]
    hip = env.robot.joints["FL_hip_joint"]
    assert space.high[2] == pytest.approx((knee.upper - knee.default) / scale)
    assert space.low[0] == pytest.approx((hip.lower - hip.default) / scale)
    assert space.high[0] != space.high[2]
    assert BatchedMultiAgentEnv(env, "global").action_space("FL_leg").shape == (12,)
    env.close()


@pytest.mark.parametrize(
    ("actions", "message"),
    [
        ({"left_arm": np.zeros((2, 4))}, "missing"),
        (
            {"left_arm": np.zeros((2, 4)), "right_arm": np.zeros((2, 4)), "tail": np.zeros((2, 4))},
            "unknown",
        ),
        ({"left_arm": np.zeros((2, 3)), "right_arm": np.zeros((2, 4))}, "shape"),
        ({"left_arm": np.full((2, 4), np.nan), "right_arm": np.zeros((2, 4))}, "NaN"),
        (
            {"left_arm": np.full((2, 4), 1e308), "right_arm": np.full((2, 4), 1e308)},
            "the sum of the agents' actions overflows; largest magnitudes: left_arm 1e[+]308, "
            "right_arm 1e[+]308",
        ),
    ],
)
def test_bad_actions_get_a_clear_error(waist_env, actions, message):
    with pytest.raises(ValueError, match=message):
        BatchedMultiAgentEnv(waist_env, "global").step(actions)


def test_batched_dicts_and_state():
    env = BatchedMultiAgentEnv(make("humanoid_flat", num_envs=3, seed=0), "local")
    obs, _ = env.reset(seed=0)
    assert {a: o.shape for a, o in obs.items()} == {
        "left_arm": (3, 14),
        "right_arm": (3, 14),
        "left_leg": (3, 20),
        "right_leg": (3, 20),
    }
    actions = {a: np.zeros((3, env.action_space(a).shape[0])) for a in env.agents}
    _, rewards, terminations, truncations, _ = env.step(actions)
    np.testing.assert_array_equal(rewards["left_arm"], rewards["right_leg"])
    assert terminations["left_leg"].shape == truncations["left_leg"].shape == (3,)
    assert env.state().shape == (3, env.state_space.shape[0])
    env.close()


@pytest.mark.parametrize("mode", ["global", "local"])
def test_single_robot_env_matches_the_batched_env_with_one_robot(mode):
    single = parallel_env("quadruped_terrain", action_mode=mode, seed=0)
    batched = BatchedMultiAgentEnv(
        make("quadruped_terrain", num_envs=1, seed=0, sim={"nthread": 1}), mode
    )
    obs_single, _ = single.reset(seed=7)
    obs_batched, _ = batched.reset(seed=7)
    rng = np.random.default_rng(0)
    for _ in range(30):
        for agent in single.possible_agents:
            np.testing.assert_array_equal(obs_single[agent], obs_batched[agent][0])
        actions = {a: rng.normal(size=single.action_space(a).shape) for a in single.possible_agents}
        obs_single, rewards, *_ = single.step(actions)
        obs_batched, batched_rewards, *_ = batched.step({a: v[None] for a, v in actions.items()})
        assert rewards["FL_leg"] == batched_rewards["FL_leg"][0]
    single.close()
    batched.close()


def test_an_unknown_agent_is_a_clear_key_error(waist_env):
    batched = BatchedMultiAgentEnv(waist_env, "global")
    single = parallel_env("humanoid_flat")
    humanoid = "left_arm, right_arm, left_leg, right_leg"
    for env, agents in ((batched, "left_arm, right_arm"), (single, humanoid)):
        for space in (env.observation_space, env.action_space):
            with pytest.raises(KeyError) as error:
                space("tail")
            assert isinstance(error.value, MademosError)
            assert str(error.value).startswith(f"unknown agent 'tail'; agents: {agents}")
    single.close()
