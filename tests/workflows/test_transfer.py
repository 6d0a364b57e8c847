"""Transfer to the object tasks: composition replaces exactly the controllers' branches,
`transfer` writes its result, and bad input is one clear line."""

from __future__ import annotations

import json
import shutil

import numpy as np
import pytest

from mademos.cli import main
from mademos.envs.controllers import PostureController
from mademos.errors import ConfigError
from mademos.loaded_run import load_run
from mademos.workflows.transfer import ComposedPolicy, task_overrides, transfer

ARMS = ["left_arm", "right_arm"]


def composed(run, controllers):
    env = run.make_env(2, **task_overrides("humanoid_move_box_flat", run))
    obs, _ = env.reset(seed=0)
    return env, obs, ComposedPolicy(run, env, [c(env.env) for c in controllers])


def summed(env, actions):
    """The robot's action [N, n] the multi-agent env makes of per-agent actions."""
    robot = env.env.robot
    total = np.zeros((2, robot.num_motors))
    for agent, action in actions.items():
        if env.action_mode == "global":
            total += action
        else:
            total[:, robot.motor_indices(agent)] += action
    return total


def left_arm_down(env):
    return PostureController(env, ["left_arm"], {"left_elbow": -0.5}, name="test")


@pytest.mark.parametrize("algo", ["demos", "ppo", "mappo"])
def test_composition_replaces_exactly_the_controllers_branches(finished_run, algo):
    run = load_run(finished_run(algo, "humanoid_flat"))
    env, obs, policy = composed(run, [left_arm_down])
    robot = env.env.robot
    assert policy.replaced == ["left_arm"] and policy.kept == ["right_arm", "left_leg", "right_leg"]
    actions = policy(obs)
    learned = run.policy(obs)
    arm = robot.motor_indices("left_arm")
    rest = np.setdiff1d(np.arange(robot.num_motors), arm)
    controller = left_arm_down(env.env)({"left_arm": obs["left_arm"]})["left_arm"]
    total = summed(env, actions)
    assert total[:, arm] == pytest.approx(controller)  # the controller alone on its motors
    if algo == "demos":  # the left arm's own policy is gone, also from the other motors
        kept = sum(learned[a] for a in policy.kept)
        assert total[:, rest] == pytest.approx(kept[:, rest])
    else:  # the network (ppo) or the other agents (mappo) act as before
        assert total[:, rest] == pytest.approx(summed(env, learned)[:, rest])
    for agent in policy.kept:
        if env.action_mode == "local":
            assert actions[agent] == pytest.approx(learned[agent])
    env.close()


def test_composition_takes_one_robots_observations_from_the_pettingzoo_env(finished_run):
    run = load_run(finished_run("demos", "humanoid_flat"))
    env = run.parallel_env(**task_overrides("humanoid_hold_cup_flat", run))
    obs, _ = env.reset(seed=0)
    policy = ComposedPolicy(run, env.batched, [left_arm_down(env.batched.env)])
    actions = policy(obs)
    assert all(actions[a].shape == env.action_space(a).shape for a in env.agents)
    env.step(actions)
    env.close()


def test_transfer_of_a_tiny_run_writes_its_result(finished_run, tmp_path):
    run_dir = shutil.copytree(finished_run("demos", "humanoid_flat"), tmp_path / "run")
    result = transfer(run_dir, "humanoid_move_box_flat", num_envs=2, seconds=0.5)
    written = json.loads((run_dir / "transfer" / "humanoid_move_box_flat-last.json").read_text())
    assert written == result
    assert result["replaced"] == ARMS and result["kept"] == ["left_leg", "right_leg"]
    assert 0.0 <= result["object_held_rate"] <= 1.0 and "spill_rate" not in result
    assert result["env"] == "humanoid_flat" and result["task"] == "humanoid_move_box_flat"


def test_a_task_keeps_what_the_run_changed_in_its_env(finished_run):
    run = load_run(finished_run("demos", "humanoid_flat"))
    run.config.env.last_action = "none"  # as if trained with --set env.last_action=none
    overrides = task_overrides("humanoid_hold_cup", run)
    assert "last_action" not in overrides and overrides["terrain"] is not None
    assert overrides["held_object"]["name"] == "cup"


def test_bad_transfers_are_one_line_and_exit_2(finished_run, capsys):
    quadruped = str(finished_run("demos"))
    assert main(["transfer", quadruped, "--task", "humanoid_move_box", "--num-envs", "1"]) == 2
    err = capsys.readouterr().err.strip()
    assert "made for the robot 'humanoid'" in err and len(err.splitlines()) == 1
    humanoid = str(finished_run("demos", "humanoid_flat"))
    assert main(["transfer", humanoid, "--task", "humanoid_fly", "--num-envs", "1"]) == 2
    assert "unknown task 'humanoid_fly'" in capsys.readouterr().err
    run = load_run(humanoid)
    env = run.make_env(1)
    with pytest.raises(ConfigError, match="left_wing"):
        PostureController(env.env, ["left_wing"])
    with pytest.raises(ConfigError, match="two controllers"):
        ComposedPolicy(run, env, [left_arm_down(env.env), left_arm_down(env.env)])
    env.close()
