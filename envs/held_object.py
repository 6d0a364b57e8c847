"""An object carried in the robot's hands (the transfer tasks): its body in the MuJoCo scene, the
grasp posture of the arms, and, per robot, whether it is still held or has spilled.

Shapes: N robots, K of them asked for, H holding hands. The object is a free body welded to
each holding hand (`grip_<hand>` equalities, switched per robot). It collides with the ground
and not with the robot, so the hands never fight its geometry. While it is held, the hands are
the only thing that touches it, so the force they apply is the object's mass times its
acceleration less gravity; averaged over a control step, past `grip_force` the grip gives.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np

from mademos.envs.builder import ROBOT_BITS
from mademos.envs.config import HeldObjectConfig
from mademos.envs.kinematics import quat_to_matrix
from mademos.envs.sim import BatchedSim
from mademos.errors import ConfigError
from mademos.robot import Robot

GRIP_PREFIX = "grip_"  # weld equalities holding the object to a hand
GRAVITY = np.array([0.0, 0.0, -9.81])
REACH_TOLERANCE = 0.01  # [m] how far from its grasp point inverse kinematics may leave a hand
IK_STEPS = 200
IK_DAMPING = 0.05


def inertia(config: HeldObjectConfig) -> np.ndarray:
    """Principal moments [3] of a solid body of the object's shape and mass [kg m^2], about
    the shape's own axes (a capsule's or cylinder's axis is its z)."""
    m = config.mass
    if config.shape == "box":
        x, y, z = (2 * np.asarray(config.size)) ** 2
        return m / 12 * np.array([y + z, x + z, x + y])
    radius, half = config.size
    length = 2 * half + (2 * radius if config.shape == "capsule" else 0.0)
    side = m * (3 * radius**2 + length**2) / 12
    return np.array([side, side, m * radius**2 / 2])


class ObjectInHands:
    """The object in the robot's scene (a `builder.SceneExtra`): its body and welds, and its
    place in the home keyframe, in the hands of the arms' grasp posture.

    Attributes:
        posture: after `place`, motor -> angle [rad] of every motor on the way from the root
            to a holding hand: the grasp posture inverse kinematics found.
    """

    def __init__(self, config: HeldObjectConfig, robot: Robot):
        unknown = sorted(set(config.hands) - {link.name for link in robot.urdf.robot.links})
        if unknown:
            names = ", ".join(f"'{link}'" for link in unknown)
            raise ConfigError(f"held_object.hands: {robot.name} has no link {names}")
        self.config, self.robot = config, robot
        self.posture: dict[str, float] = {}

    def add_to_spec(self, spec: mujoco.MjSpec) -> None:
        """Adds the object's body (free joint, geom, mass) and one weld per hand; `place` then
        sets the welds' relative poses."""
        _add_body_and_welds(spec, self.config)

    def place(self, spec: mujoco.MjSpec, model: mujoco.MjModel, qpos: np.ndarray) -> np.ndarray:
        """The home qpos [nq]: the standing pose `qpos` with the arms in the grasp posture
        and the object in the hands; each weld's relative pose is set to the one there (so
        the welds hold without strain)."""
        grasp = _grasp(spec, model, self.robot, self.config, qpos)
        self.posture = grasp.posture
        return grasp.qpos


def _add_body_and_welds(spec: mujoco.MjSpec, config: HeldObjectConfig) -> None:
    shapes = {
        "box": mujoco.mjtGeom.mjGEOM_BOX,
        "capsule": mujoco.mjtGeom.mjGEOM_CAPSULE,
        "cylinder": mujoco.mjtGeom.mjGEOM_CYLINDER,
    }
    quat = np.zeros(4)  # turns the shape's z axis onto `axis`
    mujoco.mju_quatZ2Vec(quat, np.asarray(config.axis, dtype=np.float64))
    body = spec.worldbody.add_body(name=config.name, pos=[0, 0, 1])
    body.add_freejoint(name=config.name)
    body.mass = config.mass
    body.inertia = inertia(config)
    body.ipos = [0.0, 0.0, 0.0]  # the centre of mass at the body origin (MjSpec leaves it unset)
    body.iquat = quat
    size = list(config.size) + [0.0] * (3 - len(config.size))
    body.add_geom(
        name=f"{config.name}_geom",
        type=shapes[config.shape],
        size=size,
        quat=quat,
        contype=ROBOT_BITS[0],
        conaffinity=ROBOT_BITS[1],
        rgba=[0.25, 0.5, 0.85, 1],
    )
    for hand in config.hands:
        spec.add_equality(
            name=f"{GRIP_PREFIX}{hand}",
            type=mujoco.mjtEq.mjEQ_WELD,
            objtype=mujoco.mjtObj.mjOBJ_BODY,
            name1=hand,
            name2=config.name,
        )


