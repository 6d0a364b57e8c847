"""Motor malfunctions for robustness tests: a motor whose sensors are noisy, or one stuck at
an angle whatever it is commanded (held by a joint equality in MuJoCo, `builder.STUCK_PREFIX`).
A malfunction applies to every robot of the env.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from mademos.envs.builder import STUCK_PREFIX
from mademos.envs.config import MalfunctionConfig
from mademos.envs.sim import BatchedSim
from mademos.errors import ConfigError


class Malfunctions:
    """The malfunctioning motors of an env.

    Args:
        motors: the n motor names.
        sim: the batched simulator whose stuck-joint equalities this switches.

    Attributes:
        noise: [n] std of the noise on each motor's observed position and velocity.
        stuck: [n] bool, motors held at `angle`.
        angle: [n] the angle [rad] a stuck motor is held at.
    """

    def __init__(self, motors: Sequence[str], sim: BatchedSim):
        self.motors, self.sim = list(motors), sim
        n = len(self.motors)
        self.noise = np.zeros(n)
        self.stuck = np.zeros(n, dtype=bool)
        self.angle = np.zeros(n)

    def index(self, motor: str) -> int:
        if motor not in self.motors:
            raise ValueError(f"unknown motor '{motor}'; motors: {', '.join(self.motors)}")
        return self.motors.index(motor)

    def add_noise(self, motor: str, sigma: float) -> None:
        """Gaussian noise of std `sigma` on that motor's observed position and velocity."""
        if sigma < 0:
            raise ValueError(f"noise sigma must be non-negative, got {sigma}")
        self.noise[self.index(motor)] = sigma

    def stick(self, motor: str, angle: float) -> None:
        """Holds that joint at `angle` [rad]."""
        index = self.index(motor)
        self.angle[index], self.stuck[index] = angle, True
        self._hold(index)

    def clear(self) -> None:
        """No noise and no stuck motor."""
        self.noise[:] = 0.0
        self.stuck[:] = False
        for index in range(len(self.motors)):
            self._hold(index)

    def _hold(self, index: int) -> None:
        held = bool(self.stuck[index])
        self.sim.set_equality(f"{STUCK_PREFIX}{self.motors[index]}", held, float(self.angle[index]))

    def held_targets(self, targets: np.ndarray) -> np.ndarray:
        """Position targets [N, n] with the stuck motors' replaced by their angles (in place)."""
        if self.stuck.any():
            targets[:, self.stuck] = self.angle[self.stuck]
        return targets

    def observed(
        self, q: np.ndarray, qd: np.ndarray, rng: np.random.Generator
    ) -> tuple[np.ndarray, np.ndarray]:
        """Joint positions and velocities [K, n] as the noisy sensors report them."""
        noise = self.sensor_noise(len(q), rng)
        if noise is None:
            return q, qd
        return q + noise[0], qd + noise[1]

    def sensor_noise(
        self, count: int, rng: np.random.Generator
    ) -> tuple[np.ndarray, np.ndarray] | None:
        """This step's noise on the observed joint positions and velocities of `count` robots
        ([count, n] each, positions drawn first), or None without noisy motors."""
        if not self.noise.any():
            return None
        n = len(self.motors)
        return (
            rng.normal(size=(count, n)) * self.noise,
            rng.normal(size=(count, n)) * self.noise,
        )

    def state_dict(self) -> dict[str, Any]:
        return {"noise": self.noise.copy(), "stuck": self.stuck.copy(), "angle": self.angle.copy()}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.noise[:], self.stuck[:], self.angle[:] = state["noise"], state["stuck"], state["angle"]
        for index in range(len(self.motors)):
            self._hold(index)


class BreakableMotors:
    """`LocomotionEnv`'s malfunction hooks: break a motor as a config says, or by hand."""

    def _break(self, malfunction: MalfunctionConfig) -> None:
        """Applies one configured malfunction; a motor or branch it names that the robot does
        not have, or a stuck angle outside the joint's range, is a ConfigError."""
        robot = self.robot
        if malfunction.branch is not None:
            if malfunction.branch not in robot.branches:
                raise ConfigError(
                    f"malfunctions: unknown branch '{malfunction.branch}'; branches: "
                    f"{', '.join(robot.branches)}"
                )
            motors = list(robot.branches[malfunction.branch])
        else:
            motors = malfunction.motors
        for motor in motors:
            if motor not in robot.motors:
                raise ConfigError(
                    f"malfunctions: unknown motor '{motor}'; motors: {', '.join(robot.motors)}"
                )
            index = robot.motors.index(motor)
            if malfunction.kind == "noise":
                self.motor_noise(motor, malfunction.level)
                continue
            angle = self.default_pose[index] + malfunction.level
            if not self.lower[index] <= angle <= self.upper[index]:
                raise ConfigError(
                    f"malfunctions: stuck level {malfunction.level} puts {motor} at {angle:.3f} "
                    f"rad, outside its range [{self.lower[index]:.3f}, {self.upper[index]:.3f}]"
                )
            self.motor_stuck(motor, float(angle))

    def motor_noise(self, motor: str, sigma: float) -> None:
        """Adds Gaussian noise (std `sigma`) to that motor's observed position and velocity."""
        self.malfunctions.add_noise(motor, sigma)

    def motor_stuck(self, motor: str, angle: float) -> None:
        """Holds that joint at `angle` whatever the policy commands (for every robot)."""
        self.malfunctions.stick(motor, angle)

    def clear_malfunctions(self) -> None:
        """Removes all motor noise and frees all stuck motors."""
        self.malfunctions.clear()
