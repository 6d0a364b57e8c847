"""A standing pose derived from a URDF: which branches are legs, where their feet touch the
ground, and the joint angles that put the feet under the hips with the knees bent.

The rule, for any legged robot with no per-robot code:

- A branch is a **leg** when its end reaches the ground: at the pose of zero angles (clipped
  into the limits) the lowest point of its end link's collision geometry lies within
  `LEG_REACH` of the robot's vertical extent above the robot's lowest point. Arms hang higher
  or fold over the body.
- A leg's **foot** is its end link with collision geometry; its **contact points** are the
  lowest points of that geometry (a sphere's bottom, a box's or a mesh's bottom corners). A foot
  with more than one contact point is flat and is kept level.
- The **leg length** is the distance from the leg's first joint to the foot at exactly zero
  angles (limits ignored: the straight leg of most URDFs), measured in the sagittal (x-z)
  plane, so that a sideways hip offset does not count.
- Each foot goes under its hip, at the same height for every foot, `crouch` times the
  shortest leg length below the hips (`STANDING_CROUCH`: two-legged robots stand nearly
  straight, as the bundled humanoid's 0.97; more legs crouch, as the bundled quadruped's
  0.73). The angles come from a bounded least-squares fit started from several points (a
  straight leg is a singular start), with a small pull towards zero angles; the knees bend
  whichever way the joint limits let the fit go.
- The feet then shift together, a few times, until their support polygon's centre lies under
  the centre of mass.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import mujoco
import numpy as np

from mademos.envs.builder import colliding_geoms
from mademos.errors import UrdfError
from mademos.robot import Robot

LEG_REACH = 0.25  # fraction of the robot's height above its lowest point that a foot may be
STANDING_CROUCH = {2: 0.96, 4: 0.75}  # hip-to-foot height over leg length, by number of legs
POSE_PULL = 0.03  # weight of the pull towards zero angles against foot errors [1/rad]
LEVEL_WEIGHT = 0.3  # weight of a flat foot's orientation error [1/rad] against its position
FIT_STARTS = 8
FIT_ITERATIONS = 60
COM_SHIFTS = 4
CONTACT_TOLERANCE = 0.002  # m: geometry points this close to the lowest are contact points


@dataclass(frozen=True)
class Leg:
    """One leg of a robot.

    Attributes:
        branch: the branch's name.
        foot: the foot link (the end link with collision geometry).
        motors: the branch's motors, root to foot.
        contacts: contact points [P, 3] in the foot's frame.
        length: hip-to-foot chain length [m] in the sagittal plane.
    """

    branch: str
    foot: str
    motors: tuple[str, ...]
    contacts: np.ndarray
    length: float

    @property
    def flat(self) -> bool:
        return len(self.contacts) > 1


@dataclass(frozen=True)
class StandingPose:
    """What the fit found.

    Attributes:
        angles: motor -> standing angle [rad].
        legs: the legs, in branch order.
        base_height: root height [m] that puts the feet on flat ground.
        foot_points: every contact point in the world [P, 3], base at `base_height`.
        com: the centre of mass [3] in the world.
    """

    angles: dict[str, float]
    legs: tuple[Leg, ...]
    base_height: float
    foot_points: np.ndarray
    com: np.ndarray


class PoseKinematics:
    """A model's kinematics with the free base upright at the origin."""

    def __init__(self, model: mujoco.MjModel, robot: Robot):
        self.model, self.robot = model, robot
        self.data = mujoco.MjData(model)
        self.qpos_id = {m: model.jnt_qposadr[model.joint(m).id] for m in robot.motors}
        self.mimics = [
            (model.jnt_qposadr[model.joint(m.name).id], self.qpos_id[m.leader], m)
            for m in robot.mimics.values()
        ]

    def set(self, angles: Mapping[str, float], height: float = 0.0) -> None:
        """Puts the motors at `angles` (others at qpos0), the base upright at `height` [m]."""
        qpos = self.model.qpos0.copy()
        qpos[:7] = [0.0, 0.0, height, 1.0, 0.0, 0.0, 0.0]
        for motor, angle in angles.items():
            qpos[self.qpos_id[motor]] = angle
        for address, leader, mimic in self.mimics:
            qpos[address] = mimic.offset + mimic.multiplier * qpos[leader]
        self.data.qpos[:] = qpos
        mujoco.mj_kinematics(self.model, self.data)
        mujoco.mj_comPos(self.model, self.data)

    def body(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        """(position [3], rotation [3, 3]) of a body in the world."""
        b = self.model.body(name).id
        return self.data.xpos[b].copy(), self.data.xmat[b].reshape(3, 3).copy()

    def anchor(self, joint: str) -> np.ndarray:
        return self.data.xanchor[self.model.joint(joint).id].copy()

    def com(self) -> np.ndarray:
        return self.data.subtree_com[self.model.body(self.robot.root).id].copy()


def zero_angles(robot: Robot) -> dict[str, float]:
    """Every motor at 0 clipped into its limits."""
    return {m: float(np.clip(0.0, j.lower, j.upper)) for m, j in robot.joints.items()}


def geom_low_points(model: mujoco.MjModel, data: mujoco.MjData, geom: int) -> np.ndarray:
    """The lowest points [P, 3] in the world of one geom: its lowest vertices (mesh), the
    lowest corners of its box (or bounding box), or its sphere's or capsule's bottom."""
    size, xpos = model.geom_size[geom], data.geom_xpos[geom]
    rotation = data.geom_xmat[geom].reshape(3, 3)
    kind = model.geom_type[geom]
    if kind == mujoco.mjtGeom.mjGEOM_SPHERE:
        points = xpos[None] - [0.0, 0.0, size[0]]
    elif kind in (mujoco.mjtGeom.mjGEOM_CAPSULE, mujoco.mjtGeom.mjGEOM_CYLINDER):
        ends = xpos[None] + np.outer([-size[1], size[1]], rotation[:, 2])
        points = ends - [0.0, 0.0, size[0]]
    elif kind == mujoco.mjtGeom.mjGEOM_MESH:
        mesh = model.geom_dataid[geom]
        start, count = model.mesh_vertadr[mesh], model.mesh_vertnum[mesh]
        points = xpos + model.mesh_vert[start : start + count] @ rotation.T
    else:
        center, half = model.geom_aabb[geom, :3], model.geom_aabb[geom, 3:]
        if kind == mujoco.mjtGeom.mjGEOM_BOX:
            center, half = np.zeros(3), size
        corners = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)])
        points = xpos + (center + corners * half) @ rotation.T
    return points[points[:, 2] <= points[:, 2].min() + CONTACT_TOLERANCE]