@dataclass
class Grasp:
    """Where the arms hold the object in the home pose.

    Attributes:
        posture: motor -> angle [rad] of every motor on the way from the root to a hand.
        qpos: [nq] the home keyframe: the standing pose with the arms in `posture` and the
            object in the hands.
    """

    posture: dict[str, float]
    qpos: np.ndarray


def _grasp(
    spec: mujoco.MjSpec,
    model: mujoco.MjModel,
    robot: Robot,
    config: HeldObjectConfig,
    qpos: np.ndarray,
) -> Grasp:
    """Inverse kinematics of the arms from the standing pose `qpos` [nq] onto the grasp points,
    the object in the hands, and the welds' relative poses set to those of that pose."""
    data = mujoco.MjData(model)
    data.qpos[:] = qpos
    mujoco.mj_kinematics(model, data)
    base = model.body(robot.root).id
    base_rotation = data.xmat[base].reshape(3, 3).copy()
    center = data.xpos[base] + base_rotation @ np.asarray(config.held_position)
    targets = {
        hand: center + base_rotation @ np.asarray(point) for hand, point in config.hands.items()
    }
    posture = _reach(model, data, robot, targets)
    body = model.body(config.name).id
    address = model.jnt_qposadr[model.body_jntadr[body]]
    object_quat = np.zeros(4)
    mujoco.mju_mat2Quat(object_quat, base_rotation.reshape(9))
    data.qpos[address : address + 7] = [*center, *object_quat]
    mujoco.mj_kinematics(model, data)
    for hand in config.hands:
        hand_id = model.body(hand).id
        rotation = data.xmat[hand_id].reshape(3, 3)
        relative = rotation.T @ (center - data.xpos[hand_id])
        hand_quat = np.zeros(4)
        mujoco.mju_negQuat(hand_quat, data.xquat[hand_id])
        relative_quat = np.zeros(4)
        mujoco.mju_mulQuat(relative_quat, hand_quat, data.xquat[body])
        weld = spec.equality(f"{GRIP_PREFIX}{hand}")
        # anchor (the object's origin), pose of the object in the hand's frame, torque scale
        weld.data = [0.0, 0.0, 0.0, *relative, *relative_quat, 1.0, 0.0]
    return Grasp(posture, data.qpos.copy())


def holding_torques(
    model: mujoco.MjModel, robot: Robot, config: HeldObjectConfig, qpos: np.ndarray
) -> dict[str, float]:
    """motor -> the torque [N m] (force [N] for a slide) it gives to hold the robot at rest in
    `qpos` [nq] (the home keyframe: the grasp posture, the object in the hands): gravity on the
    links through the joint-space bias forces, and the object's weight on its holding hands,
    shared equally. What the legs give depends on the ground's forces too; it is meant for
    the motors above the hands."""
    data = mujoco.MjData(model)
    data.qpos[:] = qpos
    mujoco.mj_forward(model, data)
    torques = data.qfrc_bias.copy()
    body = model.body(config.name).id
    jacobian = np.zeros((3, model.nv))
    for hand in config.hands:
        mujoco.mj_jac(model, data, jacobian, None, data.xpos[body], model.body(hand).id)
        torques -= jacobian.T @ (GRAVITY * config.mass / len(config.hands))
    return {m: float(torques[model.joint(m).dofadr[0]]) for m in robot.motors}


def _reach(
    model: mujoco.MjModel, data: mujoco.MjData, robot: Robot, targets: dict[str, np.ndarray]
) -> dict[str, float]:
    """Damped least-squares inverse kinematics of each hand's origin onto its target, moving
    only the motors above that hand, within their limits (data.qpos is updated)."""
    posture = {}
    for hand, target in targets.items():
        motors = robot.motors_above(hand)
        if not motors:
            raise ConfigError(f"held_object.hands: link '{hand}' has no motor above it")
        joints = [model.joint(m).id for m in motors]
        qpos_ids = model.jnt_qposadr[joints]
        dof_ids = model.jnt_dofadr[joints]
        low, high = model.jnt_range[joints].T
        limited = model.jnt_limited[joints].astype(bool)
        jacobian = np.zeros((3, model.nv))
        hand_id = model.body(hand).id
        for _ in range(IK_STEPS):
            mujoco.mj_kinematics(model, data)
            mujoco.mj_comPos(model, data)  # the Jacobian needs the dofs' motion axes
            error = target - data.xpos[hand_id]
            mujoco.mj_jacBody(model, data, jacobian, None, hand_id)
            j = jacobian[:, dof_ids]
            step = j.T @ np.linalg.solve(j @ j.T + IK_DAMPING**2 * np.eye(3), error)
            q = data.qpos[qpos_ids] + step
            data.qpos[qpos_ids] = np.where(limited, np.clip(q, low, high), q)
        mujoco.mj_kinematics(model, data)
        miss = float(np.linalg.norm(target - data.xpos[hand_id]))
        if miss > REACH_TOLERANCE:
            raise ConfigError(
                f"held_object: {hand} cannot reach its grasp point (misses it by {miss:.3f} m); "
                "move held_position or the grasp point closer"
            )
        posture.update(zip(motors, data.qpos[qpos_ids].tolist(), strict=True))
    return posture


