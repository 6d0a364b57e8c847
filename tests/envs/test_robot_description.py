"""A real robot's env from what mademos derives: it stands on zero actions, falls end its
episode, and a user's YAML overrides exactly what it names."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from mademos.config import difference, dotted, to_dict
from mademos.envs.builder import HIDDEN_GROUP, VISUAL_GROUP
from mademos.envs.motor_gains import MotorLoad, motor_loads
from mademos.envs.registry import env_config, make
from mademos.envs.robot_description import KINDS, describe, median_omega_t
from mademos.envs.standing_pose import derive_standing_pose, find_legs
from mademos.errors import ConfigError, UrdfError
from mademos.robot import Robot
from tests.envs.test_standing_pose import model_of
from tests.real_robots import ENVS, NAMED, needs_real_robots, quadruped_urdf

SECONDS = 5.0


@pytest.mark.parametrize("name", NAMED)
def test_it_stands_on_zero_actions_for_five_seconds(name):
    needs_real_robots()
    env = make(ENVS[name], num_envs=8, seed=0)
    env.reset(seed=0)
    spawn = env.base_height().copy()
    ended = np.zeros(8, dtype=bool)
    for _ in range(round(SECONDS / env.config.dt)):
        _, _, terminated, truncated, _ = env.step(np.zeros((8, env.robot.num_motors)))
        ended |= terminated | truncated
    assert not ended.any()
    assert np.all(env.base_height() >= 0.8 * spawn)
    rotation = env.kinematics.base()[1]
    assert np.all(rotation[:, 2, 2] > np.cos(0.3))  # upright
    env.close()


@pytest.mark.parametrize("name", NAMED)
def test_lying_on_its_base_ends_the_episode(name):
    needs_real_robots()
    # tilt and height limits out of the way: the body's ground contact alone must end it
    env = make(ENVS[name], num_envs=2, seed=0, termination={"max_tilt": 3.2, "min_height": 0.0})
    env.reset(seed=0)
    qpos = env.sim.slices["qpos"].start
    row = env.sim.state[0]
    row[qpos + 3 : qpos + 7] = [0.0, 1.0, 0.0, 0.0]  # on its back
    row[qpos + 2] = 0.15
    fell = np.zeros(2, dtype=bool)
    for _ in range(25):
        _, _, terminated, _, _ = env.step(np.zeros((2, env.robot.num_motors)))
        fell |= terminated
        if fell[0]:
            break
    assert fell.tolist() == [True, False]
    env.close()


def test_a_yaml_override_changes_exactly_what_it_names():
    needs_real_robots()
    edits = {
        "default_angles": {"FR_calf_joint": -1.6},
        "sim": {"motor_gains": {"FR_calf_joint": {"kp": 50.0}}},
        "commands": {"forward_velocity": 0.3},
    }
    derived, edited = to_dict(env_config("go1_flat")), to_dict(env_config("go1_flat", edits))
    assert dotted(difference(edited, derived)) == {
        "default_angles.FR_calf_joint": -1.6,
        "sim.motor_gains.FR_calf_joint.kp": 50.0,
        "commands.forward_velocity": 0.3,
    }


def test_a_yaml_naming_joints_the_robot_lacks_is_refused():
    needs_real_robots()
    with pytest.raises(ConfigError, match=r"default_angles names joints that are not motors.*knee"):
        make("go1_flat", default_angles={"knee": 0.1})
    with pytest.raises(ConfigError, match=r"sim.motor_gains names joints that are not motors"):
        make("go1_flat", sim={"motor_gains": {"FR_knee": {"kp": 10.0}}})


def test_legs_that_cannot_reach_the_ground_are_told_so(write_urdf):
    # a keel hanging lower than the crouched feet
    path = write_urdf(quadruped_urdf(keel=0.33))
    with pytest.raises(UrdfError, match=r"legs cannot reach the ground: .* link 'keel'"):
        describe(str(path))


def test_any_legged_urdf_gets_an_env_that_stands(write_urdf):
    env = make("terrain", urdf=str(write_urdf(quadruped_urdf())), num_envs=2, seed=0, terrain=None)
    env.reset(seed=0)
    spawn = env.base_height().copy()
    for _ in range(100):
        _, _, terminated, _, _ = env.step(np.zeros((2, env.robot.num_motors)))
        assert not terminated.any()
    assert np.all(env.base_height() >= 0.8 * spawn)
    env.close()


def test_what_scales_with_size_scales():
    needs_real_robots()
    go1, b1, g1 = (to_dict(env_config(f"{n}_terrain")) for n in ("go1", "b1_z1", "g1"))
    assert b1["commands"]["forward_velocity"] > go1["commands"]["forward_velocity"]
    assert b1["terrain"]["max_step"] > go1["terrain"]["max_step"]
    assert (
        g1["terrain"]["max_step"] > to_dict(env_config("humanoid_terrain"))["terrain"]["max_step"]
    )
    assert b1["rewards"]["scales"]["torques"] > go1["rewards"]["scales"]["torques"]  # less negative
    assert 0 < b1["termination"]["min_height"] < b1["base_height"]


@pytest.mark.parametrize("legs, bundled", [(4, "quadruped"), (2, "humanoid")])
def test_the_kinds_are_measured_off_the_bundled_robots(legs, bundled):
    kind = KINDS[legs]
    robot = Robot.bundled(bundled)
    model = model_of(robot)
    assert min(leg.length for leg in find_legs(model, robot)) == pytest.approx(
        kind.leg_length, abs=1e-3
    )
    assert model.body_subtreemass[1] == pytest.approx(kind.mass, abs=0.01)
    config = env_config(f"{bundled}_terrain")
    assert (config.commands.forward_velocity, config.gait.period) == (
        kind.forward_velocity,
        kind.period,
    )
    assert config.rewards.scales["torques"] == kind.torques
    assert list(config.domain_rand.added_mass_range) == list(kind.added_mass)
    assert config.domain_rand.push_velocity == kind.push_velocity
    terrain = to_dict(config.terrain)
    assert {key: terrain[key] for key in kind.terrain} == kind.terrain
    angles = dict(zip(robot.motors, robot.default_pose, strict=True))
    loads = motor_loads(model, robot, derive_standing_pose(model, robot, angles=angles))
    gains = {m: config.sim.gains(m)[::2] for m in robot.motors}  # (kp, armature)
    assert median_omega_t(loads, gains, config.dt) == pytest.approx(kind.omega_t, abs=0.005)


def test_the_action_scale_shrinks_for_stiffer_robots_and_never_passes_the_papers():
    needs_real_robots()
    scales = {n: env_config(f"{n}_flat").control.action_scale for n in ("go1", "g1", "b1_z1")}
    assert all(0 < scale <= 0.25 for scale in scales.values())
    assert scales["g1"] < 0.25 and scales["b1_z1"] > scales["go1"]  # B1's joints are softer
    loads = {"a": MotorLoad(1.0, 1.0, 0.01)}
    soft, stiff = (median_omega_t(loads, {"a": (kp, 0.0)}, 0.02) for kp in (10.0, 40.0))
    assert stiff == pytest.approx(2 * soft)  # omega grows with sqrt(kp)


def test_collision_meshes_become_capsules_while_cameras_draw_the_meshes():
    needs_real_robots()
    env = make("g1_flat", num_envs=1, seed=0, render_mode="rgb_array")
    model = env.model
    colliding = (model.geom_contype != 0) | (model.geom_conaffinity != 0)
    mesh = model.geom_type == mujoco.mjtGeom.mjGEOM_MESH
    assert not (colliding & mesh).any() and (colliding & (model.geom_bodyid > 0)).sum() > 20
    drawn = mesh & ~colliding & (model.geom_group == VISUAL_GROUP)
    assert drawn.sum() >= 24
    assert set(model.geom_group[colliding & (model.geom_bodyid > 0)]) == {HIDDEN_GROUP}
    env.close()