def body_low_points(pose: PoseKinematics, link: str) -> np.ndarray:
    """The lowest points [P, 3] in the world of a link's collision geometry."""
    model = pose.model
    geoms = np.flatnonzero(colliding_geoms(model) & (model.geom_bodyid == model.body(link).id))
    if not len(geoms):
        return np.zeros((0, 3))
    points = np.concatenate([geom_low_points(model, pose.data, g) for g in geoms])
    return points[points[:, 2] <= points[:, 2].min() + CONTACT_TOLERANCE]


def find_legs(
    model: mujoco.MjModel, robot: Robot, feet: Sequence[str] | None = None
) -> tuple[Leg, ...]:
    """The branches whose end reaches the ground at zero angles, as legs (see the module), or
    those that end at the given `feet`."""
    pose = PoseKinematics(model, robot)
    pose.set({m: 0.0 for m in robot.motors})
    straight = {leg: _reach(pose, robot, leg) for leg in robot.branches}
    pose.set(zero_angles(robot))
    robot_geoms = colliding_geoms(model)
    if not robot_geoms.any():
        raise UrdfError(robot.path, "has no collision geometry to stand on")
    low = np.concatenate(
        [geom_low_points(model, pose.data, g) for g in np.flatnonzero(robot_geoms)]
    )
    top = float((pose.data.geom_xpos[robot_geoms, 2] + model.geom_rbound[robot_geoms]).max())
    bottom = float(low[:, 2].min())
    legs = []
    for branch, motors in robot.branches.items():
        foot = _foot_link(robot, branch)
        if foot is None:
            continue
        points = body_low_points(pose, foot)
        if feet is not None and foot not in feet:
            continue
        if feet is None and points[:, 2].min() > bottom + LEG_REACH * (top - bottom):
            continue
        position, rotation = pose.body(foot)
        contacts = (points - position) @ rotation  # world -> foot frame
        legs.append(Leg(branch, foot, motors, contacts, straight[branch]))
    if feet is not None and len(legs) < len(set(feet)):
        found = {leg.foot for leg in legs}
        raise UrdfError(
            robot.path,
            f"feet {sorted(set(feet) - found)} do not end a branch (each foot is the end link "
            "of a leg branch that has collision geometry)",
        )
    if not legs:
        raise UrdfError(
            robot.path,
            "has no legs: no branch's end reaches the ground at zero joint angles (mademos "
            f"looks for branch ends within {LEG_REACH:.0%} of the robot's height of its lowest "
            "point); give the feet (`feet:`) and standing angles (`default_angles:`) yourself",
        )
    return tuple(legs)


