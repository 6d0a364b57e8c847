"""Collecting rollouts: the fused policy step, stored values, connection strengths, threads."""

from __future__ import annotations

import copy

import numpy as np
import pytest
import torch

from mademos import train_config
from mademos import trainer as trainer_module
from mademos.algos.demos import connection_strength
from mademos.collector import gaussian_log_prob
from mademos.trainer import Trainer


def make_trainer(run_dir, algo, iterations=1, **assignments):
    flags = {
        "runner.num_envs": 16,
        "runner.total_steps": 24 * 16 * iterations,
        "runner.progress": False,
    }
    config = train_config.resolve(algo, "quadruped_flat", flags=flags, assignments=assignments)
    return Trainer(config, run_dir)


def test_log_prob_from_the_noise_is_the_gaussian_log_density():
    torch.manual_seed(0)
    mean, log_std, noise = torch.randn(6, 4), torch.randn(4) * 0.3, torch.randn(6, 4)
    action = mean + log_std.exp() * noise
    expected = torch.distributions.Normal(mean, log_std.exp()).log_prob(action).sum(dim=-1)
    torch.testing.assert_close(gaussian_log_prob(noise, log_std), expected)


@pytest.mark.parametrize("algo", ["demos", "mappo", "ppo"])
def test_agent_actions_combine_into_the_stored_action(algo, tmp_path):
    trainer = make_trainer(tmp_path / "run", algo)
    collector = trainer.collector
    obs = torch.as_tensor(collector.obs, dtype=torch.float32)
    state = torch.as_tensor(trainer.env.state(), dtype=torch.float32)
    step = collector.act(obs, state, torch.randn(16, trainer.env.robot.num_motors))
    trainer.close()
    shares = {a: s.numpy() for a, s in step.agent_actions.items()}
    np.testing.assert_allclose(
        trainer.env.actions.combine(shares, 16), step.actions.numpy(), rtol=1e-5, atol=1e-6
    )
    assert float(trainer.policy.obs_normalizer.count) == 16  # the step saw the batch


@pytest.mark.compile
def test_compiled_rollout_step_matches_eager(tmp_path, monkeypatch):
    monkeypatch.setattr(trainer_module, "COMPILE_MIN_ITERATIONS", 1)
    trainer = make_trainer(tmp_path / "run", "demos")
    trainer.close()
    collector = trainer.collector
    torch.manual_seed(0)
    obs = torch.randn(16, trainer.env.layout.global_dim) * 2.0 + 1.0
    state = torch.randn(16, trainer.env.state_dim)
    noise = torch.randn(16, trainer.env.robot.num_motors)
    normalizers = copy.deepcopy(trainer.policy.state_dict())
    eager = collector._act(obs, state, noise)
    eager_normalizers = copy.deepcopy(trainer.policy.state_dict())
    trainer.policy.load_state_dict(normalizers)
    compiled = collector.act(obs, state, noise)
    assert collector.act.compiled
    # the normalizer updates (count included) happen inside the compiled graph too
    for name, value in trainer.policy.state_dict().items():
        torch.testing.assert_close(value, eager_normalizers[name], msg=name)
    for field in ("obs", "states", "means", "actions", "log_probs", "strength"):
        torch.testing.assert_close(
            getattr(compiled, field), getattr(eager, field), rtol=1e-2, atol=1e-3, msg=field
        )
    states = torch.randn(24 * 16, trainer.env.state_dim)
    assert collector.rollout_values.compiled
    torch.testing.assert_close(
        collector.rollout_values(states), collector.values(states), rtol=1e-2, atol=1e-2
    )


def test_demos_connections_are_those_of_the_collecting_policy_on_the_rollout(tmp_path):
    trainer = make_trainer(tmp_path / "run", "demos", **{"runner.precision": "float32"})
    trainer.collector.collect()
    actor, storage = trainer.policy.actor, trainer.storage
    with torch.no_grad():
        outputs = actor.branch_outputs(storage.obs.reshape(-1, storage.obs.shape[-1]))
    expected = connection_strength(outputs, actor.branch_motors).numpy()
    row = trainer.collector.connections()
    trainer.close()
    for i, a in enumerate(actor.agents):
        for j, b in enumerate(actor.agents):
            assert row[f"strength/{a}->{b}"] == pytest.approx(expected[i, j], rel=1e-4)


def test_collection_runs_the_networks_on_rollout_threads(tmp_path, monkeypatch):
    previous = torch.get_num_threads()
    torch.set_num_threads(2)
    trainer = make_trainer(tmp_path / "run", "demos")
    counts = []
    step = trainer.env.step

    def counting_step(actions):
        counts.append(torch.get_num_threads())
        return step(actions)

    monkeypatch.setattr(trainer.env, "step", counting_step)
    trainer.run_iteration()
    trainer.close()
    after = torch.get_num_threads()
    torch.set_num_threads(previous)
    assert counts == [trainer.config.runner.rollout_threads] * 24 == [1] * 24
    assert after == 2  # the update and everything after: all threads


def test_stored_values_are_the_critic_on_the_stored_states(tmp_path):
    trainer = make_trainer(tmp_path / "run", "mappo", **{"runner.precision": "float32"})
    trainer.collector.collect()
    trainer.close()
    states = trainer.storage.states
    with torch.no_grad():
        expected = trainer.policy.critic(states.reshape(-1, states.shape[-1]))
    torch.testing.assert_close(trainer.storage.values, expected.reshape(states.shape[:2]))


def test_a_diverged_robot_is_counted_apart_and_not_bootstrapped(tmp_path, monkeypatch):
    trainer = make_trainer(tmp_path / "run", "ppo", **{"runner.precision": "float32"})
    env, step = trainer.env, trainer.env.step
    raw_rewards = []

    def step_with_faults(actions):
        if len(raw_rewards) == 5:
            env.env.sim.state[3, env.env.sim.slices["qvel"]] = np.nan  # robot 3 diverges
            env.env.episode_step[4] = env.env.max_episode_steps - 1  # robot 4 times out
        result = step(actions)
        raw_rewards.append(result[1][env.agents[0]])
        return result

    monkeypatch.setattr(env, "step", step_with_faults)
    trainer.collector.collect()
    trainer.close()
    stored = trainer.storage.rewards[5].numpy()
    assert stored[3] == pytest.approx(raw_rewards[5][3])  # not bootstrapped
    assert stored[4] > raw_rewards[5][4] + 1e-3 or stored[4] < raw_rewards[5][4] - 1e-3
    assert trainer.storage.dones[5, 3] == trainer.storage.dones[5, 4] == 1.0
    summary = trainer.collector.episodes.summary()
    assert summary["episodes"] == 2
    assert summary["diverged_rate"] == summary["timeout_rate"] == 0.5
    assert summary["fall_rate"] == 0.0
