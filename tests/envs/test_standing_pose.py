"""The derived standing pose: legs found, angles inside limits, feet on the ground, centre of
mass over the support polygon."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from mademos.envs.builder import BuilderConfig, build_spec
from mademos.envs.standing_pose import derive_standing_pose, find_legs
from mademos.errors import UrdfError
from mademos.robot import Robot
from tests.real_robots import NAMED, needs_real_robots, quadruped_urdf


def model_of(robot: Robot):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return build_spec(robot, BuilderConfig(armature=0.0)).compile()


def cross(a, b) -> float:
    """The z component of the cross product of two 2D vectors."""
    return float(a[0] * b[1] - a[1] * b[0])


def inside_hull(point: np.ndarray, points: np.ndarray) -> bool:
    """Whether a 2D point lies inside the convex hull of points [P, 2] (by the hull's edges)."""
    hull = sorted(map(tuple, points))

    def half(chain):
        out = []
        for p in chain:
            while (
                len(out) >= 2 and cross(np.subtract(out[-1], out[-2]), np.subtract(p, out[-2])) <= 0
            ):
                out.pop()
            out.append(p)
        return out

    ring = half(hull)[:-1] + half(hull[::-1])[:-1]
    return all(
        cross(np.subtract(b, a), np.subtract(point, a)) > 0
        for a, b in zip(ring, ring[1:] + ring[:1], strict=True)
    )


@pytest.fixture(scope="module", params=NAMED)
def derived(request):
    needs_real_robots()
    robot = Robot.resolve(request.param)
    model = model_of(robot)
    return robot, model, derive_standing_pose(model, robot)


def test_the_legs_are_the_branches_that_reach_the_ground(derived):
    robot, _, pose = derived
    legs = {leg.branch for leg in pose.legs}
    expected = {"go1": 4, "g1": 2, "b1_z1": 4}[robot.name]
    assert len(legs) == expected
    assert all("leg" in branch for branch in legs)  # arms and the Z1 are not legs


def test_every_angle_is_inside_its_limits(derived):
    robot, _, pose = derived
    for motor, angle in pose.angles.items():
        joint = robot.joints[motor]
        assert joint.lower <= angle <= joint.upper, motor


def test_the_feet_are_on_the_ground_and_level(derived):
    _, _, pose = derived
    heights = pose.foot_points[:, 2]
    assert heights.min() == pytest.approx(0.0, abs=1e-9)
    assert heights.max() < 0.003  # every foot, every contact point of a flat foot


def test_the_centre_of_mass_is_over_the_support_polygon(derived):
    _, _, pose = derived
    points = pose.foot_points[:, :2]
    assert inside_hull(pose.com[:2], points)
    # and near its middle, not at an edge: within a quarter of its extent
    middle = 0.5 * (points.min(axis=0) + points.max(axis=0))
    assert np.all(np.abs(pose.com[:2] - middle) < 0.25 * np.ptp(points, axis=0))


def test_the_knees_bend(derived):
    robot, model, pose = derived
    zero = derive_standing_pose(model, robot, angles={})
    assert pose.base_height < 0.98 * zero.base_height  # lower than straight legs


def test_the_bundled_quadrupeds_pose_comes_out_near_its_hand_written_one():
    robot = Robot.bundled("quadruped")
    pose = derive_standing_pose(model_of(robot), robot)
    for motor in robot.motors:
        assert pose.angles[motor] == pytest.approx(robot.joints[motor].default, abs=0.3), motor


def test_given_feet_and_angles_are_used(write_urdf):
    robot = Robot.from_urdf(write_urdf(quadruped_urdf()))
    model = model_of(robot)
    pose = derive_standing_pose(
        model, robot, feet=["FL_foot", "FR_foot", "RL_foot", "RR_foot"], angles={"FL_knee": -1.0}
    )
    assert [leg.foot for leg in pose.legs] == ["FL_foot", "FR_foot", "RL_foot", "RR_foot"]
    assert pose.angles["FL_knee"] == -1.0 and pose.angles["FR_knee"] == 0.0


def test_a_robot_without_legs_is_told_so(write_urdf):
    robot = Robot.from_urdf(write_urdf(quadruped_urdf(legs=False)))
    with pytest.raises(UrdfError, match="has no legs: no branch's end reaches the ground"):
        find_legs(model_of(robot), robot)


def test_feet_that_end_no_leg_are_told_so(write_urdf):
    robot = Robot.from_urdf(write_urdf(quadruped_urdf()))
    with pytest.raises(UrdfError, match=r"feet \['FL_shin'\] do not end a branch"):
        find_legs(model_of(robot), robot, feet=["FL_shin"])


def test_a_robot_without_collision_geometry_is_told_so(write_urdf):
    bare = quadruped_urdf().replace("<collision>", "<!--").replace("</collision>", "-->")
    robot = Robot.from_urdf(write_urdf(bare))
    with pytest.raises(UrdfError, match="has no collision geometry to stand on"):
        find_legs(model_of(robot), robot)
