"""Malfunctions: which motors are noisy or stuck, what the policy sees and commands, and the
simulator's stuck-joint equalities switched to match."""

from __future__ import annotations

import numpy as np
import pytest

from mademos.envs.builder import STUCK_PREFIX
from mademos.envs.malfunctions import Malfunctions


class EqualitySwitch:
    """Stands in for the simulator: records each stuck-joint equality's last setting."""

    def __init__(self):
        self.held: dict[str, tuple[bool, float]] = {}

    def set_equality(self, name: str, active: bool, value: float = 0.0) -> None:
        self.held[name] = (active, value)


MOTORS = ["hip", "knee", "ankle"]


def test_a_stuck_motor_is_held_in_targets_and_in_the_simulator():
    sim = EqualitySwitch()
    broken = Malfunctions(MOTORS, sim)
    broken.stick("knee", -1.0)
    targets = broken.held_targets(np.zeros((2, 3)))
    assert targets.tolist() == [[0.0, -1.0, 0.0], [0.0, -1.0, 0.0]]
    assert sim.held[f"{STUCK_PREFIX}knee"] == (True, -1.0)
    broken.clear()
    assert not any(active for active, _ in sim.held.values())
    assert broken.held_targets(np.ones((1, 3))).tolist() == [[1.0, 1.0, 1.0]]


def test_noise_reaches_only_the_noisy_motor():
    broken = Malfunctions(MOTORS, EqualitySwitch())
    q, qd = np.zeros((500, 3)), np.zeros((500, 3))
    assert broken.observed(q, qd, np.random.default_rng(0))[0] is q  # no noise: untouched
    broken.add_noise("ankle", 0.2)
    noisy_q, noisy_qd = broken.observed(q, qd, np.random.default_rng(0))
    assert np.all(noisy_q[:, :2] == 0.0) and np.all(noisy_qd[:, :2] == 0.0)
    assert noisy_q[:, 2].std() == pytest.approx(0.2, rel=0.15)


def test_unknown_motors_and_negative_noise_are_refused():
    broken = Malfunctions(MOTORS, EqualitySwitch())
    with pytest.raises(ValueError, match="unknown motor 'elbow'; motors: hip, knee, ankle"):
        broken.stick("elbow", 0.0)
    with pytest.raises(ValueError, match="non-negative"):
        broken.add_noise("hip", -0.1)


def test_a_loaded_state_switches_the_equalities_back_on():
    broken = Malfunctions(MOTORS, EqualitySwitch())
    broken.stick("hip", 0.3)
    broken.add_noise("knee", 0.1)
    sim = EqualitySwitch()
    restored = Malfunctions(MOTORS, sim)
    restored.load_state_dict(broken.state_dict())
    assert sim.held[f"{STUCK_PREFIX}hip"] == (True, 0.3)
    assert restored.noise.tolist() == [0.0, 0.1, 0.0]
