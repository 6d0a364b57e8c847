"""Collecting rollouts: the fused policy step, stored values and bootstrapped rewards, episode
statistics, the per-step means, connection strengths, threads."""

from __future__ import annotations

import copy

import numpy as np
import pytest
import torch

from mademos.algos.demos import connection_column, connection_strength, motor_strength
from mademos.training import train_config
from mademos.training import trainer as trainer_module
from mademos.training.collector import EpisodeTracker, gaussian_log_prob
from mademos.training.trainer import Trainer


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
    assert float(trainer.actor_critic.obs_normalizer.count) == 16  # the step saw the batch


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
    normalizers = copy.deepcopy(trainer.actor_critic.state_dict())
    eager = collector._act(obs, state, noise)
    eager_normalizers = copy.deepcopy(trainer.actor_critic.state_dict())
    trainer.actor_critic.load_state_dict(normalizers)
    compiled = collector.act(obs, state, noise)
    assert collector.act.compiled
    # the normalizer updates (count included) happen inside the compiled graph too
    for name, value in trainer.actor_critic.state_dict().items():
        torch.testing.assert_close(value, eager_normalizers[name], msg=name)
    for field in ("obs", "states", "means", "actions", "log_probs", "connections"):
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
    actor, storage = trainer.actor_critic.actor, trainer.storage
    with torch.no_grad():
        outputs = actor.branch_outputs(storage.obs.reshape(-1, storage.obs.shape[-1]))
    expected = connection_strength(outputs, actor.branch_motors, p=2.0).numpy()
    row = trainer.collector.connections()
    trainer.close()
    for i, a in enumerate(actor.agents):
        for j, b in enumerate(actor.agents):
            assert row[f"strength/{a}->{b}"] == pytest.approx(expected[i, j], rel=1e-4)


def test_collection_runs_the_networks_on_rollout_threads(tmp_path, monkeypatch):
    previous = torch.get_num_threads()
    # two for the networks (a 16-robot run would take one by itself), one while collecting
    trainer = make_trainer(tmp_path / "run", "demos", **{"runner.torch_threads": 2})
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
        expected = trainer.actor_critic.critic(states.reshape(-1, states.shape[-1]))
    torch.testing.assert_close(trainer.storage.values, expected.reshape(states.shape[:2]))


def test_a_diverged_robot_is_counted_apart_and_not_bootstrapped(tmp_path, monkeypatch):
    trainer = make_trainer(tmp_path / "run", "ppo", **{"runner.precision": "float32"})
    env, step = trainer.env, trainer.env.step
    raw_rewards = []

    def step_with_faults(actions):
        if len(raw_rewards) == 5:
            env.env.sim.state[3, env.env.sim.slices["qvel"]] = np.nan  # robot 3 diverges
            env.env.episode.episode_step[4] = env.env.max_episode_steps - 1  # robot 4 times out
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


