"""The derived reference gait: trot and alternation from the branch structure, swings whose
directions come from the kinematics."""

from __future__ import annotations

import numpy as np
import pytest

from mademos.envs.derived_gait import derive_gait
from mademos.envs.registry import env_config
from mademos.envs.standing_pose import PoseKinematics, derive_standing_pose
from mademos.robot import Robot
from tests.envs.test_standing_pose import model_of
from tests.real_robots import needs_real_robots

CLOCK = np.linspace(0.0, 1.0, 40, endpoint=False)


def gait_of(robot: Robot, angles=None) -> dict:
    model = model_of(robot)
    pose = derive_standing_pose(model, robot, angles=angles)
    return derive_gait(PoseKinematics(model, robot), robot, pose, period=0.5)


def offsets(swing: dict) -> np.ndarray:
    """A swing's offset from the standing angle over one cycle [40]."""
    return swing["amplitude"] * np.sin(2 * np.pi * (CLOCK + swing["phase"]))


@pytest.mark.parametrize("name", ["quadruped", "humanoid"])
def test_on_the_bundled_robots_it_swings_the_way_their_hand_written_gaits_do(name):
    robot = Robot.bundled(name)
    derived = gait_of(robot, angles=dict(zip(robot.motors, robot.default_pose, strict=True)))
    written = env_config(f"{name}_flat").gait
    assert derived["feet"] == {f: p for f, p in written.feet.items()} or (
        # the same alternation, started on the other foot
        {f: (p + 0.5) % 1 for f, p in derived["feet"].items()} == written.feet
    )
    shift = 0.0 if derived["feet"] == written.feet else 0.5
    assert set(derived["joints"]) == set(written.joints)
    for motor, swing in derived["joints"].items():
        hand = written.joints[motor]
        mine = offsets({**swing, "phase": swing["phase"] - shift})
        theirs = offsets({"amplitude": hand.amplitude, "phase": hand.phase})
        # same direction at every point of the cycle (sizes are the rule's own)
        assert np.all(np.sign(np.round(mine, 6)) == np.sign(np.round(theirs, 6))), motor


def test_four_real_legs_trot_and_two_alternate():
    needs_real_robots()
    go1 = env_config("go1_flat").gait.feet
    assert go1["FL_foot"] == go1["RR_foot"] != go1["FR_foot"] == go1["RL_foot"]
    g1 = env_config("g1_flat").gait
    assert abs(g1.feet["left_ankle_roll_link"] - g1.feet["right_ankle_roll_link"]) == 0.5
    # each arm swings against the leg on its side
    for side in ("left", "right"):
        arm = g1.joints[f"{side}_shoulder_pitch_joint"]
        hip = g1.joints[f"{side}_hip_pitch_joint"]
        assert (arm.phase - hip.phase) % 1.0 == pytest.approx(0.5)


def test_a_quadrupeds_arm_holds_its_pose():
    needs_real_robots()
    joints = env_config("b1_z1_flat").gait.joints
    arm = Robot.resolve("b1_z1").branches["gripperMover"]
    assert not set(arm) & set(joints)


def test_the_period_scales_with_the_legs_pendulum_time():
    needs_real_robots()
    go1, b1 = env_config("go1_flat"), env_config("b1_z1_flat")
    ratio = b1.gait.period / go1.gait.period
    assert ratio == pytest.approx(np.sqrt(0.74 / 0.446), rel=0.05)
