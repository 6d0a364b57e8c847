"""Configured malfunctions (`malfunctions=[...]`): each changes exactly what it should, in the
batched, the multi-agent and the PettingZoo env."""

from __future__ import annotations

import numpy as np
import pytest

from mademos import ConfigError
from mademos.envs import BatchedMultiAgentEnv, make, parallel_env

CALF = "FL_calf_joint"


def noisy(level=0.3, **where):
    return [{"kind": "noise", "level": level, **(where or {"motors": [CALF]})}]


def stuck(level=0.3, **where):
    return [{"kind": "stuck", "level": level, **(where or {"motors": [CALF]})}]


def step_both(clean, broken, steps=30, seed=0):
    """Steps both envs with the same random actions; yields their observations."""
    rng = np.random.default_rng(seed)
    for _ in range(steps):
        actions = rng.normal(0.0, 0.5, size=clean.action_space.shape)
        yield clean.step(actions)[0], broken.step(actions)[0]


def test_noise_changes_only_that_motors_observation_with_its_spread_and_no_physics():
    clean = make("quadruped_flat", num_envs=64, seed=0)
    broken = make("quadruped_flat", num_envs=64, seed=0, malfunctions=noisy(0.3))
    clean.reset(seed=0)
    broken.reset(seed=0)
    m = clean.robot.motors.index(CALF)
    layout = clean.layout
    position, velocity = layout.slices["joint_pos"].start + m, layout.slices["joint_vel"].start + m
    differences = []
    for a, b in step_both(clean, broken):
        changed = np.flatnonzero(np.any(a != b, axis=0))
        assert set(changed) == {position, velocity}
        differences.append(b - a)
        np.testing.assert_array_equal(clean.sim.state, broken.sim.state)  # physics untouched
    differences = np.concatenate(differences)
    assert differences[:, position].std() == pytest.approx(0.3, rel=0.1)
    scale = clean.config.dof_vel_scale  # velocities are observed scaled
    assert differences[:, velocity].std() == pytest.approx(0.3 * scale, rel=0.1)
    clean.close()
    broken.close()


def test_a_stuck_motor_does_not_move_whatever_the_action_and_the_others_follow_theirs():
    env = make("quadruped_flat", num_envs=4, seed=0, malfunctions=stuck(0.3))
    env.reset(seed=0)
    m = env.robot.motors.index(CALF)
    held = env.default_pose[m] + 0.3
    knee = env.robot.motors.index("FR_calf_joint")
    positions = []
    for action in (env.action_high, env.action_low):
        for _ in range(25):
            env.step(np.tile(action, (4, 1)))
        q, _ = env.kinematics.joints()
        assert q[:, m] == pytest.approx(held, abs=0.03)
        positions.append(q[:, knee].copy())
    assert np.all(positions[0] - positions[1] > 0.3)  # the free knee follows its command
    env.close()


def test_a_branch_breaks_all_its_motors():
    env = make("quadruped_flat", num_envs=2, seed=0, malfunctions=stuck(0.0, branch="RL_leg"))
    held = [env.robot.motors[i] for i in np.flatnonzero(env.malfunctions.stuck)]
    assert held == list(env.robot.branches["RL_leg"])
    env.close()


def test_the_multi_agent_view_shows_the_noise_to_the_broken_leg_only():
    clean = BatchedMultiAgentEnv(make("quadruped_flat", num_envs=8, seed=0))
    broken = BatchedMultiAgentEnv(make("quadruped_flat", num_envs=8, seed=0, malfunctions=noisy()))
    a, _ = clean.reset(seed=0)
    b, _ = broken.reset(seed=0)
    assert not np.array_equal(a["FL_leg"], b["FL_leg"])
    for agent in ("FR_leg", "RL_leg", "RR_leg"):
        np.testing.assert_array_equal(a[agent], b[agent])
    clean.close()
    broken.close()


def test_the_pettingzoo_env_takes_the_same_malfunctions():
    env = parallel_env("quadruped_flat", malfunctions=stuck(0.3), seed=0)
    env.reset(seed=0)
    actions = {agent: np.zeros(env.action_space(agent).shape) for agent in env.agents}
    for _ in range(15):
        env.step(actions)
    inner = env.batched.env
    m = inner.robot.motors.index(CALF)
    assert inner.kinematics.joints()[0][0, m] == pytest.approx(
        inner.default_pose[m] + 0.3, abs=0.03
    )
    env.close()


@pytest.mark.parametrize(
    ("malfunctions", "message"),
    [
        (stuck(0.3, motors=["FL_elbow"]), "unknown motor 'FL_elbow'; motors: FL_hip_joint"),
        (stuck(0.3, branch="tail"), "unknown branch 'tail'; branches: FL_leg"),
        (stuck(5.0), "stuck level 5.0 puts FL_calf_joint at"),
        (noisy(-0.1), "a noise level is a standard deviation"),
        ([{"kind": "melted", "motors": [CALF]}], "kind must be noise or stuck"),
        ([{"kind": "noise", "level": 0.1}], "names its motors or one branch"),
    ],
)
def test_bad_malfunctions_are_one_clear_error(malfunctions, message):
    with pytest.raises(ConfigError, match=message):
        make("quadruped_flat", malfunctions=malfunctions)