def test_episode_tracker_counts_each_ending_apart_and_restarts_the_sums():
    tracker = EpisodeTracker(4)
    no = np.zeros(4, dtype=bool)

    def mask(*ids):
        m = no.copy()
        m[list(ids)] = True
        return m

    assert tracker.summary()["episodes"] == 0.0
    assert all(np.isnan(v) for k, v in tracker.summary().items() if k != "episodes")
    tracker.step(np.array([1.0, 2.0, 3.0, 4.0]), no, no, no)
    # robot 0 falls, 1 times out, 2 diverges (the env marks it truncated), 3 goes on
    tracker.step(np.array([0.5, 0.25, 0.125, 1.0]), mask(0), mask(1, 2), mask(2))
    assert tracker.finished_returns == [1.5, 2.25, 3.125]
    assert tracker.finished_lengths == [2, 2, 2]
    np.testing.assert_array_equal(tracker.returns, [0.0, 0.0, 0.0, 5.0])
    np.testing.assert_array_equal(tracker.lengths, [0, 0, 0, 2])
    # robot 0 falls at its time limit (a fall), robot 1 times out again
    tracker.step(np.array([2.0, 3.0, 1.0, 1.0]), mask(0), mask(0, 1), no)
    summary = tracker.summary()
    assert summary == pytest.approx(
        {
            "episodes": 5.0,
            "episode_return": pytest.approx((1.5 + 2.25 + 3.125 + 2.0 + 3.0) / 5),
            "episode_length": pytest.approx((2 + 2 + 2 + 1 + 1) / 5),
            "fall_rate": pytest.approx(2 / 5),
            "timeout_rate": pytest.approx(2 / 5),
            "diverged_rate": pytest.approx(1 / 5),
        }
    )
    # a new iteration: the statistics restart, the running episodes go on
    tracker.clear()
    assert tracker.summary()["episodes"] == 0.0
    assert np.isnan(tracker.summary()["fall_rate"])
    tracker.step(np.array([1.0, 1.0, 1.0, 1.0]), no, mask(3), no)
    assert tracker.finished_returns == [7.0] and tracker.finished_lengths == [4]
    summary = tracker.summary()
    assert (summary["fall_rate"], summary["timeout_rate"], summary["diverged_rate"]) == (0, 1, 0)


def test_the_policy_step_samples_around_the_actor_mean(tmp_path):
    trainer = make_trainer(tmp_path / "run", "demos", **{"runner.precision": "float32"})
    collector, policy = trainer.collector, trainer.actor_critic
    trainer.close()
    torch.manual_seed(1)
    obs = torch.randn(16, trainer.env.layout.global_dim) * 2.0 + 1.0
    state = torch.randn(16, trainer.env.state_dim)
    noise = torch.randn(16, trainer.env.robot.num_motors)
    step = collector.act(obs, state, noise)
    obs_n, state_n = policy.normalize(obs, state)  # after the step folded the batch in
    torch.testing.assert_close(step.obs, obs_n)
    torch.testing.assert_close(step.states, state_n)
    with torch.no_grad():
        means = policy.actor(obs_n)
        outputs = policy.actor.branch_outputs(obs_n)
    std = policy.actor.log_std.detach().exp()
    torch.testing.assert_close(step.means, means)
    torch.testing.assert_close(step.stds, std.expand(16, -1))
    torch.testing.assert_close(step.actions, means + std * noise)
    normal = torch.distributions.Normal(means, std)
    torch.testing.assert_close(step.log_probs, normal.log_prob(step.actions).sum(dim=-1))
    p = trainer.config.demos.p
    strength, motors = step.connections
    torch.testing.assert_close(
        strength, connection_strength(outputs, policy.actor.branch_motors, p)
    )
    torch.testing.assert_close(motors, motor_strength(outputs))


def test_a_timeout_is_bootstrapped_with_the_critic_on_the_final_state(tmp_path, monkeypatch):
    """Robot 4 times out at step 5: its stored reward is r + gamma V(final state). Robot 3
    diverges and robot 5 falls at its time limit: theirs, like every other, is the raw r."""
    trainer = make_trainer(tmp_path / "run", "ppo", **{"runner.precision": "float32"})
    env, step, policy = trainer.env, trainer.env.step, trainer.actor_critic
    agent = env.agents[0]
    raw_rewards, dones, final_values = [], [], []

    def step_with_faults(actions):
        faulty = len(raw_rewards) == 5
        if faulty:
            env.env.sim.state[3, env.env.sim.slices["qvel"]] = np.nan
            env.env.episode.episode_step[[4, 5]] = env.env.max_episode_steps - 1
        result = step(actions)
        _, rewards, terminations, truncations, infos = result
        if faulty:
            terminations[agent][5] = True  # the same array for every agent
            info = infos[agent]
            row = info["final_state"][list(info["done_ids"]).index(4)]
            with torch.no_grad():
                state = policy.state_normalizer(torch.as_tensor(row[None], dtype=torch.float32))
                final_values.append(float(policy.critic(state)[0]))
        raw_rewards.append(rewards[agent].copy())
        dones.append(terminations[agent] | truncations[agent])
        return result

    monkeypatch.setattr(env, "step", step_with_faults)
    trainer.collector.collect()
    trainer.close()
    expected = np.array(raw_rewards)
    expected[5, 4] += trainer.config.ppo.gamma * final_values[0]
    assert abs(expected[5, 4] - raw_rewards[5][4]) > 1e-3  # the bootstrap is visible
    np.testing.assert_allclose(trainer.storage.rewards.numpy(), expected, rtol=1e-5, atol=1e-6)
    np.testing.assert_array_equal(trainer.storage.dones.numpy(), np.array(dones, dtype=float))
    assert np.flatnonzero(dones[5]).tolist() == [3, 4, 5]
    summary = trainer.collector.episodes.summary()
    assert summary["episodes"] == 3
    assert summary["diverged_rate"] == summary["timeout_rate"] == summary["fall_rate"] == 1 / 3


