"""Everything an env needs about a robot beyond its URDF, derived from the URDF: one dict in
the form of an env config (the bundled robots' pose and env files), which `mademos describe`
prints and in which any part a user writes wins (`registry.env_config` merges theirs on top).

Each item has one rule, in its own module: the legs, feet and standing pose
(`standing_pose`), PD gains and armature (`motor_gains`), the reference gait (`derived_gait`).
Here: the base height, the terminations, and what scales with the robot's size and strength,
taken from the bundled robot of its kind (`KINDS`: two legs, the bundled humanoid; four or
more, the bundled quadruped):

- speed and gait period by the pendulum law (Froude similarity), times sqrt(L / L_bundled);
- the terrain's step and bump heights times L / L_bundled (slopes are ratios: kept);
- the torque penalty's weight times (m_bundled L_bundled / (m L))^2, so that it weighs a
  robot's own torques as much as the bundled robot's;
- the base height below which it has fallen, a fraction of its standing height;
- the added mass of domain randomization times m / m_bundled, the pushes by speed.

Collision meshes become capsules fitted to them (the feet keep their own shapes): a mesh
against a heightfield costs many times a capsule, and a link's exact shape only matters where
it touches the ground, at the feet. Videos still draw the URDF's visual meshes.

The action scale: a stiff joint follows a jump of its PD target within one control step, so
the same action noise jerks a stiff robot harder than a soft one. The scale is the paper's
0.25 rad a unit times (omega T of the bundled robot of its kind / the robot's own)^2, at most
0.25, one significant digit (`median_omega_t`): G1 0.1, Go1 0.09, B1+Z1 0.2. G1 learns to stand
at 0.1 and not at 0.25 (docs/RESULTS.md).

Terminations: a robot is down when a body link touches the ground (the root and the links that
only shared motors or none move: base, pelvis, torso, head), when its base is below
`FALLEN_HEIGHT` of its standing height, or when it tilts more than the env's `max_tilt`. The
other links with collision geometry, but the feet, are penalized on contact.
"""

from __future__ import annotations

import copy
import functools
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from mademos.envs.builder import BuilderConfig, build_model, build_spec, colliding_geoms
from mademos.envs.derived_gait import derive_gait
from mademos.envs.motor_gains import MotorLoad, derive_gains, motor_loads
from mademos.envs.standing_check import SECONDS, stiffen_until_standing
from mademos.envs.standing_pose import (
    CONTACT_TOLERANCE,
    PoseKinematics,
    StandingPose,
    derive_standing_pose,
    geom_low_points,
)
from mademos.errors import UrdfError
from mademos.robot import Robot

FALLEN_HEIGHT = 0.5  # of the standing base height (the bundled robots: 0.48 and 0.55)
# of the leg length: a link that is not a foot may reach this far below the feet (a shank's
# mesh or fitted capsule wrapping its foot); the robot then spawns with it on the ground
GROUND_REACH = 0.02


@dataclass(frozen=True)
class Kind:
    """The bundled robot that a real robot's size-dependent settings are scaled from (its
    measured leg length and mass, and its env files' values)."""

    bundled: str
    leg_length: float  # m, as `standing_pose` measures it
    mass: float  # kg
    forward_velocity: float  # m/s
    period: float  # s
    torques: float  # the torque penalty's weight
    terrain: dict[str, float]  # heights [m] and max_slope of its terrain env
    added_mass: tuple[float, float]  # kg
    push_velocity: float  # m/s
    omega_t: float  # median over its motors of sqrt(kp / I) x the control period


KINDS = {
    2: Kind(
        "humanoid",
        0.5104,
        5.86,
        0.4,
        0.8,
        -1e-4,
        {
            "max_slope": 0.25,
            "min_step": 0.02,
            "max_step": 0.08,
            "min_rough": 0.01,
            "max_rough": 0.04,
        },
        (-0.3, 0.3),
        0.3,
        1.14,
    ),
    4: Kind(
        "quadruped",
        0.42,
        13.84,
        0.6,
        0.5,
        -1e-4,
        {
            "max_slope": 0.4,
            "min_step": 0.05,
            "max_step": 0.15,
            "min_rough": 0.01,
            "max_rough": 0.06,
        },
        (-1.0, 1.0),
        0.5,
        0.86,
    ),
}
SCALED = ("min_step", "max_step", "min_rough", "max_rough")  # terrain heights [m]


def kind_of(legs: int) -> Kind:
    return KINDS[2] if legs <= 2 else KINDS[4]


def describe(
    robot: str,
    *,
    timestep: float = BuilderConfig.timestep,
    control_period: float = 0.02,
    drop_height: float = BuilderConfig.drop_height,
    feet: Sequence[str] | None = None,
    branches: Mapping[str, Sequence[str]] | None = None,
    terrain: bool = True,
    mesh_collisions: str | None = None,
) -> dict[str, Any]:
    """The derived env-config sections of `robot` (a real robot's name or a URDF path).

    Args:
        timestep: the physics step the gains must be stable at [s].
        control_period: the policy's step [s] (the action scale's rule reads it).
        drop_height: clearance [m] of the feet above the ground at the start.
        feet: the user's feet, where given (they decide which branches are legs).
        branches: the user's branch division, where given.
        mesh_collisions: the user's `sim.mesh_collisions`, where given (else capsules).
        terrain: include the terrain's scaled heights.

    Returns:
        A fresh dict: robot, branches, feet, default_angles, base_height, sim.motor_gains,
        gait, commands, termination, rewards, domain_rand and, with `terrain`, terrain.
    """
    key = _key(
        robot, timestep, control_period, drop_height, feet, branches, terrain, mesh_collisions
    )
    return copy.deepcopy(_describe(*key)[0])


