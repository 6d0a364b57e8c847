"""The transfer tasks' held objects: the scene, the grasp, holding while standing, and the
grip giving (dropped) or the cup tilting (spilled)."""

from __future__ import annotations

import numpy as np
import pytest

from mademos.envs.controllers import grasp_controller
from mademos.envs.registry import make
from mademos.errors import ConfigError

TASKS = ["humanoid_move_box", "humanoid_move_stick", "humanoid_hold_cup"]
ONE_THREAD = {"sim": {"nthread": 1}}


def standing_actions(env):
    """Legs at the standing pose, the holding arms driven by the task's grasp controller."""
    controller = grasp_controller(env)
    actions = np.zeros((env.num_envs, env.robot.num_motors))
    obs = {agent: np.zeros((env.num_envs, 1)) for agent in controller.agents}
    for agent, own in controller(obs).items():
        actions[:, env.robot.motor_indices(agent)] = own
    return actions


@pytest.mark.parametrize("task", TASKS)
def test_each_task_builds_and_steps_with_finite_values(task):
    env = make(task, num_envs=3, seed=0, **ONE_THREAD)
    obs, _ = env.reset(seed=0)
    rng = np.random.default_rng(0)
    for _ in range(10):
        actions = rng.uniform(-0.5, 0.5, size=env.action_space.shape)
        obs, reward, *_, info = env.step(actions)
        assert np.isfinite(obs).all() and np.isfinite(reward).all()
        for key in ("object_tilt", "object_offset", "grip_force"):
            assert np.isfinite(info[key]).all()
    assert {"object_held", "object_offset"} <= set(info["reward_terms"])
    env.close()


@pytest.mark.parametrize("task", TASKS)
def test_the_grasp_controller_holds_the_object_for_five_seconds_standing_still(task):
    env = make(f"{task}_flat", num_envs=4, seed=0, commands={"forward_velocity": 0.0}, **ONE_THREAD)
    env.reset(seed=0)
    actions = standing_actions(env)
    for _ in range(round(5.0 / env.dt)):
        _, _, terminated, truncated, info = env.step(actions)
        assert not terminated.any() and not truncated.any()
        assert info["object_held"].all() and not info["dropped"].any()
        assert not info["spilled"].any()
    assert info["object_offset"].max() < 0.05  # still in the hands
    env.close()


def test_the_object_starts_in_the_hands_with_the_arms_in_the_grasp_posture():
    env = make("humanoid_move_box_flat", num_envs=2, seed=0, **ONE_THREAD)
    env.reset(seed=0)
    q, _ = env.kinematics.joints()
    for motor, angle in env.posture.items():
        assert q[:, env.robot.motors.index(motor)] == pytest.approx(angle, abs=0.06)
    _, _, *_, info = env.step(standing_actions(env))
    assert info["object_offset"].max() < 0.01
    env.close()


def test_a_zero_action_holds_the_grasp_and_observations_stay_relative_to_standing():
    env = make(
        "humanoid_move_box_flat",
        num_envs=2,
        seed=0,
        commands={"forward_velocity": 0.0},
        **ONE_THREAD,
    )
    walking = make("humanoid_flat", num_envs=1, **ONE_THREAD)
    arms = [env.robot.motors.index(m) for m in env.posture]
    legs = [i for i in range(env.robot.num_motors) if i not in arms]
    assert env.action_offset[arms] == pytest.approx(list(env.posture.values()))
    assert env.action_offset[legs] == pytest.approx(walking.action_offset[legs])
    assert env.action_low[legs] == pytest.approx(walking.action_low[legs])
    env.reset(seed=0)
    for _ in range(round(1.0 / env.dt)):
        obs, _, terminated, _, info = env.step(np.zeros(env.action_space.shape))
    assert info["object_held"].all() and not terminated.any()
    q, _ = env.kinematics.joints()
    assert obs[:, env.layout.slices["joint_pos"]] == pytest.approx(q - env.default_pose, abs=1e-5)
    env.close()
    walking.close()


def test_a_hand_forced_away_drops_the_object_and_it_falls():
    env = make("humanoid_move_box_flat", num_envs=2, seed=0, **ONE_THREAD)
    env.reset(seed=0)
    actions = standing_actions(env)
    left_arm = env.robot.motor_indices("left_arm")
    actions[1, left_arm] = env.action_low[left_arm]  # robot 1 yanks its left arm away
    dropped_at = None
    for step in range(50):
        *_, info = env.step(actions)
        if dropped_at is None and info["dropped"][1]:
            dropped_at = step
    assert dropped_at is not None and info["dropped"].tolist() == [False, True]
    assert not info["object_held"][1] and info["object_offset"][1] > 0.1  # it fell away
    env.close()


def test_a_tilted_cup_spills_and_a_new_episode_fills_it():
    env = make("humanoid_hold_cup_flat", num_envs=2, seed=0, **ONE_THREAD)
    env.reset(seed=0)
    actions = standing_actions(env)
    elbow = env.robot.motors.index("left_elbow")
    for _ in range(50):  # robot 1 slowly straightens its elbow (a jerk would drop the cup)
        actions[1, elbow] = min(actions[1, elbow] + 0.1, env.action_high[elbow])
        *_, info = env.step(actions)
    assert info["object_held"].all()
    assert info["spilled"].tolist() == [False, True]
    assert info["object_tilt"][1] > env.config.held_object.spill_tilt
    env.reset_robots(np.array([1]))
    *_, info = env.step(standing_actions(env))
    assert not info["spilled"].any() and info["object_held"].all()
    env.close()


def test_the_held_state_is_saved_and_restored():
    env = make("humanoid_move_box_flat", num_envs=2, seed=0, **ONE_THREAD)
    env.reset(seed=0)
    env.held_object.let_go(np.array([0]))
    state = env.state_dict()
    other = make("humanoid_move_box_flat", num_envs=2, seed=1, **ONE_THREAD)
    other.reset(seed=1)
    other.load_state_dict(state)
    assert other.held_object.held.tolist() == [False, True]
    assert other.sim.eq_active[:, other.held_object.grips].tolist() == [[0, 0], [1, 1]]
    env.close()
    other.close()


def test_bad_object_configs_are_one_clear_error():
    with pytest.raises(ConfigError, match="no link 'left_paw'"):
        make("humanoid_move_box", held_object={"hands": {"left_paw": [0, 0, 0]}})
    with pytest.raises(ConfigError, match="cannot reach"):
        make("humanoid_move_box", held_object={"held_position": [1.0, 0.0, 0.0]})
    with pytest.raises(ConfigError, match="need an env with a held_object"):
        make("humanoid_flat", rewards={"scales": {"object_held": 1.0}})


def test_a_dropped_object_costs_only_its_holding_reward():
    env = make("humanoid_move_box_flat", num_envs=2, seed=0, **ONE_THREAD)
    env.reset(seed=0)
    env.held_object.let_go(np.array([1]))
    for _ in range(25):  # robot 1's box falls away from its held position
        *_, info = env.step(standing_actions(env))
    terms = info["reward_terms"]
    assert info["object_offset"][1] > 0.2 and terms["object_offset"][1] == 0.0
    assert terms["object_held"][1] == 0.0 and terms["object_held"][0] > 0.0
    assert terms["object_offset"][0] < 0.0  # the held box's small offset still counts
    env.close()
