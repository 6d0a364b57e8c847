"""A reference gait derived from the branch structure and the standing pose.

- **Feet.** The legs alternate around the body (sorted by their hips' angle about the centre of
  mass): phase 0, 1/2, 0, 1/2... Four legs trot (diagonal pairs together), two alternate,
  six make tripods.
- **Joints.** A leg's pitch joints are the motors whose axis lies within `PITCH_AXIS` of the
  body's sideways axis in the standing pose; the first is its hip, the second its knee. The
  knee folds by the angle that lifts the foot `SWING_CLEARANCE` of the leg length, at the
  middle of the foot's swing (within the joint's limits); the hip swings `HIP_TO_KNEE` of that,
  forward at touch-down. Signs come from the kinematics (which way a joint moves the foot),
  not from a naming convention.
- **Arms.** On a two-legged robot each arm's first own pitch joint swings against the leg on
  its side, `ARM_TO_HIP` times the hip's swing; other robots' arms hold their pose.
- **Period** scales with the pendulum time of the leg, sqrt(leg length / g), from the bundled
  robot of the same kind (`robot_description.KINDS`).

The phases follow the bundled robots' gait files: a foot with phase offset f is in stance
while (clock + f) mod 1 < duty, its knee at default + A sin(2 pi (clock + f)), its hip at
default + A sin(2 pi (clock + f - 1/4)).
"""

from __future__ import annotations

import mujoco
import numpy as np

from mademos.envs.standing_pose import Leg, PoseKinematics, StandingPose
from mademos.robot import Robot

PITCH_AXIS = 0.7  # |axis . y| at least this: a pitch joint
SWING_CLEARANCE = 0.1  # foot lift in swing, over the leg length
HIP_TO_KNEE = 0.6  # hip swing over knee fold (the bundled robots: 0.6 and 0.67)
ARM_TO_HIP = 1.5  # arm swing over hip swing (the bundled humanoid)
MAX_SWING = 0.6  # rad
STEP = 1e-4  # rad, for the finite differences


def foot_phases(pose: StandingPose, hips: dict[str, np.ndarray]) -> dict[str, float]:
    """Foot link -> phase offset: alternating around the centre of mass."""
    angle = {
        leg.foot: np.arctan2(*(hips[leg.branch][:2] - pose.com[:2])[::-1]) for leg in pose.legs
    }
    order = sorted(angle, key=angle.__getitem__)
    return {foot: 0.5 * (index % 2) for index, foot in enumerate(order)}


def derive_gait(
    kinematics: PoseKinematics, robot: Robot, pose: StandingPose, period: float
) -> dict:
    """The `gait:` section of an env config (period, per-joint swings, foot phases)."""
    kinematics.set(pose.angles)
    hips = {leg.branch: kinematics.anchor(leg.motors[0]) for leg in pose.legs}
    phases = foot_phases(pose, hips)
    joints: dict[str, dict[str, float]] = {}
    hip_swing = {}
    for leg in pose.legs:
        pitch = _pitch_motors(kinematics, leg.motors)
        phase = phases[leg.foot]
        if len(pitch) < 2:
            continue
        hip, knee = pitch[:2]
        lift = _moves(kinematics, pose, knee, lambda k=kinematics, f=leg: _foot(k, f)[2])
        fold = _fold(robot, knee, pose.angles[knee], lift, SWING_CLEARANCE * leg.length)
        forward = np.sign(_moves(kinematics, pose, hip, lambda k=kinematics, f=leg: _foot(k, f)[0]))
        swing = HIP_TO_KNEE * abs(fold)
        joints[knee] = {"amplitude": _round(-fold), "phase": phase}
        joints[hip] = {"amplitude": _round(-forward * swing), "phase": _wrap(phase - 0.25)}
        hip_swing[leg.branch] = (hips[leg.branch][1], swing, phase)
    if len(pose.legs) == 2 and len(hip_swing) == 2:
        joints.update(_arm_swings(kinematics, robot, pose, hip_swing))
    return {"period": _round(period), "joints": joints, "feet": phases}


def _arm_swings(kinematics, robot, pose, hip_swing) -> dict[str, dict[str, float]]:
    legs = {leg.branch for leg in pose.legs}
    shared = set(robot.shared_motors())
    swings = {}
    for branch, motors in robot.branches.items():
        if branch in legs:
            continue
        own = [m for m in motors if m not in shared]
        pitch = _pitch_motors(kinematics, own)
        if not pitch:
            continue
        shoulder = pitch[0]
        side = kinematics.anchor(shoulder)[1]
        _, swing, phase = min(hip_swing.values(), key=lambda h: abs(h[0] - side))
        hand = robot.branch_leaf(branch)
        forward = np.sign(
            _moves(kinematics, pose, shoulder, lambda k=kinematics, h=hand: k.body(h)[0][0])
        )
        swings[shoulder] = {
            "amplitude": _round(-forward * min(ARM_TO_HIP * swing, MAX_SWING)),
            "phase": _wrap(phase + 0.25),  # half a cycle from its side's hip
        }
    return swings


def _pitch_motors(kinematics: PoseKinematics, motors) -> list[str]:
    model, data = kinematics.model, kinematics.data
    return [
        m
        for m in motors
        if model.jnt_type[model.joint(m).id] != mujoco.mjtJoint.mjJNT_SLIDE
        and abs(data.xaxis[model.joint(m).id][1]) >= PITCH_AXIS
    ]


def _foot(kinematics: PoseKinematics, leg: Leg) -> np.ndarray:
    position, rotation = kinematics.body(leg.foot)
    return position + leg.contacts.mean(axis=0) @ rotation.T


def _moves(kinematics: PoseKinematics, pose: StandingPose, motor: str, measure) -> float:
    """d measure / d angle of `motor` [m / rad] at the standing pose."""
    values = []
    for delta in (-STEP, STEP):
        kinematics.set({**pose.angles, motor: pose.angles[motor] + delta})
        values.append(measure())
    kinematics.set(pose.angles)
    return (values[1] - values[0]) / (2 * STEP)


def _fold(robot: Robot, motor: str, angle: float, lift_rate: float, clearance: float) -> float:
    """The signed knee fold [rad] that lifts the foot by `clearance` [m], kept inside the
    joint's range."""
    if abs(lift_rate) < 1e-6:
        return 0.0
    joint = robot.joints[motor]
    direction = float(np.sign(lift_rate))
    room = joint.upper - angle if direction > 0 else angle - joint.lower
    return direction * min(clearance / abs(lift_rate), MAX_SWING, 0.9 * room)


def _round(value: float) -> float:
    return float(f"{value:.3g}")


def _wrap(phase: float) -> float:
    return float(np.mod(phase, 1.0))
