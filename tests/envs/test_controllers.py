"""Branch controllers: the actions a posture controller gives, and what it refuses."""

from __future__ import annotations

import numpy as np
import pytest

from mademos.envs.controllers import PostureController, grasp_controller
from mademos.envs.registry import make
from mademos.errors import ConfigError
from tests.real_robots import needs_real_robots


@pytest.fixture(scope="module")
def env():
    env = make("humanoid_hold_cup_flat", num_envs=3, sim={"nthread": 1})
    yield env
    env.close()


def test_a_posture_controller_commands_its_angles_and_the_standing_pose_elsewhere(env):
    controller = PostureController(env, ["right_arm"], {"right_elbow": -1.0})
    out = controller({"right_arm": np.zeros((3, 7))})
    index = env.robot.motor_indices("right_arm")
    targets = env.default_pose[index] + env.config.control.action_scale * out["right_arm"]
    elbow = list(env.robot.branches["right_arm"]).index("right_elbow")
    assert out["right_arm"].shape == (3, len(index))
    assert targets[:, elbow] == pytest.approx([-1.0] * 3)
    others = np.delete(targets, elbow, axis=1)
    assert others == pytest.approx(np.delete(np.tile(env.default_pose[index], (3, 1)), elbow, 1))
    single = controller({"right_arm": np.zeros(7)})["right_arm"]
    assert single.shape == (len(index),) and single == pytest.approx(out["right_arm"][0])


def test_the_cup_controller_drives_the_left_arm_only_at_the_grasp_posture(env):
    controller = grasp_controller(env)
    assert controller.agents == ("left_arm",) and controller.name == "pi_cup"
    action = controller({"left_arm": np.zeros(5)})["left_arm"]
    index = env.robot.motor_indices("left_arm")
    targets = env.action_offset[index] + env.config.control.action_scale * action
    assert targets == pytest.approx([env.posture[m] for m in env.robot.branches["left_arm"]])
    assert action == pytest.approx(0.0)  # a zero action already holds the grasp


def test_bad_controllers_are_one_clear_error(env):
    with pytest.raises(ConfigError, match="left_wing"):
        PostureController(env, ["left_wing"])
    with pytest.raises(ConfigError, match="no driven branch"):
        PostureController(env, ["left_arm"], {"right_elbow": 0.0})
    with pytest.raises(ValueError, match="needs the observations"):
        PostureController(env, ["left_arm"])({"right_arm": np.zeros(3)})
    walking = make("humanoid_flat", num_envs=1, sim={"nthread": 1})
    with pytest.raises(ConfigError, match="holds no object"):
        grasp_controller(walking)
    walking.close()


def test_a_shared_motor_gets_the_controllers_action_once_and_the_free_arm_is_kept():
    needs_real_robots()
    env = make("g1_hold_cup_flat", num_envs=2, seed=0)
    controller = grasp_controller(env)
    assert controller.agents == ("left_arm",)  # the cup is in the left hand; the waist comes along
    both = PostureController(env, ["left_arm", "right_arm"], env.posture)
    robot = env.robot
    summed = np.zeros(robot.num_motors)
    for agent, action in both.actions.items():
        summed[robot.motor_indices(agent)] += action
    target = env.action_offset + env.config.control.action_scale * summed
    for motor in robot.shared_motors():  # the waist, set once, at its posture angle
        i = robot.motors.index(motor)
        assert target[i] == pytest.approx(env.posture.get(motor, env.default_pose[i]))
    env.close()


def held_still(name: str, compensate: bool) -> tuple[float, float]:
    """(the largest |angle - grasp posture| [rad] of the holding arm's motors, the cup's
    tilt [rad]) after 0.5 s of robots standing with the cup on zero actions elsewhere."""
    env = make(name, num_envs=2, seed=0, held_object={"compensate_gravity": compensate})
    env.reset(seed=0)
    controller = grasp_controller(env)
    actions = np.zeros((2, env.robot.num_motors))
    for agent, action in controller({a: np.zeros((2, 1)) for a in controller.agents}).items():
        actions[:, env.robot.motor_indices(agent)] += action
    for _ in range(25):
        *_, info = env.step(actions)
    q, _ = env.kinematics.joints()
    held = [m for m in env.posture if m in env.robot.branches[controller.agents[0]]]
    sag = max(abs(q[:, env.robot.motors.index(m)] - env.posture[m]).max() for m in held)
    env.close()
    return float(sag), float(info["object_tilt"].max())


@pytest.mark.parametrize("name", ["humanoid_hold_cup_flat", "g1_hold_cup_flat"])
def test_gravity_compensation_holds_the_posture_where_a_plain_hold_sags(name):
    if name.startswith("g1"):
        needs_real_robots()
    plain_sag, plain_tilt = held_still(name, compensate=False)
    sag, tilt = held_still(name, compensate=True)
    assert sag < plain_sag / 2 and tilt < plain_tilt
