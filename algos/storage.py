"""Rollout storage and generalized advantage estimation. Shapes: T steps, N robots."""

from __future__ import annotations

from collections.abc import Iterator

import torch


def gae(
    rewards: torch.Tensor,
    values: torch.Tensor,
    dones: torch.Tensor,
    last_values: torch.Tensor,
    gamma: float = 0.99,
    lam: float = 0.95,
) -> tuple[torch.Tensor, torch.Tensor]:
    """Generalized advantage estimation.

    Args:
        rewards: [T, N] (timeouts already bootstrapped into the reward).
        values: [T, N] V(s_t).
        dones: [T, N] 1 where the episode ended after step t.
        last_values: [N] V(s_T) of the state after the last step.

    Returns:
        (advantages [T, N], returns [T, N]).
    """
    advantages = torch.zeros_like(rewards)
    running = torch.zeros_like(last_values)
    next_values = last_values
    for t in reversed(range(rewards.shape[0])):
        alive = 1.0 - dones[t]
        delta = rewards[t] + gamma * next_values * alive - values[t]
        running = delta + gamma * lam * alive * running
        advantages[t] = running
        next_values = values[t]
    return advantages, advantages + values


class RolloutStorage:
    """One iteration of experience: T steps of N robots.

    Attributes:
        obs: [T, N, D] global observations (the union of the agents' local observations).
        states: [T, N, S] privileged states for the critic.
        actions: [T, N, n] sampled robot actions.
        log_probs, values, rewards, dones: [T, N].
        means, stds: [T, N, n] the action distribution the actions came from (for the KL).
    """

    def __init__(
        self, steps: int, num_envs: int, obs_dim: int, state_dim: int, num_motors: int, device
    ):
        def buffer(*shape):
            return torch.zeros(steps, num_envs, *shape, device=device)

        self.steps, self.num_envs = steps, num_envs
        self.obs, self.states = buffer(obs_dim), buffer(state_dim)
        self.actions, self.means, self.stds = (
            buffer(num_motors),
            buffer(num_motors),
            buffer(num_motors),
        )
        self.log_probs, self.values, self.rewards, self.dones = (
            buffer(),
            buffer(),
            buffer(),
            buffer(),
        )
        self.advantages, self.returns = buffer(), buffer()
        self.step = 0

    def add(self, **fields: torch.Tensor) -> None:
        for name, value in fields.items():
            getattr(self, name)[self.step] = value
        self.step += 1

    def finish(self, last_values: torch.Tensor, gamma: float, lam: float) -> None:
        """Computes advantages and returns; the storage is then full."""
        self.advantages, self.returns = gae(
            self.rewards, self.values, self.dones, last_values, gamma, lam
        )
        self.step = 0

    def minibatches(
        self, count: int, epochs: int, generator: torch.Generator
    ) -> Iterator[dict[str, torch.Tensor]]:
        """`epochs` passes over the flattened batch in `count` random minibatches each."""
        total = self.steps * self.num_envs
        flat = {
            name: getattr(self, name).reshape(total, *getattr(self, name).shape[2:])
            for name in (
                "obs",
                "states",
                "actions",
                "means",
                "stds",
                "log_probs",
                "values",
                "advantages",
                "returns",
            )
        }
        size = total // count
        for _ in range(epochs):
            order = torch.randperm(total, generator=generator).to(self.obs.device)
            for k in range(count):
                index = order[k * size : (k + 1) * size]
                # index_select copies whole rows: cheaper than advanced indexing (BENCHMARKS.md)
                yield {name: tensor.index_select(0, index) for name, tensor in flat.items()}
