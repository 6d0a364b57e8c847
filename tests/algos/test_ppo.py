"""PPO loss terms on tiny tensors, the KL, and the adaptive learning rate."""

from __future__ import annotations

import math

import pytest
import torch

from mademos.algos.actors import DemosActor
from mademos.algos.critic import Critic
from mademos.algos.ppo import (
    PPO,
    ActorCritic,
    PPOConfig,
    adapt_learning_rate,
    gaussian_kl,
    surrogate_loss,
    value_loss,
)
from mademos.algos.storage import RolloutStorage


def test_surrogate_clips_the_ratio():
    old = torch.zeros(3)
    new = torch.log(torch.tensor([1.5, 0.5, 1.0]))  # ratios 1.5, 0.5, 1.0
    advantages = torch.tensor([1.0, -1.0, 2.0])
    # min(r A, clip(r) A): 1.5 -> clipped 1.2 * 1; 0.5 * -1 = -0.5 vs 0.8 * -1 = -0.8 -> -0.8; 2
    expected = -(1.2 - 0.8 + 2.0) / 3
    assert float(surrogate_loss(new, old, advantages, clip=0.2)) == pytest.approx(expected)


def test_value_loss_takes_the_larger_of_clipped_and_unclipped():
    values = torch.tensor([1.0, 0.0])
    old = torch.tensor([0.5, 0.0])
    returns = torch.tensor([2.0, 1.0])
    # sample 0: unclipped (1 - 2)^2 = 1; clipped 0.5 + 0.2 = 0.7 -> (0.7 - 2)^2 = 1.69
    # sample 1: both (0 - 1)^2 = 1
    assert float(value_loss(values, old, returns, clip=0.2)) == pytest.approx((1.69 + 1.0) / 2)


def test_gaussian_kl():
    mean, std = torch.zeros(1, 2), torch.ones(1, 2)
    assert float(gaussian_kl(mean, std, mean, std)) == 0.0
    shifted = torch.tensor([[1.0, 0.0]])
    assert float(gaussian_kl(mean, std, shifted, std)) == pytest.approx(0.5)
    wider = torch.full((1, 2), 2.0)
    expected = 2 * (math.log(2.0) + 1 / 8 - 0.5)
    assert float(gaussian_kl(mean, std, mean, wider)) == pytest.approx(expected)


@pytest.mark.parametrize(("kl", "expected"), [(0.05, 1e-3 / 1.5), (0.001, 1.5e-3), (0.01, 1e-3)])
def test_adaptive_learning_rate(kl, expected):
    assert adapt_learning_rate(1e-3, kl, desired=0.01) == pytest.approx(expected)


def test_learning_rate_stays_in_bounds():
    assert adapt_learning_rate(1e-5, 1.0, 0.01) == 1e-5
    assert adapt_learning_rate(1e-2, 0.0001, 0.01) == 1e-2


def test_paper_defaults():
    config = PPOConfig()
    assert (config.steps_per_env, config.epochs, config.minibatches) == (24, 5, 4)
    assert (config.gamma, config.lam, config.clip) == (0.99, 0.95, 0.2)
    assert (config.entropy_coef, config.desired_kl, config.learning_rate) == (0.005, 0.01, 5e-4)
    assert (config.weight_decay, config.demos_lambda, config.demos_p) == (0.01, 0.01, 2.0)


def test_negative_learning_rate_is_refused():
    with pytest.raises(ValueError, match="learning_rate"):
        PPOConfig(learning_rate=-1e-3)


def tiny_update_setup(seed=0):
    """A two-branch DEMOS policy and a filled 4 x 8 rollout."""
    torch.manual_seed(seed)
    actor = DemosActor({"A": [0, 1, 2], "B": [3, 4]}, {"A": [0], "B": [1, 2]}, 5, 3, (16, 8))
    policy = ActorCritic(actor, Critic(4, (16, 8)), obs_dim=5, state_dim=4)
    storage = RolloutStorage(
        steps=4, num_envs=8, obs_dim=5, state_dim=4, num_motors=3, device="cpu"
    )
    for _ in range(4):
        mean = torch.randn(8, 3)
        storage.add(
            obs=torch.randn(8, 5),
            states=torch.randn(8, 4),
            actions=mean + torch.randn(8, 3),
            means=mean,
            stds=torch.ones(8, 3),
            log_probs=torch.randn(8),
            values=torch.randn(8),
            rewards=torch.randn(8),
            dones=torch.zeros(8),
        )
    storage.finish(torch.zeros(8), 0.99, 0.95)
    return policy, storage


def test_compiled_update_matches_eager():
    results = []
    for compile in (False, True):
        policy, storage = tiny_update_setup()
        ppo = PPO(policy, PPOConfig(epochs=2, minibatches=2), compile=compile)
        losses = ppo.update(storage, torch.Generator().manual_seed(0))
        results.append((losses, [p.detach().clone() for p in policy.parameters()]))
        assert ppo.minibatch_losses.compiled is compile
    (eager_losses, eager_params), (compiled_losses, compiled_params) = results
    assert set(eager_losses) == set(compiled_losses)
    for name, value in eager_losses.items():
        assert compiled_losses[name] == pytest.approx(value, rel=1e-4, abs=1e-6), name
    for a, b in zip(eager_params, compiled_params, strict=True):
        torch.testing.assert_close(a, b, rtol=1e-4, atol=1e-6)
