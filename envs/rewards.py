"""Reward terms: each a named `_reward_<name>` function of the step's quantities, weighted by a
config scale times dt, and logged on its own. Task terms track the velocity target and
regularize; style terms track the reference gait (the paper's style reward without mocap)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mademos.envs.config import RewardConfig
from mademos.envs.held_object import ObjectQuantities

OBJECT_TERMS = ("object_held", "object_offset", "object_tilt")  # need a held object


@dataclass
class StepQuantities:
    """What the reward terms read, for N robots, n motors and F feet.

    Attributes:
        lin_vel: [N, 3] base linear velocity in the base frame [m/s].
        ang_vel: [N, 3] base angular velocity in the base frame [rad/s].
        gravity: [N, 3] gravity direction in the base frame (unit vector).
        q: [N, n] joint positions [rad].
        qd: [N, n] joint velocities [rad/s].
        torques: [N, n] actuator torques [N m].
        actions: [N, n] this step's actions.
        last_actions: [N, n] the previous step's actions.
        contacts: [N, F] feet touching the ground.
        body_contacts: [N] number of penalized links touching the ground.
        command: [N, 3] target (vx, vy, yaw rate) in the base frame.
        q_ref: [N, n] reference gait joint positions.
        stance_ref: [N, F] reference gait: foot should be on the ground.
        phase: [N] gait clock phase in [0, 1).
        held_object: the carried object after the step (envs with a held object), else None.
    """

    lin_vel: np.ndarray
    ang_vel: np.ndarray
    gravity: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    torques: np.ndarray
    actions: np.ndarray
    last_actions: np.ndarray
    contacts: np.ndarray
    body_contacts: np.ndarray
    command: np.ndarray
    q_ref: np.ndarray
    stance_ref: np.ndarray
    phase: np.ndarray
    held_object: ObjectQuantities | None = None


def _row_sum(x: np.ndarray) -> np.ndarray:
    """Sum over the last axis [N, k] -> [N] (the bare ufunc: fewer Python layers per call)."""
    return np.add.reduce(x, axis=1)


class Rewards:
    """The weighted sum of the configured terms.

    Args:
        config: scales and kernel widths.
        lower, upper: [n] joint limits (±inf where unlimited).
        dt: control period [s]; every scale is multiplied by it.
        held_object: the env carries an object (the `object_*` terms need one).
    """

    def __init__(
        self,
        config: RewardConfig,
        lower: np.ndarray,
        upper: np.ndarray,
        dt: float,
        held_object: bool = False,
    ):
        self.config = config
        unknown = [name for name in config.scales if not hasattr(self, f"_reward_{name}")]
        if unknown:
            known = sorted(
                n.removeprefix("_reward_") for n in dir(self) if n.startswith("_reward_")
            )
            raise ValueError(f"unknown reward terms {unknown}; known: {known}")
        needy = [n for n in OBJECT_TERMS if config.scales.get(n, 0) != 0 and not held_object]
        if needy:
            raise ValueError(f"terms {needy} need an env with a held_object")
        self.terms = [
            (name, getattr(self, f"_reward_{name}"), scale * dt)
            for name, scale in config.scales.items()
            if scale != 0
        ]
        # A continuous joint (limits ±inf) never counts; its limits stay out of the arithmetic
        # (inf - inf would warn).
        limited = np.isfinite(lower) & np.isfinite(upper)
        low, high = np.where(limited, lower, 0.0), np.where(limited, upper, 0.0)
        middle, half = (low + high) / 2, (high - low) / 2 * config.soft_limit
        self.soft_lower = np.where(limited, middle - half, -np.inf)
        self.soft_upper = np.where(limited, middle + half, np.inf)
        # exponents per squared error of the tracking and gait-pose kernels (the pose kernel
        # is of the mean error over the motors)
        self.tracking_exponent = -1.0 / config.tracking_sigma
        self.pose_exponent = -1.0 / (config.pose_sigma * len(lower))

    @property
    def names(self) -> list[str]:
        return [name for name, _, _ in self.terms]

    def compute(self, s: StepQuantities) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        """Returns (reward [N], {term: weighted value [N]})."""
        values = {}
        total = np.zeros(len(s.q))
        for name, term, weight in self.terms:
            values[name] = weight * term(s)
            total += values[name]
        if self.config.only_positive:
            np.maximum(total, 0.0, out=total)
        return total, values

    def _reward_tracking_lin_vel(self, s: StepQuantities) -> np.ndarray:
        error = s.command[:, :2] - s.lin_vel[:, :2]
        return np.exp(_row_sum(error * error) * self.tracking_exponent)

    def _reward_tracking_ang_vel(self, s: StepQuantities) -> np.ndarray:
        error = s.command[:, 2] - s.ang_vel[:, 2]
        return np.exp(error * error * self.tracking_exponent)

    def _reward_lin_vel_z(self, s: StepQuantities) -> np.ndarray:
        return s.lin_vel[:, 2] ** 2

    def _reward_ang_vel_xy(self, s: StepQuantities) -> np.ndarray:
        return _row_sum(s.ang_vel[:, :2] * s.ang_vel[:, :2])

    def _reward_orientation(self, s: StepQuantities) -> np.ndarray:
        return _row_sum(s.gravity[:, :2] * s.gravity[:, :2])

    def _reward_torques(self, s: StepQuantities) -> np.ndarray:
        return _row_sum(s.torques * s.torques)

    def _reward_action_rate(self, s: StepQuantities) -> np.ndarray:
        change = s.actions - s.last_actions
        return _row_sum(change * change)

    def _reward_dof_pos_limits(self, s: StepQuantities) -> np.ndarray:
        below = np.maximum(self.soft_lower - s.q, 0.0)
        above = np.maximum(s.q - self.soft_upper, 0.0)
        return _row_sum(below + above)

    def _reward_collision(self, s: StepQuantities) -> np.ndarray:
        return s.body_contacts.astype(np.float64)

    def _reward_gait_pose(self, s: StepQuantities) -> np.ndarray:
        error = s.q - s.q_ref
        return np.exp(_row_sum(error * error) * self.pose_exponent)

    def _reward_gait_contact(self, s: StepQuantities) -> np.ndarray:
        if s.contacts.shape[1] == 0:
            return np.zeros(len(s.q))
        return _row_sum(s.contacts == s.stance_ref) * (1.0 / s.contacts.shape[1])

    def _reward_object_held(self, s: StepQuantities) -> np.ndarray:
        return s.held_object.held.astype(np.float64)

    # while held only: a dropped object lies wherever it fell, and its growing distance would
    # swamp the walking terms (the summed reward is clipped at zero)
    def _reward_object_offset(self, s: StepQuantities) -> np.ndarray:
        held = s.held_object
        return np.where(held.held, held.offset**2, 0.0)

    def _reward_object_tilt(self, s: StepQuantities) -> np.ndarray:
        held = s.held_object
        return np.where(held.held, held.tilt**2, 0.0)
