"""The batched locomotion env: layout, resets, divergence, malfunctions, standing, errors, and
the quantities it reads from the simulation checked against MuJoCo's own (base-frame
velocities, torques, contacts, terminations, quaternions, the curriculum in the loop)."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from mademos import ConfigError
from mademos.envs import make, registered
from mademos.envs.step_info import final_observations

FULL = mujoco.mjtState.mjSTATE_FULLPHYSICS

DIMS = {"quadruped": 41, "humanoid": 53, "quadruped_arm": 50}


@pytest.fixture(scope="module")
def quadruped():
    env = make("quadruped_flat", num_envs=4, seed=0)
    yield env
    env.close()


def zeros(env):
    return np.zeros((env.num_envs, env.robot.num_motors))


def mj_data(env, i: int, state: np.ndarray | None = None) -> mujoco.MjData:
    """A plain MjData of the env's model in robot `i`'s physics state (or `state` [nstate]),
    with positions, velocities and sensors computed."""
    data = mujoco.MjData(env.model)
    mujoco.mj_setState(env.model, data, env.sim.state[i] if state is None else state, FULL)
    mujoco.mj_forward(env.model, data)
    return data


def set_base(env, i: int, *, lift=0.0, quat=None, lin_vel=None, ang_vel=None) -> None:
    """Edits robot `i`'s free joint in the sim state: raised by `lift` [m], orientation `quat`
    (w, x, y, z), world-frame linear velocity, base-frame angular velocity (MuJoCo's free-joint
    conventions)."""
    qpos, qvel = env.sim.slices["qpos"].start, env.sim.slices["qvel"].start
    row = env.sim.state[i]
    row[qpos + 2] += lift
    if quat is not None:
        row[qpos + 3 : qpos + 7] = quat
    if lin_vel is not None:
        row[qvel : qvel + 3] = lin_vel
    if ang_vel is not None:
        row[qvel + 3 : qvel + 6] = ang_vel


def axis_quat(axis: int, angle: float) -> np.ndarray:
    """The unit quaternion (w, x, y, z) of a rotation by `angle` about base axis 0, 1 or 2."""
    quat = np.zeros(4)
    quat[0], quat[1 + axis] = np.cos(angle / 2), np.sin(angle / 2)
    return quat


def state_part(env, name: str) -> slice:
    """Where `name` (lin_vel, ang_vel, height, contacts) sits in the privileged state."""
    start = env.layout.global_dim
    sizes = {"lin_vel": 3, "ang_vel": 3, "height": 1, "contacts": len(env.robot.feet)}
    for part, size in sizes.items():
        if part == name:
            return slice(start, start + size)
        start += size
    raise KeyError(name)


def test_registered_envs():
    robots = [*DIMS, "go1", "g1", "b1_z1"]
    walking = [f"{robot}_{ground}" for robot in robots for ground in ("flat", "terrain")]
    tasks = [
        f"humanoid_{task}{ground}"
        for task in ("move_box", "move_stick", "hold_cup")
        for ground in ("", "_flat")
    ] + ["g1_hold_cup", "g1_hold_cup_flat"]
    assert registered() == sorted(walking + tasks)


@pytest.mark.parametrize("robot", list(DIMS))
def test_global_and_branch_observation_dims(robot):
    env = make(f"{robot}_flat", num_envs=2, seed=0)
    obs, _ = env.reset()
    assert obs.shape == (2, DIMS[robot]) and obs.dtype == np.float32
    for branch, joints in env.robot.branches.items():
        assert len(env.layout.branch_index[branch]) == 5 + 3 * len(joints)
    assert env.state().shape == (2, env.state_dim)
    env.close()


def test_commands_add_a_global_category():
    env = make("quadruped_flat", num_envs=2, seed=0, commands={"random": True})
    obs, _ = env.reset()
    assert obs.shape == (2, 44)
    assert len(env.layout.branch_index["FL_leg"]) == 5 + 9 + 3
    np.testing.assert_allclose(obs[:, -3:], env.commands.values)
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
    assert quadruped.episode.episode_step[1] == 0 and quadruped.episode.episode_step[0] == 5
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
    final = final_observations(info)
    assert final.shape == (2, 41) and list(info["done_ids"]) == [0, 1]
    assert info["_final_obs"].tolist() == [True, True] and info["final_obs"].dtype == object
    assert info["final_state"].shape == (2, env.state_dim)
    # the final state describes the same last step as the final observation
    np.testing.assert_array_equal(info["final_state"][:, :41], final)
    np.testing.assert_array_equal(env.state()[:, :41], obs)  # and the state follows the reset
    assert (env.episode.episode_step == 0).all()
    np.testing.assert_allclose(obs[:, 3:5], [[0.0, 1.0]] * 2, atol=1e-6)  # new episode's clock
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


def test_motor_stuck_holds_the_joint_whatever_the_command():
    env = make("quadruped_flat", num_envs=2, seed=0)
    env.reset(seed=0)
    env.motor_stuck("FL_calf_joint", -2.0)
    m = env.robot.motors.index("FL_calf_joint")
    actions = np.tile(env.action_high, (2, 1))
    for _ in range(25):
        env.step(actions)
    q, _ = env.kinematics.joints()
    assert q[:, m] == pytest.approx(-2.0, abs=0.05)
    assert q[0, m + 3] > env.default_pose[m + 3] + 0.2  # other knees follow the command
    env.clear_malfunctions()
    for _ in range(25):
        env.step(actions)
    assert env.kinematics.joints()[0][0, m] > -1.3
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
    first = env.commands.values.copy()
    env.step(zeros(env))
    np.testing.assert_array_equal(env.commands.values, first)  # 1 step: not yet due
    env.step(zeros(env))
    assert not np.allclose(env.commands.values, first)  # 2 steps = 0.04 s: resampled
    low, high = env.config.commands.vx_range
    assert ((env.commands.values[:, 0] >= low) & (env.commands.values[:, 0] <= high)).all()
    env.close()


def test_reset_can_start_every_robot_on_one_terrain_row():
    env = make("quadruped_terrain", num_envs=6, seed=0, terrain={"levels": 3, "tile_size": 4.0})
    env.reset(seed=0, options={"terrain_level": 2})
    assert env.curriculum.levels.tolist() == [2] * 6
    np.testing.assert_allclose(env.episode.origins, env.terrain.origins[2, env.curriculum.types])
    with pytest.raises(ValueError, match=r"terrain_level must be in 0\.\.2, got 3"):
        env.reset(seed=0, options={"terrain_level": 3})
    env.close()


def test_terrain_level_on_a_flat_env_is_refused(quadruped):
    with pytest.raises(ValueError, match="needs an env with a terrain curriculum"):
        quadruped.reset(options={"terrain_level": 0})


def test_forward_velocity_is_the_base_frame_x_velocity_at_a_known_yaw():
    env = make("quadruped_flat", num_envs=2, seed=0, sim={"nthread": 1})
    env.reset(seed=0)
    # in the air (no contact slows it down), facing world +y, moving (0.3, 1, 0) in the world:
    # forward (base x) at 1 m/s, sideways (base y) at -0.3 m/s
    set_base(env, 0, lift=0.5, quat=axis_quat(2, np.pi / 2), lin_vel=[0.3, 1.0, 0.0])
    set_base(env, 1, lift=0.5, quat=axis_quat(2, np.pi), lin_vel=[0.4, 0.0, 0.0])  # backwards
    _, _, _, _, info = env.step(zeros(env))
    np.testing.assert_allclose(info["forward_velocity"], [1.0, -0.4], atol=0.02)
    lin_vel = env.state()[:, state_part(env, "lin_vel")]
    np.testing.assert_allclose(lin_vel[0, :2], [1.0, -0.3], atol=0.02)
    for i in range(2):
        data = mj_data(env, i)
        world = data.qvel[:3]
        rotation = data.xmat[1].reshape(3, 3)  # base -> world
        np.testing.assert_allclose(info["forward_velocity"][i], rotation[:, 0] @ world, atol=1e-9)
        np.testing.assert_allclose(lin_vel[i], data.sensor("base_linvel").data, atol=1e-5)
    env.close()


def test_base_angular_velocity_is_the_gyro_reading():
    still = {"init_joint_noise": 0.0}  # legs at their targets: they barely push the base
    env = make("quadruped_flat", num_envs=2, seed=0, sim={"nthread": 1}, domain_rand=still)
    env.reset(seed=0)
    set_base(env, 0, lift=0.5, quat=axis_quat(2, np.pi / 2), ang_vel=[1.0, -0.5, 0.3])
    set_base(env, 1, lift=0.5, quat=axis_quat(0, 0.4), ang_vel=[0.0, 0.8, -1.2])
    env.step(zeros(env))
    ang_vel = env.state()[:, state_part(env, "ang_vel")]
    np.testing.assert_allclose(ang_vel, [[1.0, -0.5, 0.3], [0.0, 0.8, -1.2]], atol=0.1)
    for i in range(2):
        np.testing.assert_allclose(ang_vel[i], mj_data(env, i).sensor("base_gyro").data, atol=1e-5)
    env.close()


def test_torques_are_the_forces_mujoco_applied():
    env = make("quadruped_flat", num_envs=2, seed=0, sim={"nthread": 1})
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    for _ in range(3):
        env.step(rng.uniform(-1, 1, (2, 12)))
    before = env.sim.state.copy()
    # robot 0 asks for every joint's upper limit: its thigh motors saturate at their effort
    actions = np.stack([env.action_high, rng.uniform(-1, 1, 12)])
    _, _, _, _, info = env.step(actions)
    torques = env._quantities().torques
    scale = env.config.rewards.scales["torques"] * env.dt
    for i in range(2):
        data = mj_data(env, i, before[i])
        data.ctrl[:] = env.default_pose + env.config.control.action_scale * actions[i]
        for _ in range(env.substeps):
            mujoco.mj_step(env.model, data)
        np.testing.assert_allclose(torques[i], data.actuator_force, rtol=1e-9, atol=1e-9)
        assert info["reward_terms"]["torques"][i] == pytest.approx(
            scale * np.sum(data.actuator_force**2), rel=1e-9
        )
    assert np.isclose(np.abs(torques[0]), env.model.actuator_forcerange[:, 1]).any()
    env.close()


@pytest.fixture(scope="module")
def standing() -> np.ndarray:
    """[2, nstate] physics states of two quadrupeds that stood 10 steps: feet on the ground."""
    env = make("quadruped_flat", num_envs=2, seed=0)
    env.reset(seed=0)
    for _ in range(10):
        env.step(zeros(env))
    state = env.sim.state.copy()
    env.close()
    return state


def test_foot_contacts_when_standing_and_lifted(standing):
    env = make("quadruped_flat", num_envs=2, seed=0)
    env.reset(seed=0)
    env.sim.state[:] = standing
    set_base(env, 1, lift=0.3)
    env.step(zeros(env))
    contacts = env.state()[:, state_part(env, "contacts")]
    assert contacts.tolist() == [[1.0] * 4, [0.0] * 4]
    env.close()


# Each termination alone, in a state where the other two cannot hold (upright, high enough, no
# terminal link on the ground), against the same state under the default limits.
@pytest.mark.parametrize(
    ("termination", "edit", "cause"),
    [
        ({}, {}, None),  # standing: nothing fires
        ({}, {"lift": 0.3, "quat": axis_quat(0, 1.1)}, "tilted"),  # past max_tilt = 1, in air
        ({}, {"lift": 0.3, "quat": axis_quat(1, -1.1)}, "tilted"),  # pitched, in the air
        ({"min_height": 0.4}, {}, "low"),  # standing lower than min_height
        ({"contact_links": ["FL_foot"]}, {}, "touched"),  # a terminal link on the ground
    ],
)
def test_each_termination_fires_alone_and_is_reported_as_the_cause(
    standing, termination, edit, cause
):
    env = make("quadruped_flat", num_envs=2, seed=0, termination=termination)
    env.reset(seed=0)
    env.sim.state[:] = standing
    if edit:  # robot 1 the same in the air but within the tilt limit
        set_base(env, 0, **edit)
        set_base(env, 1, lift=0.3, quat=axis_quat(0, 0.8))
    _, _, terminated, truncated, info = env.step(zeros(env))
    fires = bool(termination or edit)
    # a changed limit applies to both standing robots; a tilt only to robot 0
    assert terminated.tolist() == [fires, bool(termination)] and not truncated.any()
    np.testing.assert_array_equal(info["fell"], terminated)
    if cause is None:
        assert "fall_causes" not in info
    else:
        for name, holds in info["fall_causes"].items():
            assert holds.tolist() == (terminated.tolist() if name == cause else [False] * 2)
    env.close()


def small_terrain(types: list[str], levels: int, level: int):
    """Two quadrupeds on a small terrain of 4 m tiles, reset onto row `level`."""
    terrain = {"levels": levels, "tile_size": 4.0, "types": types, "border": 2.0}
    env = make(
        "quadruped_terrain", num_envs=2, seed=0, terrain=terrain, domain_rand={"variants": 0}
    )
    env.reset(seed=0, options={"terrain_level": level})
    return env


@pytest.mark.parametrize("speed", [0.6, 0.9])
def test_a_robot_walking_out_of_the_last_tile_for_an_episode_stays_on_the_map(speed):
    # past the heightfield's edge there is no ground: a robot that walked off it would fall
    terrain = {"levels": 2, "tile_size": 4.0, "border": 2.0}
    env = make(
        "quadruped_terrain", num_envs=1, seed=0, terrain=terrain,
        commands={"forward_velocity": speed},
    )  # fmt: skip
    farthest_start = env.terrain.origins[:, -1, 0].max() + env.config.terrain.platform / 2
    walked = 1.2 * speed * env.config.episode_length_s
    assert farthest_start + walked < env.terrain.size[0]


def test_base_height_is_measured_from_the_terrain_under_the_robot():
    # a raised platform (slope_down) and a sunk one (slope_up): the robot in the pit stands
    # below z = min_height
    env = small_terrain(["slope_down", "slope_up"], levels=2, level=1)
    z = env.sim.view("qpos")[:, 2]
    assert z[1] < env.config.termination.min_height
    np.testing.assert_allclose(env.base_height(), env.home_height, atol=1e-9)
    _, _, terminated, _, _ = env.step(zeros(env))
    assert not terminated.any()
    env.close()


def test_a_diverged_robot_is_truncated_even_where_it_counts_as_fallen():
    # min_height above the standing height: every robot, the reset one too, counts as fallen
    env = make("quadruped_flat", num_envs=2, seed=0, termination={"min_height": 1.0})
    env.reset(seed=0)
    env.sim.state[1, env.sim.slices["qvel"]] = np.nan
    _, _, terminated, truncated, info = env.step(zeros(env))
    assert info["fell"].tolist() == [True, True] and info["diverged"].tolist() == [False, True]
    assert terminated.tolist() == [True, False] and truncated.tolist() == [False, True]
    env.close()


def test_the_curriculum_sees_how_far_a_robot_walked_before_its_reset():
    env = small_terrain(["slope_up", "rough"], levels=3, level=1)
    # robot 0 "walked" 3 m (more than half a tile: up); robot 1 stayed at its start, far short
    # of half its commanded distance: down
    xy = env.episode.origins[0, :2] + [0.0, 3.0]
    qpos = env.sim.slices["qpos"].start
    env.sim.state[0, qpos : qpos + 2] = xy
    env.sim.state[0, qpos + 2] = env.terrain.height_at(xy[None])[0] + env.home_height + 0.05
    env.episode.episode_step[:] = env.max_episode_steps - 1
    _, _, _, truncated, info = env.step(zeros(env))
    assert truncated.all()
    assert env.curriculum.levels.tolist() == [2, 0]
    np.testing.assert_array_equal(info["terrain_level"], [2.0, 0.0])
    np.testing.assert_allclose(
        env.episode.origins, env.terrain.origins[[2, 0], env.curriculum.types]
    )
    env.close()


def test_a_saved_state_with_other_sensors_is_refused(quadruped):
    quadruped.reset(seed=0)
    state = quadruped.state_dict()
    state["sim"]["sensordata"] = state["sim"]["sensordata"][:, :-12]  # before torque sensors
    with pytest.raises(ValueError, match="sensor values per robot"):
        quadruped.load_state_dict(state)


RESUMED = {
    "terrain": {"levels": 3, "tile_size": 4.0},
    "commands": {"random": True, "resample_s": 0.1},
    "domain_rand": {"variants": 2, "push_interval_s": 0.1},
}


def stepped(env, steps, seed):
    rng = np.random.default_rng(seed)
    for _ in range(steps):
        obs, *_ = env.step(rng.normal(0.0, 0.5, size=env.action_space.shape))
    return obs


def test_a_loaded_state_continues_exactly_with_every_part_in_play():
    """Random commands, variants, pushes, the curriculum and both malfunctions all evolve;
    an env loaded from the state of another steps on identically."""
    first = make("quadruped_terrain", num_envs=4, seed=0, **RESUMED)
    first.reset(seed=0)
    first.motor_stuck("FL_calf_joint", -1.2)
    first.motor_noise("RR_thigh_joint", 0.1)
    stepped(first, 30, seed=1)
    state = first.state_dict()
    assert set(state) == {"sim", "rng", *first.parts()}
    assert set(first.parts()) == {
        "episode", "commands", "randomization", "malfunctions", "curriculum"
    }  # fmt: skip
    second = make("quadruped_terrain", num_envs=4, seed=5, **RESUMED)
    second.reset(seed=5)
    second.load_state_dict(state)
    np.testing.assert_array_equal(stepped(second, 30, seed=2), stepped(first, 30, seed=2))
    assert second.malfunctions.stuck.sum() == 1
    first.close()
    second.close()
