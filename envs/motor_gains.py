"""PD gains and armature per motor, derived from what each joint carries in the standing pose.

The rule (a URDF gives masses, inertias and effort limits, not rotor inertias or gains):

- **Load.** Each motor's load is the larger of two torques: the torque it holds in the
  standing pose, with the robot's weight shared by its feet so that the centre of mass is
  balanced (gravity through the joint-space bias forces, less the feet's ground forces
  through their Jacobians), and the largest gravity torque of what it carries (the mass of
  the links below it times g times their centre's distance from its axis). The second covers
  joints that hold nothing while standing (a hip's yaw, a wrist) and the pose's changes while
  walking.
- **Stiffness.** kp = load / `STATIC_SAG`: the standing load moves the joint by that much.
  No motor gets less than `KP_FLOOR` of the robot's stiffest, so that light joints still
  follow their targets.
- **Armature.** Enough rotor inertia that each motor's PD loop resonates at most at
  `MAX_OMEGA_DT` / timestep with the inertia its torque meets in the pose (1 / (M^-1)_ii,
  every other joint free): explicit integration of a stiff loop on a light link diverges.
- **Damping.** kd = 2 `DAMPING_RATIO` sqrt(kp I), I that inertia plus the armature.

The bundled robots keep the paper's kp 40 and kd 1: this is the rule for robots that come
without gains.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from mademos.envs.builder import MotorGains
from mademos.envs.standing_pose import PoseKinematics, StandingPose
from mademos.robot import Robot

STATIC_SAG = 0.05  # rad of joint deflection under the standing load
GRAVITY_MARGIN = 3.0  # kp over gravity's stiffness at worst [1 / rad]
KP_FLOOR = 0.1  # fraction of the stiffest motor's kp that every motor gets at least
MAX_OMEGA_DT = 0.5  # sqrt(kp / I) * timestep at most
DAMPING_RATIO = 0.5
GRAVITY = 9.81


@dataclass(frozen=True)
class MotorLoad:
    """What one motor carries in the standing pose.

    Attributes:
        standing: torque it holds standing [N m or N].
        carried: the larger gravity torque at worst [N m or N] of what it turns: the links
            below it (a leg in the air, an arm), or, for a leg's motor, its foot's share of the
            rest of the robot above it (the leg in stance); for small turns this is also
            gravity's stiffness against the motor [N m / rad].
        inertia: the inertia the motor's torque meets, without armature (`_felt_inertia`)
            [kg m^2 or kg].
    """

    standing: float
    carried: float
    inertia: float

    @property
    def stiffness(self) -> float:
        """The kp [N m / rad] this load asks for."""
        return max(abs(self.standing) / STATIC_SAG, GRAVITY_MARGIN * self.carried)


def motor_loads(model: mujoco.MjModel, robot: Robot, pose: StandingPose) -> dict[str, MotorLoad]:
    """Each motor's `MotorLoad` on `model` (built with zero armature) in `pose`."""
    kinematics = PoseKinematics(model, robot)
    kinematics.set(pose.angles, pose.base_height)
    data = kinematics.data
    mujoco.mj_forward(model, data)
    root = model.body(robot.root).id
    total, centre = float(model.body_subtreemass[root]), data.subtree_com[root].copy()
    forces = _feet_forces(pose, total * GRAVITY)
    generalized = data.qfrc_bias.copy()
    jac = np.zeros((3, model.nv))
    share = {}  # leg motor -> its foot's share of the weight
    for leg, force in zip(pose.legs, forces, strict=True):
        foot = model.body(leg.foot).id
        point = data.xpos[foot] + leg.contacts.mean(axis=0) @ data.xmat[foot].reshape(3, 3).T
        mujoco.mj_jac(model, data, jac, None, point, foot)
        generalized -= jac[2] * force
        share.update(dict.fromkeys(leg.motors, force / (total * GRAVITY)))
    loads = {}
    for motor in robot.motors:
        joint = model.joint(motor)
        dof, body = joint.dofadr[0], joint.bodyid[0]
        anchor, axis = data.xanchor[joint.id], data.xaxis[joint.id]
        below = float(model.body_subtreemass[body])
        carried = _gravity_torque(below, data.subtree_com[body] - anchor, axis, model, joint.id)
        if motor in share and total > below:
            above_centre = (total * centre - below * data.subtree_com[body]) / (total - below)
            stance = _gravity_torque(total - below, above_centre - anchor, axis, model, joint.id)
            carried = max(carried, share[motor] * stance)
        inertia = _felt_inertia(model, data, dof)
        loads[motor] = MotorLoad(float(generalized[dof]), carried, inertia)
    return loads


def _gravity_torque(mass, offset, axis, model, joint) -> float:
    """The largest gravity torque [N m] (force [N] for a slide) of `mass` [kg] at `offset` [3]
    from a joint with `axis` [3], over the joint's orientations to gravity."""
    if model.jnt_type[joint] == mujoco.mjtJoint.mjJNT_SLIDE:
        return mass * GRAVITY
    return float(mass * GRAVITY * np.linalg.norm(offset - (offset @ axis) * axis))


def _felt_inertia(model: mujoco.MjModel, data: mujoco.MjData, dof: int) -> float:
    """1 / (M^-1)_ii [kg m^2]: the inertia a motor's torque meets while every other joint and
    the base are free to move (no more than M_ii, often far less: a leg swung against a free
    base), the one that sets how stiff a PD loop may be at a timestep."""
    unit, solved = np.zeros((1, model.nv)), np.zeros((1, model.nv))
    unit[0, dof] = 1.0
    mujoco.mj_solveM(model, data, solved, unit)
    return float(1.0 / solved[0, dof])


def _feet_forces(pose: StandingPose, weight: float) -> np.ndarray:
    """Vertical ground forces [legs] on the feet that carry `weight` [N] with no moment about
    the centre of mass (least norm, none negative)."""
    centres = np.array(
        [pose.foot_points[_foot_slice(pose, i)].mean(axis=0) for i in range(len(pose.legs))]
    )
    rows = np.vstack([np.ones(len(centres)), (centres[:, :2] - pose.com[:2]).T])
    forces = np.linalg.lstsq(rows, np.array([weight, 0.0, 0.0]), rcond=None)[0]
    forces = np.maximum(forces, 0.0)
    return forces * weight / forces.sum()


def _foot_slice(pose: StandingPose, index: int) -> slice:
    start = sum(len(leg.contacts) for leg in pose.legs[:index])
    return slice(start, start + len(pose.legs[index].contacts))


def derive_gains(
    loads: dict[str, MotorLoad], timestep: float, stiffening: float = 1.0
) -> dict[str, MotorGains]:
    """Gains for each motor from its load (see the module), every kp times `stiffening`."""
    stiffness = {m: load.stiffness * stiffening for m, load in loads.items()}
    floor = KP_FLOOR * max(stiffness.values())
    gains = {}
    for motor, load in loads.items():
        kp = max(stiffness[motor], floor)
        armature = max(kp * (timestep / MAX_OMEGA_DT) ** 2 - load.inertia, 0.0)
        kd = 2 * DAMPING_RATIO * np.sqrt(kp * (load.inertia + armature))
        gains[motor] = MotorGains(_rounded(kp), _rounded(kd), _rounded(armature))
    return gains


def _rounded(value: float) -> float:
    """Three significant digits: the YAML a user reads and edits."""
    return float(f"{value:.3g}")
