"""GAE and returns against hand computations (dones mid-rollout, a bootstrap value at the end);
minibatches cover every sample exactly once per epoch with their fields kept together."""

from __future__ import annotations

import pytest
import torch

from mademos.algos.storage import RolloutStorage, gae

FIELDS = ("obs", "states", "actions", "means", "stds", "log_probs", "values")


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


def test_gae_defaults_are_the_papers_gamma_and_lambda():
    generator = torch.Generator().manual_seed(0)
    rewards, values = torch.randn(5, 3, generator=generator), torch.randn(5, 3, generator=generator)
    dones, last = torch.zeros(5, 3), torch.randn(3, generator=generator)
    for default, explicit in zip(
        gae(rewards, values, dones, last),
        gae(rewards, values, dones, last, 0.99, 0.95),
        strict=True,
    ):
        torch.testing.assert_close(default, explicit)


def filled_storage(rewards, values, dones, obs_dim=2):
    """A storage of T x N steps whose rewards, values and dones [T, N] are given and whose
    other fields encode each sample's flat index i = t * N + n (obs [i, -i], actions i + 0.5,
    ...), so a minibatch row can be traced back to its sample."""
    steps, num_envs = rewards.shape
    storage = RolloutStorage(steps, num_envs, obs_dim, 1, 1, device="cpu")
    for t in range(steps):
        index = torch.arange(num_envs, dtype=torch.float32) + t * num_envs
        storage.add(
            obs=torch.stack([index, -index], dim=1),
            states=2 * index[:, None],
            actions=index[:, None] + 0.5,
            means=index[:, None] - 0.5,
            stds=index[:, None] + 100,
            log_probs=-index,
            values=values[t],
            rewards=rewards[t],
            dones=dones[t],
        )
    return storage


def test_finish_computes_advantages_and_returns_with_dones_and_a_bootstrap_value():
    gamma, lam = 0.9, 0.8  # gamma * lam = 0.72
    rewards = torch.tensor([[1.0, 0.5], [0.0, -1.0], [2.0, 1.0], [-1.0, 3.0]])  # [T=4, N=2]
    values = torch.tensor([[0.5, 2.0], [1.0, -0.5], [1.5, 0.0], [0.2, 1.0]])
    dones = torch.tensor([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [0.0, 0.0]])
    last = torch.tensor([2.0, -2.0])  # V(s_T), bootstraps the unfinished episodes
    storage = filled_storage(rewards, values, dones)
    assert storage.step == 4
    storage.finish(last, gamma, lam)
    # robot 0, done after step 1:
    #   t3: delta = -1 + 0.9 * 2 - 0.2 = 0.6;   A3 = 0.6
    #   t2: delta = 2 + 0.9 * 0.2 - 1.5 = 0.68;  A2 = 0.68 + 0.72 * 0.6 = 1.112
    #   t1: delta = 0 - 1 = -1 (no bootstrap); A1 = -1 (no trace from t2)
    #   t0: delta = 1 + 0.9 * 1 - 0.5 = 1.4;    A0 = 1.4 + 0.72 * -1 = 0.68
    # robot 1, done after step 2:
    #   t3: delta = 3 + 0.9 * -2 - 1 = 0.2;     A3 = 0.2
    #   t2: delta = 1 - 0 = 1;                  A2 = 1
    #   t1: delta = -1 + 0.9 * 0 + 0.5 = -0.5;  A1 = -0.5 + 0.72 * 1 = 0.22
    #   t0: delta = 0.5 + 0.9 * -0.5 - 2 = -1.95; A0 = -1.95 + 0.72 * 0.22 = -1.7916
    expected = torch.tensor([[0.68, -1.7916], [-1.0, 0.22], [1.112, 1.0], [0.6, 0.2]])
    torch.testing.assert_close(storage.advantages, expected)
    torch.testing.assert_close(storage.returns, expected + values)  # R = A + V
    assert storage.step == 0  # the next rollout writes from the start


def test_add_writes_each_field_at_the_current_step():
    storage = filled_storage(torch.zeros(3, 4), torch.zeros(3, 4), torch.zeros(3, 4))
    assert storage.obs.shape == (3, 4, 2) and storage.log_probs.shape == (3, 4)
    assert storage.obs[2, 1].tolist() == [9.0, -9.0]  # t = 2, n = 1: i = 9
    assert storage.stds[1, 3].tolist() == [107.0]


def minibatch_setup():
    storage = filled_storage(torch.zeros(3, 4), torch.zeros(3, 4), torch.zeros(3, 4))
    storage.finish(torch.zeros(4), 0.99, 0.95)
    flat = torch.arange(12, dtype=torch.float32).reshape(3, 4)
    storage.values = flat * 3
    storage.advantages, storage.returns = flat * 5, flat * 7
    return storage


def sample_index(batch):
    """[B] the flat sample index of every row, after checking that all fields agree on it."""
    index = batch["obs"][:, 0]
    torch.testing.assert_close(batch["obs"][:, 1], -index)
    torch.testing.assert_close(batch["states"][:, 0], 2 * index)
    torch.testing.assert_close(batch["actions"][:, 0], index + 0.5)
    torch.testing.assert_close(batch["means"][:, 0], index - 0.5)
    torch.testing.assert_close(batch["stds"][:, 0], index + 100)
    torch.testing.assert_close(batch["log_probs"], -index)
    torch.testing.assert_close(batch["values"], 3 * index)
    torch.testing.assert_close(batch["advantages"], 5 * index)
    torch.testing.assert_close(batch["returns"], 7 * index)
    return index


def test_minibatches_cover_every_sample_once_per_epoch():
    storage = minibatch_setup()
    batches = list(
        storage.minibatches(count=3, epochs=2, generator=torch.Generator().manual_seed(0))
    )
    assert len(batches) == 6
    assert all(b["obs"].shape == (4, 2) and b["log_probs"].shape == (4,) for b in batches)
    epochs = [torch.cat([sample_index(b) for b in batches[k : k + 3]]) for k in (0, 3)]
    for order in epochs:
        assert sorted(order.tolist()) == list(range(12))
    # shuffled, and anew for each epoch
    assert epochs[0].tolist() != list(range(12))
    assert epochs[0].tolist() != epochs[1].tolist()


def test_minibatches_follow_the_given_generator_only():
    storage = minibatch_setup()

    def order(seed):
        torch.manual_seed(seed)  # the global generator must not matter
        batches = storage.minibatches(2, 1, torch.Generator().manual_seed(3))
        return torch.cat([sample_index(b) for b in batches]).tolist()

    assert order(0) == order(1)


def test_minibatches_of_an_uneven_split_are_equal_and_disjoint():
    storage = minibatch_setup()
    batches = list(storage.minibatches(5, 1, torch.Generator().manual_seed(0)))
    # 12 samples in 5 minibatches: 5 x 2 distinct samples (the 2 left over wait for next epoch)
    assert [len(b["obs"]) for b in batches] == [2] * 5
    seen = torch.cat([sample_index(b) for b in batches]).tolist()
    assert len(set(seen)) == 10