def derivation_notes(robot: str, **options) -> list[str]:
    """What the derivation measured on `robot` (legs and their lengths, mass, the bundled robot
    it was scaled from, each motor's load), as lines of text; options as `describe`'s."""
    defaults = {
        "timestep": BuilderConfig.timestep,
        "control_period": 0.02,
        "drop_height": BuilderConfig.drop_height,
    }
    options = {
        **defaults,
        "feet": None,
        "branches": None,
        "terrain": True,
        "mesh_collisions": None,
        **options,
    }
    return list(_describe(*_key(robot, **options))[1])


def _key(
    robot, timestep, control_period, drop_height, feet, branches, terrain, mesh_collisions
) -> tuple:
    return (
        robot,
        _mtime(robot),
        timestep,
        control_period,
        drop_height,
        None if feet is None else tuple(feet),
        None if branches is None else tuple((k, tuple(v)) for k, v in branches.items()),
        terrain,
        mesh_collisions or MESH_COLLISIONS,
    )


def _mtime(robot: str) -> float:
    path = Path(robot)
    return path.stat().st_mtime if path.suffix.lower() == ".urdf" and path.is_file() else 0.0


@functools.lru_cache(maxsize=16)
def _describe(
    robot_name, _mtime, timestep, control_period, drop_height, feet, branches, terrain, collisions
):
    robot = Robot.resolve(robot_name, branches=None if branches is None else dict(branches))
    model = build_spec(robot, _builder(collisions, armature=0.0, timestep=timestep)).compile()
    pose = derive_standing_pose(model, robot, feet)
    base_height = pose.base_height + _depth_below_feet(model, robot, pose) + drop_height
    loads = motor_loads(model, robot, pose)
    gains, stiffening, standing = _standing_gains(
        robot_name, robot, pose, base_height, loads, timestep, collisions
    )
    kind = kind_of(len(pose.legs))
    length = min(leg.length for leg in pose.legs)
    mass = float(model.body_subtreemass[model.body(robot.root).id])
    size, strength = length / kind.leg_length, mass * length / (kind.mass * kind.leg_length)
    gait = derive_gait(PoseKinematics(model, robot), robot, pose, kind.period * np.sqrt(size))
    omega_t = median_omega_t(
        loads, {m: (g.kp, g.armature) for m, g in gains.items()}, control_period
    )
    action_scale = float(f"{PAPER_ACTION_SCALE * min(1.0, (kind.omega_t / omega_t) ** 2):.1g}")
    described = {
        "robot": robot_name,
        "branches": {name: list(joints) for name, joints in robot.branches.items()},
        "feet": [leg.foot for leg in pose.legs],
        # rounded for the reader, but never past a limit the fit stopped at
        "default_angles": {
            m: float(np.clip(round(a, 4), robot.joints[m].lower, robot.joints[m].upper))
            for m, a in pose.angles.items()
        },
        "base_height": round(base_height, 4),
        "sim": {
            "mesh_collisions": collisions,
            "motor_gains": {
                m: {"kp": g.kp, "kd": g.kd, "armature": g.armature} for m, g in gains.items()
            },
        },
        "control": {"action_scale": action_scale},
        "gait": gait,
        "termination": _terminations(robot, base_height, gait["feet"]),
        **_size_scaled(kind, size, strength, mass, terrain),
    }
    legs = [f"{leg.branch} (foot {leg.foot}, {leg.length:.3f} m)" for leg in pose.legs]
    notes = [
        f"URDF: {robot.path}",
        f"legs: {', '.join(legs)}",
        f"mass {mass:.2f} kg; scaled from the bundled {kind.bundled} (leg {kind.leg_length} m, "
        f"{kind.mass} kg): size x{size:.2f}, weight times size x{strength:.2f}",
        f"standing check: {SECONDS:.0f} s of zero actions leave the base at "
        f"{standing.height_ratio:.0%} of its start, tilted {standing.tilt:.2f} rad, with the "
        f"gains {stiffening:.2f} times the rule's",
        f"omega T (median over motors) {omega_t:.2f} against the bundled {kind.bundled}'s "
        f"{kind.omega_t}: action scale {action_scale} rad a unit",
        "motor loads standing [N m] (held / gravity's at worst) -> kp:",
        *(
            f"  {m}: {load.standing:.2f} / {load.carried:.2f} -> {gains[m].kp}"
            for m, load in loads.items()
        ),
    ]
    return described, tuple(notes)


def _builder(collisions: str, **settings) -> BuilderConfig:
    return BuilderConfig(mesh_collisions=collisions, **settings)


