"""The batched locomotion env: layout, resets, divergence, malfunctions, standing, errors."""

from __future__ import annotations

import numpy as np
import pytest

from mademos import ConfigError
from mademos.envs import make, registered

DIMS = {"quadruped": 41, "humanoid": 53, "quadruped_arm": 50}


@pytest.fixture(scope="module")
def quadruped():
    env = make("quadruped_flat", num_envs=4, seed=0)
    yield env
    env.close()


def zeros(env):
    return np.zeros((env.num_envs, env.robot.num_motors))


def test_registered_envs():
    assert registered() == sorted(
        f"{robot}_{ground}" for robot in DIMS for ground in ("flat", "terrain")
    )


@pytest.mark.parametrize("robot", list(DIMS))
def test_global_and_branch_observation_dims(robot):
    env = make(f"{robot}_flat", num_envs=2, seed=0)
    obs, _ = env.reset()
    assert obs.shape == (2, DIMS[robot]) and obs.dtype == np.float32
    for branch, joints in env.robot.branches.items():
        assert len(env.layout.branch_index[branch]) == 5 + 3 * len(joints)
    assert env.state().shape == (2, env.state_dim)
    env.close()


def test_branch_observation_picks_its_own_joints(quadruped):
    obs, _ = quadruped.reset(seed=1)
    layout, robot = quadruped.layout, quadruped.robot
    index = layout.branch_index["RL_leg"]
    motors = robot.motor_indices("RL_leg")
    np.testing.assert_array_equal(index[:5], np.arange(5))  # gravity, clock
    q, _ = quadruped._joints()
    local = obs[:, index]
    np.testing.assert_allclose(local[:, 5:8], (q - robot.default_pose)[:, motors], atol=1e-6)
    np.testing.assert_allclose(local[:, 0:3], np.tile([0, 0, -1], (4, 1)), atol=1e-6)
    np.testing.assert_allclose(local[:, 3:5], [[0.0, 1.0]] * 4, atol=1e-6)  # clock at t=0


def test_commands_add_a_global_category():
    env = make("quadruped_flat", num_envs=2, seed=0, commands={"random": True})
    obs, _ = env.reset()
    assert obs.shape == (2, 44)
    assert len(env.layout.branch_index["FL_leg"]) == 5 + 9 + 3
    np.testing.assert_allclose(obs[:, -3:], env.command)
    env.close()


def test_step_info_carries_terms_velocity_and_falls(quadruped):
    quadruped.reset(seed=0)
    _, reward, terminated, truncated, info = quadruped.step(zeros(quadruped))
    assert reward.shape == terminated.shape == truncated.shape == (4,)
    assert set(info["reward_terms"]) == set(quadruped.reward_names)
    for values in info["reward_terms"].values():
        assert values.shape == (4,)
    np.testing.assert_allclose(info["target_velocity"], 0.6)
    assert info["forward_velocity"].shape == (4,) and info["fell"].dtype == bool
    assert info["diverged"].dtype == bool and not info["diverged"].any()


def test_reset_by_index_leaves_others_alone(quadruped):
    quadruped.reset(seed=0)
    for _ in range(5):
        quadruped.step(np.full((4, 12), 0.5))
    before = quadruped.sim.state.copy()
    quadruped.reset_robots(np.array([1]))
    assert quadruped.episode_step[1] == 0 and quadruped.episode_step[0] == 5
    np.testing.assert_array_equal(quadruped.sim.state[[0, 2, 3]], before[[0, 2, 3]])
    assert quadruped.sim.view("qpos", np.array([1]))[0, 2] == pytest.approx(quadruped.home_height)


def test_timeout_truncates_and_autoresets_with_final_obs():
    env = make("quadruped_flat", num_envs=2, seed=0, episode_length_s=0.1)
    env.reset(seed=0)
    for _ in range(4):
        _, _, terminated, truncated, info = env.step(zeros(env))
        assert not truncated.any() and "final_obs" not in info
    obs, _, terminated, truncated, info = env.step(zeros(env))
    assert truncated.all() and not terminated.any()
    assert info["final_obs"].shape == (2, 41) and list(info["done_ids"]) == [0, 1]
    assert info["final_state"].shape == (2, env.state_dim)
    # the final state describes the same last step as the final observation
    np.testing.assert_array_equal(info["final_state"][:, :41], info["final_obs"])
    np.testing.assert_array_equal(env.state()[:, :41], obs)  # and the state follows the reset
    assert (env.episode_step == 0).all()
    np.testing.assert_allclose(obs[:, 3:5], [[0.0, 1.0]] * 2, atol=1e-6)  # new episode's clock
    env.close()