def test_collect_returns_the_per_step_means_of_the_reward_and_its_terms(tmp_path, monkeypatch):
    trainer = make_trainer(tmp_path / "run", "ppo")
    env, step = trainer.env, trainer.env.step
    infos, rewards = [], []

    def recording_step(actions):
        result = step(actions)
        rewards.append(result[1][env.agents[0]].copy())
        infos.append(result[4][env.agents[0]])
        return result

    monkeypatch.setattr(env, "step", recording_step)
    env.env.sim.state[2, env.env.sim.slices["qvel"]] = np.nan  # one divergence in 24 steps
    means = trainer.collector.collect()
    trainer.close()
    assert len(rewards) == 24
    terms = infos[0]["reward_terms"]
    expected = {
        "reward": np.mean([r.mean() for r in rewards]),
        "forward_velocity": np.mean([i["forward_velocity"].mean() for i in infos]),
        "target_velocity": np.mean([i["target_velocity"].mean() for i in infos]),
        "diverged": 1 / 24,
        **{f"reward/{k}": np.mean([i["reward_terms"][k].mean() for i in infos]) for k in terms},
    }
    assert means == pytest.approx(expected)


def test_demos_connections_over_overlapping_branches(tmp_path):
    """FR_hip_joint on both front legs' branches: C_ij, C_ij / C_jj for i != j, and S_im for
    the shared motor only, each against the rollout's outputs."""
    legs = {
        leg: [f"{leg}_hip_joint", f"{leg}_thigh_joint", f"{leg}_calf_joint"]
        for leg in ("FL", "FR", "RL", "RR")
    }
    branches = {f"{leg}_leg": motors for leg, motors in legs.items()}
    branches["FL_leg"] = [*branches["FL_leg"], "FR_hip_joint"]
    trainer = make_trainer(
        tmp_path / "run", "demos", **{"runner.precision": "float32", "env.branches": branches}
    )
    trainer.collector.collect()
    actor, storage = trainer.actor_critic.actor, trainer.storage
    with torch.no_grad():
        outputs = actor.branch_outputs(storage.obs.reshape(-1, storage.obs.shape[-1]))
    strength = connection_strength(outputs, actor.branch_motors, trainer.config.demos.p)
    motors = motor_strength(outputs).numpy()
    strength = strength.numpy()
    row = trainer.collector.connections()
    trainer.close()
    agents, shared = actor.agents, trainer.env.robot.motors.index("FR_hip_joint")
    expected = {}
    for i, a in enumerate(agents):
        expected[f"motor_strength/{a}->FR_hip_joint"] = motors[i, shared]
        for j, b in enumerate(agents):
            expected[f"strength/{a}->{b}"] = strength[i, j]
            if i != j:
                expected[connection_column(a, b)] = strength[i, j] / strength[j, j]
    assert row == pytest.approx(expected, rel=1e-4)
