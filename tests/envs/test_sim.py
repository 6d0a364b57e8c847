"""The batched simulator: one robot steps on its own MjData with exactly a rollout's physics,
and divergence is detected the same way for one robot and for many."""

from __future__ import annotations

import numpy as np
import pytest

from mademos.envs import make


def test_one_robot_steps_with_exactly_the_physics_of_a_rollout():
    env = make("quadruped_terrain", num_envs=1, seed=0)
    env.reset(seed=0)
    env.motor_stuck("FL_calf_joint", float(env.default_pose[2]))  # an equality switched on
    sim = env.sim
    start = sim.state.copy(), sim.sensordata.copy()
    controls = env.action_offset + np.random.default_rng(0).normal(0, 0.3, (60, 1, sim.model.nu))
    direct = []
    for ctrl in controls:
        sim.step(ctrl)
        direct.append((sim.state.copy(), sim.sensordata.copy()))
    sim.state[:], sim.sensordata[:] = start
    for ctrl, (state, sensors) in zip(controls, direct, strict=True):
        sim._rollout(ctrl)
        np.testing.assert_array_equal(sim.state, state)
        np.testing.assert_array_equal(sim.sensordata, sensors)
    env.close()


SPOILED = {
    "no spoil": lambda state, qvel: None,
    "NaN velocities": lambda state, qvel: state.__setitem__((0, qvel), np.nan),
    "far too fast": lambda state, qvel: state.__setitem__((0, qvel.start + 6), 1e6),
}


@pytest.mark.parametrize("spoil", SPOILED)
def test_a_single_robot_that_diverges_is_caught(spoil):
    # NaN right after a reset: MuJoCo resets the state to time 0 and steps on, so the clock
    # alone would not show it
    env = make("quadruped_flat", num_envs=1, seed=0)
    env.reset(seed=0)
    SPOILED[spoil](env.sim.state, env.sim.slices["qvel"])
    assert env.sim.step(env.action_offset[None]).tolist() == [spoil != "no spoil"]
    env.close()