def test_fall_terminates():
    env = make("quadruped_flat", num_envs=2, seed=0)
    env.reset(seed=0)
    qpos = env.sim.view("qpos")
    qpos[0, 3:7] = [np.cos(0.8), np.sin(0.8), 0, 0]  # rolled 1.6 rad
    env.sim.state[:, env.sim.slices["qpos"]] = qpos
    _, _, terminated, _, info = env.step(zeros(env))
    assert terminated.tolist() == [True, False] and info["fell"][0]
    env.close()


def test_diverging_robot_is_reset_and_counted():
    env = make("quadruped_flat", num_envs=3, seed=0)
    env.reset(seed=0)
    qvel = env.sim.slices["qvel"]
    env.sim.state[1, qvel] = np.nan
    obs, _, terminated, truncated, info = env.step(zeros(env))
    assert info["diverged"].tolist() == [False, True, False]
    assert truncated.tolist() == [False, True, False] and not terminated.any()
    assert np.isfinite(env.sim.state).all() and np.isfinite(obs).all()
    env.sim.state[2, qvel.start + 7] = 1e6  # far too fast
    _, _, _, truncated, info = env.step(zeros(env))
    assert info["diverged"].tolist() == [False, False, True] and truncated[2]
    env.close()


def test_motor_noise_perturbs_only_that_motor(quadruped):
    quadruped.reset(seed=0)
    quadruped.motor_noise("FR_thigh_joint", 0.5)
    try:
        obs, *_ = quadruped.step(zeros(quadruped))
        q, qd = quadruped._joints()
        layout, m = quadruped.layout, quadruped.robot.motors.index("FR_thigh_joint")
        observed = obs[:, layout.slices["joint_pos"]] + quadruped.default_pose
        error = np.abs(observed - q)
        assert (error[:, m] > 1e-3).any()
        assert np.delete(error, m, axis=1).max() < 1e-5
        vel_error = np.abs(obs[:, layout.slices["joint_vel"]] / quadruped.config.dof_vel_scale - qd)
        assert (vel_error[:, m] > 1e-3).any()
    finally:
        quadruped.clear_malfunctions()


def test_motor_stuck_holds_the_joint_whatever_the_command():
    env = make("quadruped_flat", num_envs=2, seed=0)
    env.reset(seed=0)
    env.motor_stuck("FL_calf_joint", -2.0)
    m = env.robot.motors.index("FL_calf_joint")
    actions = np.tile(env.action_high, (2, 1))
    for _ in range(25):
        env.step(actions)
    q, _ = env._joints()
    assert q[:, m] == pytest.approx(-2.0, abs=0.05)
    assert q[0, m + 3] > env.default_pose[m + 3] + 0.2  # other knees follow the command
    env.clear_malfunctions()
    for _ in range(25):
        env.step(actions)
    assert env._joints()[0][0, m] > -1.3
    env.close()


@pytest.mark.parametrize("name", sorted(f"{r}_{g}" for r in DIMS for g in ("flat", "terrain")))
def test_each_robot_stands_two_seconds_on_each_terrain(name):
    env = make(name, num_envs=10, seed=0)
    env.reset(seed=0)
    for _ in range(round(2.0 / env.dt)):
        _, _, terminated, truncated, _ = env.step(zeros(env))
        assert not terminated.any() and not truncated.any()
    upright = -env.state()[:, 2]  # gravity z in the base frame
    assert (upright > 0.95).all()
    env.close()


@pytest.mark.parametrize(
    ("actions", "message"),
    [(np.zeros((4, 11)), "shape"), (np.full((4, 12), np.nan), "NaN")],
)
def test_bad_actions_get_a_clear_error(quadruped, actions, message):
    with pytest.raises(ValueError, match=message):
        quadruped.step(actions)


def test_unknown_motor_in_malfunction(quadruped):
    with pytest.raises(ValueError, match="unknown motor 'tail'"):
        quadruped.motor_stuck("tail", 0.0)


