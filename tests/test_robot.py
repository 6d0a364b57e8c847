"""`Robot`: motors, limits, standing pose, bundled assets."""

from __future__ import annotations

import numpy as np
import pytest

from mademos import ConfigError, Robot


def test_motor_limits_come_from_the_urdf():
    robot = Robot.bundled("quadruped")
    knee = robot.joints["FL_calf_joint"]
    assert (knee.lower, knee.upper) == (-2.7, -0.92)
    assert knee.effort == 33.5 and knee.velocity == 21.0
    assert knee.type == "revolute"
    assert knee.default == -1.5


@pytest.mark.parametrize("name", ["quadruped", "humanoid", "quadruped_arm"])
def test_standing_pose_is_within_limits(name):
    robot = Robot.bundled(name)
    assert robot.default_pose.shape == (robot.num_motors,)
    for motor in robot.joints.values():
        assert motor.lower <= motor.default <= motor.upper


def test_default_angle_outside_limits_is_refused():
    with pytest.raises(ConfigError, match="FL_calf_joint"):
        Robot.bundled("quadruped", default_angles={"FL_calf_joint": 0.0})


def test_default_angles_naming_unknown_joints_are_refused():
    with pytest.raises(ConfigError, match="not motors"):
        Robot.bundled("quadruped", default_angles={"tail": 0.0})


def test_unknown_bundled_robot():
    with pytest.raises(ConfigError, match="quadruped, humanoid, quadruped_arm"):
        Robot.bundled("hexapod")


def test_feet_default_to_leaves_of_leg_branches(write_urdf):
    robot = Robot.from_urdf(
        write_urdf(
            [
                ("left_hip", "revolute", "base", "left_thigh"),
                ("left_foot_fixed", "fixed", "left_thigh", "left_foot"),
                ("arm_shoulder", "revolute", "base", "arm_link"),
            ]
        )
    )
    assert robot.feet == ("left_foot",)
    assert np.array_equal(robot.motor_indices("arm"), [1])


def test_zero_default_is_clipped_into_limits(write_urdf):
    path = write_urdf([("knee", "revolute", "base", "shin")])
    path.write_text(path.read_text().replace('lower="-1" upper="1"', 'lower="0.2" upper="1"'))
    assert Robot.from_urdf(path).joints["knee"].default == 0.2