def _foot_link(robot: Robot, branch: str) -> str | None:
    leaf = robot.branch_leaf(branch)
    while leaf is not None and not robot.urdf.link_map[leaf].collisions:
        leaf = robot.parent_link(leaf)
    # a foot below the branch's last motor, not a body link above the branch
    if leaf is None or not set(robot.motors_above(leaf)) >= set(robot.branches[branch]):
        return None
    return leaf


def _reach(pose: PoseKinematics, robot: Robot, branch: str) -> float:
    """Sagittal distance [m] from the branch's first joint to its end link's lowest point."""
    foot = _foot_link(robot, branch)
    if foot is None:
        return 0.0
    step = body_low_points(pose, foot).mean(axis=0) - pose.anchor(robot.branches[branch][0])
    return float(np.hypot(step[0], step[2]))


def derive_standing_pose(
    model: mujoco.MjModel,
    robot: Robot,
    feet: Sequence[str] | None = None,
    angles: Mapping[str, float] | None = None,
) -> StandingPose:
    """Fits the standing pose of `robot` (see the module) on its compiled model.

    Args:
        feet: the feet, instead of finding the legs.
        angles: the standing angles, instead of fitting them (motors left out: zero, clipped
            into the limits); the base height and the rest still follow from them.
    """
    legs = find_legs(model, robot, feet)
    pose = PoseKinematics(model, robot)
    if angles is not None:
        return _measured(pose, legs, {**zero_angles(robot), **angles})
    angles = zero_angles(robot)
    pose.set(angles)
    crouch = STANDING_CROUCH.get(len(legs), STANDING_CROUCH[4])
    hips = {leg.branch: pose.anchor(leg.motors[0]) for leg in legs}
    feet_now = {leg.branch: _foot_point(pose, leg) for leg in legs}
    height = min(h[2] for h in hips.values()) - crouch * min(leg.length for leg in legs)
    # under the hip in x; keep the foot's own sideways offset (a hip offset sideways)
    targets = {b: np.array([hips[b][0], feet_now[b][1], height]) for b in hips}
    rng = np.random.default_rng(0)
    for _ in range(COM_SHIFTS):
        for leg in legs:
            angles.update(_fit_leg(pose, leg, angles, targets[leg.branch], rng))
        pose.set(angles)
        points = np.concatenate([_foot_world_points(pose, leg) for leg in legs])
        shift = pose.com()[:2] - _polygon_centre(points[:, :2])
        for target in targets.values():
            target[:2] += shift
    return _measured(pose, legs, angles)


