"""Loading a finished run (mademos.loaded_run): its actor, its env views and the policies it
exports."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from mademos.loaded_run import load_run
from mademos.training.trainer import Trainer
from tests.training.runs import config


def test_load_run_gives_the_trained_actor_and_honours_each_mask_entry(tmp_path):
    trainer = Trainer(config("demos", iterations=1), tmp_path / "run")
    trainer.train()
    trainer.close()
    loaded = load_run(tmp_path / "run")
    assert loaded.config == trainer.config
    assert loaded.checkpoint == {"iteration": 1, "env_steps": 384}
    assert repr(loaded) == "LoadedRun(demos on quadruped_flat, iteration 1, 384 steps)"
    env = loaded.make_env(3, view="robots")
    obs, _ = env.reset(seed=0)
    env.close()
    merged = torch.as_tensor(obs)
    with torch.no_grad():
        normalized = trainer.actor_critic.obs_normalizer(merged)
        expected = trainer.actor_critic.actor(normalized).numpy()
        outputs = trainer.actor_critic.actor.branch_outputs(normalized).numpy()  # [3, branches, 12]
    actions = loaded.policy(obs)
    np.testing.assert_allclose(actions, expected, rtol=1e-6, atol=1e-6)
    loaded.actor_critic.actor.mask[1, 5] = 0.0  # cut branch 1's output to motor 5
    cut = loaded.policy(obs)
    np.testing.assert_allclose(actions[:, 5] - cut[:, 5], outputs[:, 1, 5], rtol=1e-5, atol=1e-6)
    others = np.arange(12) != 5
    np.testing.assert_array_equal(cut[:, others], actions[:, others])


def test_exported_agent_policy_uses_only_its_own_observation(finished_run):
    run = finished_run("mappo")
    loaded = load_run(run)
    policy = loaded.agent_policy()
    env = loaded.make_env(2)
    obs, _ = env.reset(seed=0)
    joint = loaded.policy(obs)
    for agent in env.agents:
        action = policy(agent, obs[agent][0])
        assert action.shape == (3,)
        np.testing.assert_allclose(action, joint[agent][0], atol=1e-5)
    with pytest.raises(ValueError, match="unknown agent"):
        policy("tail", obs["FL_leg"][0])
    env.close()


@pytest.mark.parametrize("algo", ["demos", "ppo", "mappo"])
def test_the_policy_answers_each_env_view_in_its_own_form(algo, finished_run):
    run = load_run(finished_run(algo))
    agents_env, robots_env = run.make_env(3), run.make_env(3, view="robots")
    single = run.parallel_env()
    obs, _ = agents_env.reset(seed=0)
    global_obs, _ = robots_env.reset(seed=0)
    one, _ = single.reset(seed=0)
    actions = run.policy(obs)
    assert {a: v.shape for a, v in actions.items()} == {
        a: (3, agents_env.action_space(a).shape[0]) for a in agents_env.agents
    }
    robot_actions = run.policy(global_obs)
    np.testing.assert_allclose(
        agents_env.actions.combine(actions, 3), robot_actions, rtol=1e-5, atol=1e-6
    )
    single_actions = run.policy(one)
    assert all(single_actions[a].shape == single.action_space(a).shape for a in single.agents)
    single.step(single_actions)
    agents_env.step(actions)
    robots_env.step(robot_actions)
    with pytest.raises(ValueError, match="one observation per agent"):
        run.policy({"FL_leg": obs["FL_leg"]})
    with pytest.raises(ValueError, match=r"global observations of shape \[N, 41\]"):
        run.policy(global_obs[:, :5])
    with pytest.raises(ValueError, match="view must be"):
        run.make_env(1, view="robot")
    for env in (agents_env, robots_env, single):
        env.close()


def test_wrong_action_types_are_one_clear_error(finished_run):
    run = load_run(finished_run("demos"))
    agents_env, robots_env, single = run.make_env(2), run.make_env(2, "robots"), run.parallel_env()
    agents_env.reset(seed=0)
    robots_env.reset(seed=0)
    single.reset(seed=0)
    with pytest.raises(TypeError, match="the multi-agent env takes a dict of actions"):
        agents_env.step(np.zeros((2, 12)))
    with pytest.raises(TypeError, match=r"takes robot actions as one array of shape \(2, 12\)"):
        robots_env.step({"FL_leg": np.zeros((2, 12))})
    with pytest.raises(TypeError, match="step takes a dict of actions, one per agent"):
        single.step(np.zeros(12))
    for env in (agents_env, robots_env, single):
        env.close()
