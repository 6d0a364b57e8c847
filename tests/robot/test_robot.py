"""`Robot`: motors, limits, standing pose, bundled assets."""

from __future__ import annotations

import numpy as np
import pytest

from mademos import ConfigError, Robot, UrdfError
from mademos.robot.urdf import UrdfWarning
from tests.conftest import INERTIAL, urdf_text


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


def humanoid_legs_with_sole_frames(*extra_joints: tuple[str, str, str, str]) -> str:
    """Two legs whose leaves are `*_sole` frame links (no collision), like Romeo or Talos."""
    joints = list(extra_joints)
    for side in ("l", "r"):
        joints += [
            (f"{side}_hip", "revolute", "pelvis", f"{side}_thigh"),
            (f"{side}_knee", "revolute", f"{side}_thigh", f"{side}_foot"),
            (f"{side}_sole_joint", "fixed", f"{side}_foot", f"{side}_sole"),
        ]
    frame = INERTIAL.format(mass=0, i=0)  # a massless frame, as URDF exporters write them
    return urdf_text(joints, link_xml={"l_sole": frame, "r_sole": ""})


def test_derived_feet_move_up_from_frame_links_to_links_with_collision_geometry(write_urdf):
    robot = Robot.from_urdf(write_urdf(humanoid_legs_with_sole_frames()))
    assert robot.feet == ("l_foot", "r_foot")


def test_an_explicit_foot_without_collision_geometry_is_refused(write_urdf):
    path = write_urdf(humanoid_legs_with_sole_frames())
    with pytest.raises(ConfigError) as info:
        Robot.from_urdf(path, feet=["l_sole", "r_foot"])
    message = str(info.value)
    for fragment in (
        "'l_sole'",
        str(path),
        "no collision geometry",
        "'l_foot'",
        "feet=[...]",
        "feet:",
    ):
        assert fragment in message


def gripper(multiplier: float = -1.0, offset: float = 0.0) -> str:
    """An arm whose gripper has a right finger mimicking the left one."""
    text = urdf_text(
        [
            ("shoulder", "revolute", "base", "upper_arm"),
            ("elbow", "revolute", "upper_arm", "hand"),
            ("left_finger_joint", "prismatic", "hand", "left_finger"),
            ("right_finger_joint", "prismatic", "hand", "right_finger"),
        ]
    )
    mimic = f'<mimic joint="left_finger_joint" multiplier="{multiplier}" offset="{offset}"/>'
    return text.replace('<child link="right_finger"/>', f'<child link="right_finger"/>{mimic}')


def test_a_mimic_joint_is_neither_a_motor_nor_in_a_branch(write_urdf):
    robot = Robot.from_urdf(write_urdf(gripper(-2.0, 0.1)))
    assert robot.motors == ("shoulder", "elbow", "left_finger_joint")
    assert robot.branches == {"arm": ("shoulder", "elbow", "left_finger_joint")}
    mimic = robot.mimics["right_finger_joint"]
    assert (mimic.leader, mimic.multiplier, mimic.offset) == ("left_finger_joint", -2.0, 0.1)


def test_equal_lower_and_upper_limits_mean_unlimited_with_a_warning(write_urdf):
    path = write_urdf([("knee", "revolute", "base", "shin")])
    path.write_text(path.read_text().replace('lower="-1" upper="1"', 'lower="0" upper="0"'))
    with pytest.warns(UrdfWarning, match="joint 'knee' has lower limit = upper limit"):
        knee = Robot.from_urdf(path).joints["knee"]
    assert (knee.lower, knee.upper) == (-np.inf, np.inf)


def test_a_robot_without_collision_geometry_still_divides_but_has_no_feet(write_urdf):
    path = write_urdf(
        [("left_knee", "revolute", "base", "shin")], link_xml={"base": "", "shin": ""}
    )
    robot = Robot.from_urdf(path)
    assert robot.branches == {"left_leg": ("left_knee",)}
    with pytest.raises(UrdfError, match="neither it nor a link above it has collision geometry"):
        _ = robot.feet