def _measured(pose: PoseKinematics, legs: tuple[Leg, ...], angles: dict[str, float]):
    """The `StandingPose` of `angles`: lifted so that the lowest foot point is on the ground."""
    pose.set(angles)
    points = np.concatenate([_foot_world_points(pose, leg) for leg in legs])
    lift = -float(points[:, 2].min())
    points[:, 2] += lift
    com = pose.com() + np.array([0.0, 0.0, lift])
    return StandingPose(angles, legs, lift, points, com)


def _foot_point(pose: PoseKinematics, leg: Leg) -> np.ndarray:
    return _foot_world_points(pose, leg).mean(axis=0)


def _foot_world_points(pose: PoseKinematics, leg: Leg) -> np.ndarray:
    position, rotation = pose.body(leg.foot)
    return position + leg.contacts @ rotation.T


def _polygon_centre(points: np.ndarray) -> np.ndarray:
    """The centre [2] of the bounding box of the support points [P, 2] (robust to many points
    on one foot)."""
    return 0.5 * (points.min(axis=0) + points.max(axis=0))


def _fit_leg(
    pose: PoseKinematics,
    leg: Leg,
    angles: dict[str, float],
    target: np.ndarray,
    rng: np.random.Generator,
) -> dict[str, float]:
    """The leg's angles that put its foot at `target` [3] (level if flat): bounded
    Gauss-Newton from several starts, the best kept."""
    robot = pose.robot
    lower = np.array([max(robot.joints[m].lower, -np.pi) for m in leg.motors])
    upper = np.array([min(robot.joints[m].upper, np.pi) for m in leg.motors])
    rest = np.array([zero_angles(robot)[m] for m in leg.motors])
    scale = 1.0 / max(leg.length, 1e-3)

    def residual(q: np.ndarray) -> np.ndarray:
        pose.set({**angles, **dict(zip(leg.motors, q, strict=True))})
        parts = [(_foot_point(pose, leg) - target) * scale, POSE_PULL * (q - rest)]
        if leg.flat:
            _, rotation = pose.body(leg.foot)
            parts.append(LEVEL_WEIGHT * _rotation_error(rotation))
        return np.concatenate(parts)

    starts = [rest] + [
        np.clip(rest + rng.uniform(-1.0, 1.0, len(rest)), lower, upper)
        for _ in range(FIT_STARTS - 1)
    ]
    best, best_cost = rest, np.inf
    for start in starts:
        q = _bounded_gauss_newton(residual, start, lower, upper)
        cost = float(np.sum(residual(q) ** 2))
        if cost < best_cost - 1e-12:
            best, best_cost = q, cost
    return dict(zip(leg.motors, best.tolist(), strict=True))


def _rotation_error(rotation: np.ndarray) -> np.ndarray:
    """Roll, pitch and yaw error [3] of a rotation from the identity (the axis-angle vector)."""
    error = np.zeros(3)
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, rotation.reshape(9))
    mujoco.mju_quat2Vel(error, quat, 1.0)
    return error


def _bounded_gauss_newton(residual, q: np.ndarray, lower, upper) -> np.ndarray:
    """Levenberg-Marquardt with a finite-difference Jacobian, each step clipped to the box."""
    damping, eps = 1e-3, 1e-6
    r = residual(q)
    for _ in range(FIT_ITERATIONS):
        jac = np.stack([(residual(q + eps * e) - r) / eps for e in np.eye(len(q))], axis=1)
        step = np.linalg.solve(jac.T @ jac + damping * np.eye(len(q)), -jac.T @ r)
        candidate = np.clip(q + step, lower, upper)
        r_new = residual(candidate)
        if r_new @ r_new < r @ r:
            q, r, damping = candidate, r_new, max(damping / 3, 1e-7)
            if np.abs(step).max() < 1e-7:
                break
        else:
            damping *= 10
            if damping > 1e6:
                break
    return q
