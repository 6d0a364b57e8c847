"""The robots' base and joint motion, read from the batched simulator's state.

Shapes: K robots asked for (indices or a slice), n motors. The base is MuJoCo's free joint:
position and orientation quaternion (w, x, y, z) in the world, linear velocity in the world,
angular velocity in the base frame.
"""

from __future__ import annotations

import mujoco
import numpy as np

from mademos.envs.sim import BatchedSim
from mademos.robot import Robot

Index = np.ndarray | slice  # robots to read: indices [K] or a slice
ALL = slice(None)


class Kinematics:
    """Reads base and joint motion of robots from `sim`.

    Args:
        robot: the robot (its motors' order is the joints' order).
        model: the compiled model (for the joints' addresses in the state).
        sim: the batched simulator.

    Attributes:
        qpos_ids, qvel_ids: [n] the motors' addresses in qpos and qvel.
    """

    def __init__(self, robot: Robot, model: mujoco.MjModel, sim: BatchedSim):
        self.sim = sim
        self.qpos_ids = np.array([model.jnt_qposadr[model.joint(m).id] for m in robot.motors])
        self.qvel_ids = np.array([model.jnt_dofadr[model.joint(m).id] for m in robot.motors])

    def base(self, ids: Index = ALL) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(position [K, 3], rotation base->world [K, 3, 3], linear velocity [K, 3] and
        angular velocity [K, 3] in the base frame)."""
        qpos, qvel = self.sim.view("qpos", ids), self.sim.view("qvel", ids)
        rotation = quat_to_matrix(qpos[:, 3:7])
        lin_vel = np.matmul(qvel[:, None, 0:3], rotation)[:, 0]  # world -> base frame
        return qpos[:, :3], rotation, lin_vel, qvel[:, 3:6]

    def joints(self, ids: Index = ALL) -> tuple[np.ndarray, np.ndarray]:
        """(joint positions [K, n], joint velocities [K, n])."""
        return (
            self.sim.view("qpos", ids)[:, self.qpos_ids],
            self.sim.view("qvel", ids)[:, self.qvel_ids],
        )


def projected_gravity(rotation: np.ndarray) -> np.ndarray:
    """The unit gravity vector in the base frame [K, 3] from rotations base->world [K, 3, 3]."""
    return -rotation[:, 2, :]


def _quat_to_matrix_operator() -> np.ndarray:
    """A [16, 9] matrix taking the outer product q q^T (flattened) to 2 x the non-identity
    part of the rotation matrix of q = (w, x, y, z): R = I + reshape(vec(q q^T) @ A)."""
    w, x, y, z = range(4)

    def pair(a: int, b: int) -> int:
        return 4 * a + b

    terms = {  # R[i][j] - I[i][j] as signed sums of 2 q_a q_b
        (0, 0): [(-1, y, y), (-1, z, z)],
        (0, 1): [(1, x, y), (-1, w, z)],
        (0, 2): [(1, x, z), (1, w, y)],
        (1, 0): [(1, x, y), (1, w, z)],
        (1, 1): [(-1, x, x), (-1, z, z)],
        (1, 2): [(1, y, z), (-1, w, x)],
        (2, 0): [(1, x, z), (-1, w, y)],
        (2, 1): [(1, y, z), (1, w, x)],
        (2, 2): [(-1, x, x), (-1, y, y)],
    }
    operator = np.zeros((16, 9))
    for (i, j), products in terms.items():
        for sign, a, b in products:
            operator[pair(a, b), 3 * i + j] += 2.0 * sign
    return operator


_QUAT_TO_MATRIX = _quat_to_matrix_operator()
_IDENTITY = np.eye(3).reshape(9)


def quat_to_matrix(quat: np.ndarray) -> np.ndarray:
    """Rotation matrices [N, 3, 3] of unit quaternions (w, x, y, z) [N, 4].

    One outer product and one matrix product for the whole batch, so that small batches (the
    single-robot PettingZoo env) pay few NumPy calls.
    """
    outer = (quat[:, :, None] * quat[:, None, :]).reshape(-1, 16)
    return (outer @ _QUAT_TO_MATRIX + _IDENTITY).reshape(-1, 3, 3)