@dataclass
class ObjectQuantities:
    """The object after a step (N robots).

    Attributes:
        held: [N] bool, still in the hands.
        force: [N] mean force the hands applied to it over the step [N].
        tilt: [N] angle of its z axis from vertical [rad].
        offset: [N] distance of its centre from the held position in the base frame [m].
        released: [N] bool, the grip gave in this step.
        spilled: [N] bool, it has spilled in this episode.
    """

    held: np.ndarray
    force: np.ndarray
    tilt: np.ndarray
    offset: np.ndarray
    released: np.ndarray
    spilled: np.ndarray


class HeldObject:
    """The object of every robot: placing it in the hands, and letting go.

    Args:
        config: the object.
        model: the compiled model with the object and its home keyframe.
        sim: the batched simulator (its grip equalities are switched per robot).
        dt: control period [s].

    Attributes:
        held: [N] bool, the object is in the robot's hands.
        spilled: [N] bool, it has tilted past `spill_tilt` in this episode.
    """

    def __init__(
        self,
        config: HeldObjectConfig,
        model: mujoco.MjModel,
        sim: BatchedSim,
        dt: float,
    ):
        self.config, self.sim, self.dt = config, sim, dt
        body = model.body(config.name).id
        joint = model.body_jntadr[body]
        self._qpos = slice(model.jnt_qposadr[joint], model.jnt_qposadr[joint] + 7)
        self._qvel = slice(model.jnt_dofadr[joint], model.jnt_dofadr[joint] + 6)
        self.grips = np.array([sim.equality(f"{GRIP_PREFIX}{h}") for h in config.hands])
        home = model.key_qpos[0]
        self._offset_from_base = home[self._qpos][:3] - home[:3]
        self._held_position = np.asarray(config.held_position, dtype=np.float64)
        self.held = np.zeros(sim.num_envs, dtype=bool)
        self.spilled = np.zeros(sim.num_envs, dtype=bool)
        self._velocity = np.zeros((sim.num_envs, 3))

    def reset(self, ids: np.ndarray) -> None:
        """Puts robots `ids`' objects back in their hands (the robots are placed already, in
        the home orientation)."""
        qpos = self.sim.state[ids, self.sim.slices["qpos"]]
        qpos[:, self._qpos.start : self._qpos.start + 3] = qpos[:, :3] + self._offset_from_base
        self.sim.state[ids, self.sim.slices["qpos"]] = qpos
        self.held[ids], self.spilled[ids] = True, False
        self.sim.set_active(self.grips, ids, True)

    def before_step(self) -> None:
        self._velocity[:] = self.sim.view("qvel")[:, self._qvel.start : self._qvel.start + 3]

    def after_step(
        self, base_position: np.ndarray, base_rotation: np.ndarray, ignore: np.ndarray
    ) -> ObjectQuantities:
        """Measures the step just taken and lets go where the grip gave.

        Args:
            base_position: [N, 3] base positions in the world [m].
            base_rotation: [N, 3, 3] base -> world rotations.
            ignore: [N] bool, robots whose grip does not give (their step does not count).
        """
        qpos, qvel = self.sim.view("qpos"), self.sim.view("qvel")
        velocity = qvel[:, self._qvel.start : self._qvel.start + 3]
        acceleration = (velocity - self._velocity) / self.dt - GRAVITY
        force = self.config.mass * np.linalg.norm(acceleration, axis=1)
        pose = qpos[:, self._qpos]
        axis_z = quat_to_matrix(pose[:, 3:7])[:, 2, 2]
        tilt = np.arccos(np.clip(axis_z, -1.0, 1.0))
        local = np.matmul((pose[:, :3] - base_position)[:, None, :], base_rotation)[:, 0]
        offset = np.linalg.norm(local - self._held_position, axis=1)
        released = self.held & (force > self.config.grip_force) & ~ignore
        if np.count_nonzero(released):
            self.let_go(np.flatnonzero(released))
        if self.config.spill_tilt is not None:
            self.spilled |= self.held & (tilt > self.config.spill_tilt)
        return ObjectQuantities(
            held=self.held.copy(),
            force=force,
            tilt=tilt,
            offset=offset,
            released=released,
            spilled=self.spilled.copy(),
        )

    def let_go(self, ids: np.ndarray) -> None:
        """Opens the hands of robots `ids` (the object falls)."""
        self.held[ids] = False
        self.sim.set_active(self.grips, ids, False)

    def state_dict(self) -> dict[str, Any]:
        return {
            "held": self.held.copy(),
            "spilled": self.spilled.copy(),
            "velocity": self._velocity.copy(),
        }

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.held[:], self.spilled[:] = state["held"], state["spilled"]
        self._velocity[:] = state["velocity"]
        self.sim.eq_active[:, self.grips] = self.held[:, None]
