"""GAE against a hand computation; minibatches cover the rollout."""

from __future__ import annotations

import pytest
import torch

from mademos.algos.storage import RolloutStorage, gae


def test_gae_matches_a_hand_computation():
    gamma, lam = 0.9, 0.8
    rewards = torch.tensor([[1.0], [0.0], [2.0]])
    values = torch.tensor([[0.5], [1.0], [1.5]])
    dones = torch.tensor([[0.0], [1.0], [0.0]])
    last = torch.tensor([2.0])
    # step 2: delta = 2 + 0.9 * 2.0 - 1.5 = 2.3; A2 = 2.3
    # step 1: the episode ends here: delta = 0 - 1.0 = -1.0; A1 = -1.0
    # step 0: delta = 1 + 0.9 * 1.0 - 0.5 = 1.4; A0 = 1.4 + 0.9 * 0.8 * (-1.0) = 0.68
    advantages, returns = gae(rewards, values, dones, last, gamma, lam)
    assert advantages[:, 0].tolist() == pytest.approx([0.68, -1.0, 2.3])
    assert returns[:, 0].tolist() == pytest.approx([1.18, 0.0, 3.8])


def test_gae_with_lambda_one_is_the_discounted_return_minus_value():
    rewards = torch.ones(4, 2)
    values = torch.zeros(4, 2)
    advantages, _ = gae(rewards, values, torch.zeros(4, 2), torch.zeros(2), gamma=0.5, lam=1.0)
    assert advantages[0].tolist() == pytest.approx([1 + 0.5 + 0.25 + 0.125] * 2)


def test_minibatches_cover_every_sample_once_per_epoch():
    storage = RolloutStorage(
        steps=3, num_envs=4, obs_dim=2, state_dim=1, num_motors=1, device="cpu"
    )
    for t in range(3):
        storage.add(
            obs=torch.arange(4.0)[:, None].repeat(1, 2) + 10 * t,
            states=torch.zeros(4, 1),
            actions=torch.zeros(4, 1),
            means=torch.zeros(4, 1),
            stds=torch.ones(4, 1),
            log_probs=torch.zeros(4),
            values=torch.zeros(4),
            rewards=torch.zeros(4),
            dones=torch.zeros(4),
        )
    storage.finish(torch.zeros(4), 0.99, 0.95)
    batches = list(
        storage.minibatches(count=3, epochs=2, generator=torch.Generator().manual_seed(0))
    )
    assert len(batches) == 6 and all(b["obs"].shape == (4, 2) for b in batches)
    first_epoch = torch.cat([b["obs"][:, 0] for b in batches[:3]])
    assert sorted(first_epoch.tolist()) == sorted(
        [10.0 * t + i for t in range(3) for i in range(4)]
    )
