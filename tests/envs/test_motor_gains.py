"""Gains derived from what each motor carries: they scale with the load, keep the PD loop
stable at the timestep, and leave the bundled robots on the paper's kp 40 / kd 1."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from mademos.envs.motor_gains import (
    GRAVITY_MARGIN,
    KP_FLOOR,
    MAX_OMEGA_DT,
    STATIC_SAG,
    MotorLoad,
    derive_gains,
    motor_loads,
)
from mademos.envs.registry import env_config
from mademos.envs.standing_pose import derive_standing_pose
from mademos.robot import Robot
from tests.envs.test_standing_pose import model_of
from tests.real_robots import needs_real_robots, quadruped_urdf

LOADS = {
    "hip": MotorLoad(standing=2.0, carried=1.0, inertia=0.01),
    "knee": MotorLoad(standing=5.0, carried=1.0, inertia=0.005),
    "wrist": MotorLoad(standing=0.0, carried=0.01, inertia=1e-5),
}


def test_kp_is_the_larger_of_the_sag_and_the_gravity_rule():
    gains = derive_gains(LOADS, timestep=0.005)
    assert gains["knee"].kp == pytest.approx(5.0 / STATIC_SAG, rel=1e-2)
    gains = derive_gains({"a": MotorLoad(0.1, 10.0, 0.1)}, 0.005)
    assert gains["a"].kp == pytest.approx(GRAVITY_MARGIN * 10.0, rel=1e-2)


def test_a_heavier_load_gets_a_proportionally_stiffer_motor():
    doubled = {**LOADS, "knee": dataclasses.replace(LOADS["knee"], standing=10.0)}
    before, after = derive_gains(LOADS, 0.005), derive_gains(doubled, 0.005)
    assert after["knee"].kp == pytest.approx(2 * before["knee"].kp, rel=1e-2)
    assert after["hip"].kp == before["hip"].kp  # above the floor, untouched


def test_light_motors_get_the_floor_and_enough_armature_to_stay_stable():
    gains = derive_gains(LOADS, timestep=0.005)
    assert gains["wrist"].kp == pytest.approx(KP_FLOOR * gains["knee"].kp, rel=1e-2)
    for motor, load in LOADS.items():
        felt = load.inertia + gains[motor].armature
        assert np.sqrt(gains[motor].kp / felt) * 0.005 <= MAX_OMEGA_DT * 1.01, motor


def test_loads_on_a_legged_robot_scale_with_its_mass(write_urdf):
    light = Robot.from_urdf(write_urdf(quadruped_urdf(), "light.urdf"))
    heavy_text = quadruped_urdf().replace('<mass value="4.0"/>', '<mass value="8.0"/>')
    heavy = Robot.from_urdf(write_urdf(heavy_text, "heavy.urdf"))
    loads = {}
    for name, robot in (("light", light), ("heavy", heavy)):
        model = model_of(robot)
        loads[name] = motor_loads(model, robot, derive_standing_pose(model, robot))
    # a knee holds its share of the body: about twice as much for a body twice as heavy
    ratio = loads["heavy"]["FL_knee"].standing / loads["light"]["FL_knee"].standing
    assert 1.6 < ratio < 2.1
    assert loads["heavy"]["FL_knee"].carried > 1.6 * loads["light"]["FL_knee"].carried


def test_the_bigger_real_quadruped_gets_stiffer_legs():
    needs_real_robots()
    go1, b1 = env_config("go1_flat").sim.motor_gains, env_config("b1_z1_flat").sim.motor_gains
    assert b1["FR_calf_joint"].kp > 2 * go1["FR_calf_joint"].kp


@pytest.mark.parametrize("env", ["quadruped_flat", "humanoid_terrain", "quadruped_arm_flat"])
def test_the_bundled_robots_keep_the_papers_gains(env):
    sim = env_config(env).sim
    assert (sim.kp, sim.kd, sim.motor_gains) == (40.0, 1.0, {})
