"""Observations: the layout's groups and branch indices, the env's observation against MuJoCo's
state group by group, each agent's local view, motor noise touching only its motor, and the
three kinds of last-action observation."""

from __future__ import annotations

import numpy as np
import pytest

from mademos import ConfigError
from mademos.envs import BatchedMultiAgentEnv, make
from mademos.envs.observations import ObservationLayout

from .test_locomotion import axis_quat, mj_data, set_base, zeros


def hand_layout(command: bool) -> dict[str, slice]:
    """The global groups of 3 motors, written out: gravity, clock, 3 x per motor, command."""
    groups = {"gravity": slice(0, 3), "clock": slice(3, 5), "joint_pos": slice(5, 8)}
    groups |= {"joint_vel": slice(8, 11), "last_action": slice(11, 14)}
    return groups | ({"command": slice(14, 17)} if command else {})


@pytest.mark.parametrize("command", [False, True])
def test_layout_groups_and_branch_indices(command):
    # branch x holds motors a and c (not adjacent), listed out of motor order; y holds b
    layout = ObservationLayout(["a", "b", "c"], {"x": ["c", "a"], "y": ["b"]}, command)
    assert layout.slices == hand_layout(command)
    assert layout.global_dim == (17 if command else 14)
    tail = [14, 15, 16] if command else []
    np.testing.assert_array_equal(
        layout.branch_index["x"], [0, 1, 2, 3, 4, 7, 5, 10, 8, 13, 11, *tail]
    )
    np.testing.assert_array_equal(layout.branch_index["y"], [0, 1, 2, 3, 4, 6, 9, 12, *tail])


def test_assemble_puts_each_group_at_its_slice():
    layout = ObservationLayout(["a", "b", "c"], {"x": ["a", "c"], "y": ["b"]}, True)
    sizes = {"gravity": 3, "clock": 2, "joint_pos": 3, "joint_vel": 3, "last_action": 3}
    groups = {
        name: np.full((2, size), 10.0 * k) + np.arange(size)
        for k, (name, size) in enumerate({**sizes, "command": 3}.items())
    }
    obs = layout.assemble(groups)
    assert obs.shape == (2, 17) and obs.dtype == np.float32
    np.testing.assert_array_equal(obs, np.concatenate(list(groups.values()), axis=1))


def test_projected_gravity_at_a_known_tilt():
    still = {"init_joint_noise": 0.0}  # legs at their targets: they barely turn the base
    env = make("quadruped_flat", num_envs=2, seed=0, domain_rand=still)
    env.reset(seed=0)
    set_base(env, 0, lift=0.4, quat=axis_quat(0, 0.5))
    set_base(env, 1, lift=0.4, quat=axis_quat(1, -0.3))
    obs, *_ = env.step(zeros(env))
    # rolled by 0.5 about x: gravity leans to -y in the base frame; pitched by -0.3 about y: -x
    expected = [[0.0, -np.sin(0.5), -np.cos(0.5)], [np.sin(-0.3), 0.0, -np.cos(0.3)]]
    np.testing.assert_allclose(obs[:, env.layout.slices["gravity"]], expected, atol=0.01)
    env.close()


@pytest.fixture(scope="module")
def stepped():
    """A quadruped pair with random commands after 3 steps of random actions, in the air and
    tilted: (env, obs [2, D], the last actions [2, n])."""
    env = make("quadruped_flat", num_envs=2, seed=0, commands={"random": True})
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    for _ in range(2):
        env.step(rng.uniform(-1, 1, (2, 12)))
    set_base(env, 0, lift=0.4, quat=axis_quat(0, 0.5))
    set_base(env, 1, lift=0.4, quat=axis_quat(1, -0.3))
    actions = rng.uniform(-3, 3, (2, 12))  # beyond the bounds for some motors: clipped
    obs, *_ = env.step(actions)
    yield env, obs, actions
    env.close()


def test_every_group_of_the_global_observation_sits_where_the_layout_says(stepped):
    env, obs, actions = stepped
    slices = env.layout.slices
    clipped = np.clip(actions, env.action_low, env.action_high)
    assert (clipped != actions).any()  # the last action observed is the one applied
    phase = 2 * np.pi * 3 * env.dt / env.config.gait.period  # the clock after 3 steps
    for i in range(2):
        data = mj_data(env, i)
        q, qd = data.qpos[env.kinematics.qpos_ids], data.qvel[env.kinematics.qvel_ids]
        got = {name: obs[i, part] for name, part in slices.items()}
        base_to_world = data.xmat[1].reshape(3, 3)
        np.testing.assert_allclose(got["gravity"], base_to_world.T @ [0, 0, -1], atol=1e-6)
        np.testing.assert_allclose(got["clock"], [np.sin(phase), np.cos(phase)], atol=1e-6)
        np.testing.assert_allclose(got["joint_pos"], q - env.default_pose, atol=1e-6)
        np.testing.assert_allclose(got["joint_vel"], qd * env.config.dof_vel_scale, atol=1e-6)
        np.testing.assert_allclose(got["last_action"], clipped[i], atol=1e-6)
        np.testing.assert_allclose(got["command"], env.commands.values[i], atol=1e-6)


