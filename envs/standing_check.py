"""The physics check of a derived description: does the robot stand on zero actions?

The gains rule (`motor_gains`) reads each joint's load off one pose; a real robot's closed
chains (both feet on the ground, a torso balanced over two hips) make some joints carry more
than that reading. So the derived gains are checked in simulation, and stiffened together by
`STIFFENING` until the robot stands: `SECONDS` of zero actions from the standing pose (and from
`NOISY_STARTS` poses up to `NOISE` off it, as an env's resets are) leave it upright with its
base at `MIN_HEIGHT` of the start or higher.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import mujoco
import numpy as np

from mademos.envs.builder import MotorGains

SECONDS = 5.0
MIN_HEIGHT = 0.9  # of the starting base height
MAX_TILT = 0.3  # rad
NOISE = 0.05  # rad, at most, on every motor in the noisy starts (the envs' init noise)
NOISY_STARTS = 3
STIFFENING = 1.5
MAX_TRIES = 6


@dataclass(frozen=True)
class StandingResult:
    """How a robot stood: the lowest base height over the start's [-] and the largest tilt
    [rad] at the end over the starts, and whether both are within the limits."""

    height_ratio: float
    tilt: float

    @property
    def stands(self) -> bool:
        return self.height_ratio >= MIN_HEIGHT and self.tilt <= MAX_TILT


def stand_still(model: mujoco.MjModel, motor_qpos: np.ndarray, seconds: float = SECONDS):
    """Simulates the home keyframe with the controls at their home values, once from the
    keyframe and `NOISY_STARTS` times with every motor up to `NOISE` off it; the
    `StandingResult`."""
    ratios, tilts = [], []
    rng = np.random.default_rng(0)
    for noise in (0.0, *[NOISE] * NOISY_STARTS):
        data = mujoco.MjData(model)
        mujoco.mj_resetDataKeyframe(model, data, 0)
        data.qpos[motor_qpos] += rng.uniform(-noise, noise, len(motor_qpos))
        start = data.qpos[2]
        for _ in range(round(seconds / model.opt.timestep)):
            mujoco.mj_step(model, data)
        ratios.append(data.qpos[2] / start)
        up = 1.0 - 2.0 * (data.qpos[4] ** 2 + data.qpos[5] ** 2)  # R_zz of the base quaternion
        tilts.append(float(np.arccos(np.clip(up, -1.0, 1.0))))
    return StandingResult(float(min(ratios)), float(max(tilts)))


def stiffen_until_standing(
    gains_for: Callable[[float], dict[str, MotorGains]],
    model_for: Callable[[dict[str, MotorGains]], mujoco.MjModel],
    motor_qpos: Callable[[mujoco.MjModel], np.ndarray],
) -> tuple[dict[str, MotorGains], float, StandingResult]:
    """The gains of the first stiffening (1, 1.5, 2.25, ...) at which the robot stands, with
    that stiffening and its result; after `MAX_TRIES`, the stiffest tried."""
    for attempt in range(MAX_TRIES):
        stiffening = STIFFENING**attempt
        gains = gains_for(stiffening)
        model = model_for(gains)
        result = stand_still(model, motor_qpos(model))
        if result.stands:
            break
    return gains, stiffening, result