def test_bad_config_values_are_named():
    with pytest.raises(ConfigError, match=r"sim\.substeps"):
        make("quadruped_flat", num_envs=1, sim={"substeps": "four"})
    with pytest.raises(ConfigError, match="unknown key 'gravity'"):
        make("quadruped_flat", num_envs=1, gravity=3)
    with pytest.raises(ConfigError, match="unknown env 'hexapod_flat'"):
        make("hexapod_flat")
    with pytest.raises(ConfigError, match="happiness"):
        make("quadruped_flat", rewards={"scales": {"happiness": 1.0}})


def test_domain_randomization_variants_and_pushes():
    env = make(
        "quadruped_flat",
        num_envs=32,
        seed=0,
        domain_rand={
            "variants": 4,
            "friction_range": [0.4, 1.2],
            "added_mass_range": [0.5, 1.0],
            "push_interval_s": 0.04,
            "push_velocity": 0.5,
        },
    )
    env.reset(seed=0)
    assert len(set(env.sim.variant.tolist())) > 1
    assert len(env.sim.variants) == 5 and env.sim.variants[0] is env.model  # nominal + 4 drawn
    frictions = {round(float(v.geom_friction[0, 0]), 6) for v in env.sim.variants[1:]}
    assert len(frictions) == 4 and all(0.4 <= f <= 1.2 for f in frictions)
    base = env.model.body_mass[1]
    for variant in env.sim.variants[1:]:
        assert base + 0.5 <= variant.body_mass[1] <= base + 1.0
    redrawn = make("quadruped_flat", num_envs=2, seed=5, domain_rand={"variants": 4})
    redrawn.reset(seed=0)
    same = make("quadruped_flat", num_envs=2, seed=9, domain_rand={"variants": 4})
    same.reset(seed=0)  # a seeded reset draws the same variants whatever the constructor seed
    for a, b in zip(redrawn.sim.variants, same.sim.variants, strict=True):
        np.testing.assert_array_equal(a.geom_friction, b.geom_friction)
    env.step(zeros(env))
    before = env.sim.view("qvel")[:, :2].copy()
    env.step(zeros(env))  # step 2: every robot is pushed (interval of 2 control steps)
    assert np.abs(env.sim.view("qvel")[:, :2] - before).max() > 0.1
    env.close()


def test_any_urdf_on_the_terrain_env(write_urdf):
    sphere = '<collision><geometry><sphere radius="0.05"/></geometry></collision>'
    inertial = (
        '<inertial><mass value="1"/>'
        '<inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>'
    )
    path = write_urdf(
        [
            ("left_hip", "revolute", "base", "left_leg"),
            ("right_hip", "revolute", "base", "right_leg"),
        ],
        link_xml={"base": inertial + sphere},
    )
    env = make("terrain", num_envs=3, seed=0, urdf=path, terrain={"levels": 2, "tile_size": 4.0})
    obs, _ = env.reset(seed=0)
    assert env.robot.branches == {"left_leg": ("left_hip",), "right_leg": ("right_hip",)}
    assert obs.shape == (3, 5 + 3 * 2)
    env.step(zeros(env))
    env.close()


def test_random_commands_are_resampled_on_schedule():
    env = make("quadruped_flat", num_envs=8, seed=0, commands={"random": True, "resample_s": 0.04})
    env.reset(seed=0)
    first = env.command.copy()
    env.step(zeros(env))
    np.testing.assert_array_equal(env.command, first)  # 1 step: not yet due
    env.step(zeros(env))
    assert not np.allclose(env.command, first)  # 2 steps = 0.04 s: resampled
    low, high = env.config.commands.vx_range
    assert ((env.command[:, 0] >= low) & (env.command[:, 0] <= high)).all()
    env.close()


def test_reset_can_start_every_robot_on_one_terrain_row():
    env = make("quadruped_terrain", num_envs=6, seed=0, terrain={"levels": 3, "tile_size": 4.0})
    env.reset(seed=0, options={"terrain_level": 2})
    assert env.curriculum.levels.tolist() == [2] * 6
    np.testing.assert_allclose(env.origins, env.terrain.origins[2, env.curriculum.types])
    with pytest.raises(ValueError, match=r"terrain_level must be in 0\.\.2, got 3"):
        env.reset(seed=0, options={"terrain_level": 3})
    env.close()


def test_terrain_level_on_a_flat_env_is_refused(quadruped):
    with pytest.raises(ValueError, match="needs an env with a terrain curriculum"):
        quadruped.reset(options={"terrain_level": 0})