def _standing_gains(robot_name, robot, pose, base_height, loads, timestep, collisions):
    """The rule's gains stiffened until the robot stands in simulation (`standing_check`):
    (gains, stiffening, standing result); a warning where it never does."""
    posed = Robot.resolve(
        robot_name,
        branches=robot.branches,
        default_angles=pose.angles,
        feet=[leg.foot for leg in pose.legs],
        base_height=base_height,
    )
    gains, stiffening, standing = stiffen_until_standing(
        lambda times: derive_gains(loads, timestep, times),
        lambda gains: build_model(
            posed, _builder(collisions, timestep=timestep, motor_gains=gains)
        ),
        lambda model: np.array([model.jnt_qposadr[model.joint(m).id] for m in posed.motors]),
    )
    if not standing.stands:
        warnings.warn(
            f"{robot.path}: the derived pose and gains do not stand on zero actions even "
            f"{stiffening:.1f} times stiffer (base at {standing.height_ratio:.0%} of its start, "
            f"tilted {standing.tilt:.2f} rad after {SECONDS:.0f} s); `mademos describe` shows "
            "them to edit",
            stacklevel=5,
        )
    return gains, stiffening, standing


def _terminations(robot: Robot, base_height: float, feet) -> dict[str, Any]:
    """The `termination:` section: body links down, the base under half its height."""
    body = _body_links(robot)
    return {
        "min_height": _round(FALLEN_HEIGHT * base_height),
        "contact_links": body,
        "penalized_links": [
            link.name
            for link in robot.urdf.robot.links
            if link.collisions and link.name not in body and link.name not in feet
        ],
    }


def _size_scaled(kind: Kind, size: float, strength: float, mass: float, terrain: bool) -> dict:
    """The sections scaled from the bundled robot of the kind: commands, rewards,
    domain_rand and, with `terrain`, terrain."""
    scaled = {
        "commands": {"forward_velocity": _round(kind.forward_velocity * np.sqrt(size))},
        "rewards": {"scales": {"torques": float(f"{kind.torques / strength**2:.3g}")}},
        "domain_rand": {
            "added_mass_range": [_round(m * mass / kind.mass) for m in kind.added_mass],
            "push_velocity": _round(kind.push_velocity * np.sqrt(size)),
        },
    }
    if terrain:
        scaled["terrain"] = {
            key: _round(value * size) if key in SCALED else value
            for key, value in kind.terrain.items()
        }
    return scaled


MESH_COLLISIONS = "capsule"
PAPER_ACTION_SCALE = 0.25  # rad a unit of action (legged_gym's, the bundled robots')


def median_omega_t(
    loads: Mapping[str, MotorLoad], gains: Mapping[str, tuple[float, float]], period: float
) -> float:
    """The median over motors of sqrt(kp / I) x the control period `period` [s], I the inertia
    the motor's torque meets plus its armature (`gains`: motor -> (kp, armature)). Over about
    1 a joint follows a jump of its target within one control step: the action scale's rule
    keeps a robot's (omega T)^2 x scale at the bundled robot's of its kind."""
    return float(
        np.median([
            np.sqrt(kp / (loads[m].inertia + armature)) * period
            for m, (kp, armature) in gains.items()
        ])
    )  # fmt: skip


def _depth_below_feet(model: mujoco.MjModel, robot: Robot, pose: StandingPose) -> float:
    """How far [m] the lowest point of a link that is not a foot reaches below the feet in the
    pose (0 where none does); a UrdfError past `GROUND_REACH` of the shortest leg."""
    kinematics = PoseKinematics(model, robot)
    kinematics.set(pose.angles)
    feet = np.isin(model.geom_bodyid, [model.body(leg.foot).id for leg in pose.legs])
    colliding = colliding_geoms(model)
    lowest_foot = min(
        geom_low_points(model, kinematics.data, g)[:, 2].min()
        for g in np.flatnonzero(colliding & feet)
    )
    reach = GROUND_REACH * min(leg.length for leg in pose.legs)
    depth = 0.0
    for geom in np.flatnonzero(colliding & ~feet):
        below = lowest_foot - geom_low_points(model, kinematics.data, geom)[:, 2].min()
        if below > reach + CONTACT_TOLERANCE:
            link = model.body(model.geom_bodyid[geom]).name
            raise UrdfError(
                robot.path,
                f"its legs cannot reach the ground: in the derived standing pose link '{link}' "
                f"is {below:.3f} m below the feet "
                f"({', '.join(leg.foot for leg in pose.legs)}); give the standing angles "
                "(`default_angles:`) or the feet (`feet:`) yourself",
            )
        depth = max(depth, below)
    return depth


def _body_links(robot: Robot) -> list[str]:
    """Links with collision geometry that only shared motors, or none, move: the root, the
    pelvis, the torso and the head, whose ground contact means the robot is down."""
    shared = set(robot.shared_motors())
    return [
        link.name
        for link in robot.urdf.robot.links
        if link.collisions and set(robot.motors_above(link.name)) <= shared
    ]


def _round(value: float) -> float:
    return float(f"{value:.3g}")