def test_each_agent_sees_its_own_joints_and_the_shared_groups(stepped):
    env, obs, _ = stepped
    slices, motors = env.layout.slices, env.robot.motors

    def group(name, index=slice(None)):
        return obs[:, slices[name]][:, index]

    for branch, joints in env.robot.branches.items():
        own = [motors.index(j) for j in joints]
        expected = np.concatenate(
            [group("gravity"), group("clock")]
            + [group(g, own) for g in ("joint_pos", "joint_vel", "last_action")]
            + [group("command")],
            axis=1,
        )
        np.testing.assert_array_equal(obs[:, env.layout.branch_index[branch]], expected)


def test_motor_noise_changes_only_that_motors_position_and_velocity():
    # two identical envs stepped alike: noise changes what is observed, never the physics
    clean, noisy = (make("quadruped_flat", num_envs=2, seed=0) for _ in range(2))
    for env in (clean, noisy):
        env.reset(seed=0)
    noisy.motor_noise("FR_thigh_joint", 0.5)
    m = noisy.robot.motors.index("FR_thigh_joint")
    slices = noisy.layout.slices
    noisy_columns = [slices["joint_pos"].start + m, slices["joint_vel"].start + m]
    actions = np.random.default_rng(0).uniform(-1, 1, (3, 2, 12))
    for step_actions in actions:
        expected, *_ = clean.step(step_actions)
        observed, *_ = noisy.step(step_actions)
        np.testing.assert_array_equal(noisy.sim.state, clean.sim.state)
        assert (np.abs(observed - expected)[:, noisy_columns] > 1e-4).all()
        np.testing.assert_array_equal(
            np.delete(observed, noisy_columns, axis=1), np.delete(expected, noisy_columns, axis=1)
        )
    noisy.clear_malfunctions()
    np.testing.assert_array_equal(noisy.step(zeros(noisy))[0], clean.step(zeros(clean))[0])
    for env in (clean, noisy):
        env.close()


def test_without_the_last_action_each_branch_sees_its_joints_only():
    layout = ObservationLayout(["a", "b", "c"], {"x": ["c", "a"], "y": ["b"]}, False, False)
    assert "last_action" not in layout.slices and layout.global_dim == 11
    np.testing.assert_array_equal(layout.branch_index["x"], [0, 1, 2, 3, 4, 7, 5, 10, 8])
    env = make("quadruped_flat", num_envs=2, last_action="none")
    assert env.layout.global_dim == 5 + 2 * 12
    env.close()


def agents_env(mode, action_mode="global"):
    return BatchedMultiAgentEnv(make("quadruped_flat", num_envs=2, last_action=mode), action_mode)


@pytest.mark.parametrize("action_mode", ["global", "local"])
def test_own_last_action_is_each_branchs_own_output_not_the_sum(action_mode):
    own_env, applied_env = agents_env("own", action_mode), agents_env("applied", action_mode)
    rng = np.random.default_rng(0)
    actions = {a: rng.uniform(-0.2, 0.2, size=(2, own_env.actions.size[a])) for a in own_env.agents}
    for env in (own_env, applied_env):
        env.reset(seed=0)
    own_obs, *_ = own_env.step(actions)
    applied_obs, *_ = applied_env.step(actions)
    robot = own_env.robot
    last = slice(-len(robot.branches["FL_leg"]), None)  # the branch's last-action entries
    for agent in own_env.agents:
        motors = robot.motor_indices(agent)
        mine = actions[agent] if action_mode == "local" else actions[agent][:, motors]
        np.testing.assert_allclose(own_obs[agent][:, last], mine, rtol=1e-6)
    summed = own_env.actions.combine(actions, 2)
    np.testing.assert_allclose(
        applied_obs["FL_leg"][:, last], summed[:, robot.motor_indices("FL_leg")], rtol=1e-6
    )
    if action_mode == "global":  # there the other legs' outputs reach the applied action
        assert not np.allclose(own_obs["FL_leg"][:, last], applied_obs["FL_leg"][:, last])
    own_env.close()
    applied_env.close()


def test_own_last_action_needs_the_multi_agent_view_and_unshared_motors():
    env = make("quadruped_flat", num_envs=2, last_action="own")
    env.reset(seed=0)
    with pytest.raises(RuntimeError, match="step it through its multi-agent view"):
        env.step(zeros(env))
    env.close()
    legs = {
        f"{leg}_leg": [f"{leg}_{j}_joint" for j in ("hip", "thigh", "calf")]
        for leg in ["FL", "FR", "RL", "RR"]
    }
    legs["FL_leg"].append("FR_hip_joint")
    with pytest.raises(ConfigError, match="share no motor; shared: FR_hip_joint"):
        make("quadruped_flat", last_action="own", branches=legs)
    with pytest.raises(ConfigError, match="last_action must be one of applied, own, none"):
        make("quadruped_flat", last_action="summed")
