"""Branch division (paper, Methods, "Division Rules") on bundled robots and tricky trees."""

from __future__ import annotations

import pytest

from mademos import ConfigError, Robot

R, F = "revolute", "fixed"


@pytest.mark.parametrize(
    ("name", "motors", "branches"),
    [
        ("quadruped", 12, {"FL_leg": 3, "FR_leg": 3, "RL_leg": 3, "RR_leg": 3}),
        ("humanoid", 16, {"left_arm": 3, "right_arm": 3, "left_leg": 5, "right_leg": 5}),
        ("quadruped_arm", 15, {"FL_leg": 3, "FR_leg": 3, "RL_leg": 3, "RR_leg": 3, "arm": 3}),
    ],
)
def test_bundled_robots_divide_as_in_the_paper(name, motors, branches):
    robot = Robot.bundled(name)
    assert robot.num_motors == motors
    assert {b: len(js) for b, js in robot.branches.items()} == branches
    assert list(robot.branches) == list(branches)  # stable, document order
    covered = [m for js in robot.branches.values() for m in js]
    assert sorted(covered) == sorted(robot.motors)  # no overlap on these robots


def test_humanoid_leg_is_root_to_leaf_in_order():
    robot = Robot.bundled("humanoid")
    assert robot.branches["left_leg"] == (
        "left_hip_yaw",
        "left_hip_roll",
        "left_hip_pitch",
        "left_knee",
        "left_ankle_pitch",
    )
    assert robot.motors[:3] == ("left_shoulder_pitch", "left_shoulder_roll", "left_elbow")


def test_fixed_joints_are_walked_through(write_urdf):
    path = write_urdf(
        [
            ("mount", F, "base", "bracket"),
            ("left_hip", R, "bracket", "left_thigh"),
            ("left_knee", R, "left_thigh", "left_shin"),
            ("left_toe_fixed", F, "left_shin", "left_toe"),
            ("right_hip", R, "base", "right_thigh"),
        ]
    )
    robot = Robot.from_urdf(path)
    assert robot.motors == ("left_hip", "left_knee", "right_hip")
    assert robot.branches == {"left_leg": ("left_hip", "left_knee"), "right_leg": ("right_hip",)}


def test_overlapping_branches_share_the_waist(write_urdf):
    path = write_urdf(
        [
            ("waist", R, "pelvis", "chest"),
            ("left_shoulder", R, "chest", "left_upper"),
            ("left_elbow", R, "left_upper", "left_lower"),
            ("right_shoulder", R, "chest", "right_upper"),
            ("right_elbow", R, "right_upper", "right_lower"),
        ]
    )
    robot = Robot.from_urdf(path)
    assert robot.branches == {
        "left_arm": ("waist", "left_shoulder", "left_elbow"),
        "right_arm": ("waist", "right_shoulder", "right_elbow"),
    }


def test_subset_path_and_motorless_leaf_are_dropped(write_urdf):
    path = write_urdf(
        [
            ("camera_mount", F, "base", "camera"),  # motorless leaf
            ("arm_yaw", R, "base", "turret"),
            ("arm_lamp_fixed", F, "turret", "lamp"),  # path {arm_yaw} is a subset of the arm's path
            ("arm_pitch", R, "turret", "upper"),
            ("arm_elbow", R, "upper", "lower"),
        ]
    )
    robot = Robot.from_urdf(path)
    assert robot.branches == {"arm": ("arm_yaw", "arm_pitch", "arm_elbow")}


def test_identical_paths_are_merged(write_urdf):
    path = write_urdf(
        [
            ("FL_hip", R, "trunk", "FL_thigh"),
            ("FL_toe_fixed", F, "FL_thigh", "FL_toe"),
            ("FL_heel_fixed", F, "FL_thigh", "FL_heel"),
        ]
    )
    robot = Robot.from_urdf(path)
    assert robot.branches == {"FL_leg": ("FL_hip",)}


def test_unnamed_limbs_fall_back_to_leaf_names_and_stay_unique(write_urdf):
    path = write_urdf([("j1", R, "base", "a"), ("j2", R, "base", "b")])
    robot = Robot.from_urdf(path)
    assert robot.branches == {"j1": ("j1",), "j2": ("j2",)}
    again = Robot.from_urdf(path)
    assert list(again.branches) == list(robot.branches)


def test_custom_mapping_overrides_division():
    robot = Robot.bundled(
        "humanoid",
        branches={
            "arms": [
                "right_elbow",
                "left_shoulder_pitch",
                "left_shoulder_roll",
                "left_elbow",
                "right_shoulder_pitch",
                "right_shoulder_roll",
            ],
            "legs": [
                m
                for m in Robot.bundled("humanoid").motors
                if "hip" in m or "knee" in m or "ankle" in m
            ],
        },
    )
    assert list(robot.branches) == ["arms", "legs"]
    assert robot.branches["arms"][0] == "left_shoulder_pitch"  # put in motor order
    assert len(robot.branches["legs"]) == 10


@pytest.mark.parametrize(
    ("mapping", "message"),
    [
        ({"arm": ["not_a_joint"]}, "not motors"),
        ({}, "empty"),
        ({"legs": ["FL_hip_joint"]}, "in no branch"),
        ({"legs": []}, "no joints"),
    ],
)
def test_custom_mapping_is_validated(mapping, message):
    with pytest.raises(ConfigError, match=message):
        Robot.bundled("quadruped", branches=mapping)
