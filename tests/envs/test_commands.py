"""Velocity commands: the fixed one, random ones within their ranges, resampled on schedule."""

from __future__ import annotations

import numpy as np

from mademos.envs.commands import Commands
from mademos.envs.config import CommandConfig


def test_a_fixed_command_is_the_forward_velocity_for_every_robot():
    commands = Commands(CommandConfig(forward_velocity=0.7), num_envs=3, dt=0.02)
    commands.reset(np.array([0, 2]), np.random.default_rng(0))
    assert commands.values.tolist() == [[0.7, 0.0, 0.0], [0.0, 0.0, 0.0], [0.7, 0.0, 0.0]]
    commands.resample_due(np.zeros(3, dtype=np.int64), np.random.default_rng(0))
    assert commands.values[1].tolist() == [0.0, 0.0, 0.0]  # fixed commands are never resampled


def test_random_commands_lie_in_their_ranges_and_only_due_robots_resample():
    config = CommandConfig(random=True, vx_range=(0.2, 0.4), vy_range=(-0.1, 0.0), resample_s=0.1)
    commands = Commands(config, num_envs=200, dt=0.02)
    rng = np.random.default_rng(0)
    commands.reset(np.arange(200), rng)
    values = commands.values
    assert ((values[:, 0] >= 0.2) & (values[:, 0] <= 0.4)).all()
    assert ((values[:, 1] >= -0.1) & (values[:, 1] <= 0.0)).all()
    assert ((values[:, 2] >= -1.0) & (values[:, 2] <= 1.0)).all()
    before = values.copy()
    steps = np.where(np.arange(200) < 100, 5, 3)  # the first half is at 0.1 s = 5 steps
    commands.resample_due(steps, rng)
    assert (commands.values[:100] != before[:100]).all()
    np.testing.assert_array_equal(commands.values[100:], before[100:])


def test_state_round_trip():
    commands = Commands(CommandConfig(random=True), num_envs=4, dt=0.02)
    commands.reset(np.arange(4), np.random.default_rng(1))
    other = Commands(CommandConfig(random=True), num_envs=4, dt=0.02)
    other.load_state_dict(commands.state_dict())
    np.testing.assert_array_equal(other.values, commands.values)
