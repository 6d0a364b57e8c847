"""The periodic reference gait: a clock, per-motor reference angles and a foot-contact pattern."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from mademos.envs.config import GaitConfig, JointGait

NO_SWING = JointGait()
_SIN_COS = np.array([0.0, np.pi / 2])  # sin(x + pi/2) = cos(x): both in one ufunc call


class ReferenceGait:
    """Reference joint angles and stance pattern as functions of the gait clock.

    Args:
        config: period, per-joint swings, per-foot phase offsets and duty.
        motors: motor names in canonical order (n).
        default_pose: [n] standing angles.
        feet: foot link names (F).
    """

    def __init__(
        self,
        config: GaitConfig,
        motors: Sequence[str],
        default_pose: np.ndarray,
        feet: Sequence[str],
    ):
        unknown = sorted(set(config.joints) - set(motors))
        if unknown:
            raise ValueError(f"gait.joints names joints that are not motors: {unknown}")
        unknown = sorted(set(config.feet) - set(feet))
        if unknown:
            raise ValueError(f"gait.feet names links that are not feet {list(feet)}: {unknown}")
        self.config = config
        self.default_pose = np.asarray(default_pose, dtype=np.float64)
        self.amplitude = np.array([config.joints.get(m, NO_SWING).amplitude for m in motors])
        self.phase = np.array([config.joints.get(m, NO_SWING).phase for m in motors])
        self.foot_phase = np.array([config.feet.get(f, 0.0) for f in feet])

    def clock(self, time: np.ndarray) -> np.ndarray:
        """Gait phase in [0, 1) [N] at episode times [N] (s)."""
        return np.mod(time / self.config.period, 1.0)

    @staticmethod
    def clock_observation(phase: np.ndarray) -> np.ndarray:
        """[N, 2] (sin, cos) of the phase angle: the paper's clock inputs."""
        return np.sin(2 * np.pi * phase[:, None] + _SIN_COS)

    def joint_targets(self, phase: np.ndarray) -> np.ndarray:
        """Reference joint angles [N, n]."""
        return self.default_pose + self.amplitude * np.sin(
            2 * np.pi * (phase[:, None] + self.phase)
        )

    def stance(self, phase: np.ndarray) -> np.ndarray:
        """[N, F] whether each foot should be on the ground."""
        return np.mod(phase[:, None] + self.foot_phase, 1.0) < self.config.duty
