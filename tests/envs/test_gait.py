"""The reference gait against hand computations: the clock and its (sin, cos) observation, joint
targets at given phases, the stance pattern with duty and per-foot offsets, and the env's use of
them."""

from __future__ import annotations

import numpy as np
import pytest

from mademos.envs import make
from mademos.envs.config import GaitConfig, JointGait
from mademos.envs.gait import ReferenceGait

MOTORS = ("hip", "knee", "ankle")
DEFAULT = np.array([0.1, -0.5, 0.3])
FEET = ("left", "right")


def gait(**config) -> ReferenceGait:
    """A gait over 3 motors (knee swinging 0.2 rad a quarter cycle ahead, hip 0.1 rad behind by
    half a cycle, ankle still) and 2 feet (right half a cycle after left), duty 0.6."""
    joints = {"knee": JointGait(amplitude=0.2, phase=0.25), "hip": JointGait(0.1, -0.5)}
    defaults = {"period": 0.5, "joints": joints, "feet": {"left": 0.0, "right": 0.5}, "duty": 0.6}
    return ReferenceGait(GaitConfig(**(defaults | config)), MOTORS, DEFAULT, FEET)


def test_the_clock_wraps_every_period():
    times = np.array([0.0, 0.125, 0.25, 0.5, 0.6, 1.375])
    np.testing.assert_allclose(gait().clock(times), [0.0, 0.25, 0.5, 0.0, 0.2, 0.75], atol=1e-12)


def test_the_clock_observation_is_sin_and_cos_of_the_phase_angle():
    phase = np.array([0.0, 0.25, 0.5, 0.75, 0.125])
    half = np.sqrt(0.5)
    expected = [[0, 1], [1, 0], [0, -1], [-1, 0], [half, half]]
    observation = ReferenceGait.clock_observation(phase)
    assert observation.shape == (5, 2)
    np.testing.assert_allclose(observation, expected, atol=1e-12)


def test_joint_targets_at_given_phases():
    phase = np.array([0.0, 0.25, 0.5])
    # knee: -0.5 + 0.2 sin(2 pi (p + 0.25)); hip: 0.1 + 0.1 sin(2 pi (p - 0.5)); ankle: 0.3
    expected = [[0.1, -0.3, 0.3], [0.0, -0.5, 0.3], [0.1, -0.7, 0.3]]
    np.testing.assert_allclose(gait().joint_targets(phase), expected, atol=1e-12)


def test_stance_follows_duty_and_foot_offsets():
    phase = np.array([0.0, 0.3, 0.55, 0.7, 0.95])
    # left in stance while p < 0.6; right while (p + 0.5) mod 1 < 0.6: p in [0, 0.1) or [0.5, 1)
    left = [True, True, True, False, False]
    right = [True, False, True, True, True]
    np.testing.assert_array_equal(gait().stance(phase), np.stack([left, right], axis=1))
    shorter = gait(duty=0.25).stance(phase)  # left while p < 0.25; right while p in [0.5, 0.75)
    np.testing.assert_array_equal(shorter, [[1, 0], [0, 0], [0, 1], [0, 1], [0, 0]])


def test_unknown_joints_and_feet_are_refused():
    with pytest.raises(ValueError, match=r"not motors: \['tail'\]"):
        gait(joints={"tail": JointGait(0.1)})
    with pytest.raises(ValueError, match=r"not feet .*\['hand'\]"):
        gait(feet={"hand": 0.0})


def test_the_env_observes_the_clock_and_rewards_against_its_gait():
    env = make("quadruped_flat", num_envs=1, seed=0)
    env.reset(seed=0)
    clock = env.layout.slices["clock"]
    period, steps = env.config.gait.period, 7
    for _ in range(steps):
        obs, *_ = env.step(np.zeros((1, 12)))
    phase = steps * env.dt / period  # 0.28 of a cycle
    np.testing.assert_allclose(
        obs[0, clock], [np.sin(2 * np.pi * phase), np.cos(2 * np.pi * phase)]
    )
    quantities = env._quantities()
    np.testing.assert_allclose(quantities.phase, [phase])
    fl_thigh = env.robot.motors.index("FL_thigh_joint")  # amplitude 0.15, phase -0.25
    q_ref = env.default_pose[fl_thigh] + 0.15 * np.sin(2 * np.pi * (phase - 0.25))
    np.testing.assert_allclose(quantities.q_ref[0, fl_thigh], q_ref)
    # trot, duty 0.5: FL and RR in stance in the first half cycle, FR and RL in the second
    np.testing.assert_array_equal(quantities.stance_ref, [[True, False, False, True]])
    env.close()
