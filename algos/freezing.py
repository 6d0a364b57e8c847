"""Starting a run from another run's branch policies: some branches frozen, some afresh (the
paper's "starting point for new tasks").

A frozen branch's policy does not change while the others train: its MLP (its slice of every
grouped layer), its motors' std, its row of the DEMOS mask and the running statistics of the
observations it reads. The optimizer still steps over whole tensors (AdamW's weight decay
alone would move them), so the frozen entries are written back after every step.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import torch

from mademos.algos.actors import BranchActor
from mademos.algos.ppo import ActorCritic
from mademos.errors import ConfigError


def branch_entries(
    actor: BranchActor, agents: Sequence[str]
) -> list[tuple[torch.Tensor, torch.Tensor]]:
    """(tensor, bool mask of its entries) pairs that hold the policies of `agents`: their
    slices of the grouped MLP's weights [g, a, b] and biases [g, 1, b], the std of their own
    motors, and their rows of the DEMOS mask."""
    unknown = [a for a in agents if a not in actor.agents]
    if unknown:
        raise ConfigError(
            f"unknown branches {', '.join(unknown)}; branches: {', '.join(actor.agents)}"
        )
    rows = torch.zeros(len(actor.agents), dtype=torch.bool)
    motors = torch.zeros(actor.num_motors, dtype=torch.bool)
    for agent in agents:
        i = actor.agents.index(agent)
        rows[i] = True
        motors[actor.branch_motor_lists[i]] = True
    nets = actor.branches.nets
    entries = []
    for tensor in [*nets.weights, *nets.biases]:
        entries.append((tensor, rows.view(-1, 1, 1).expand_as(tensor)))
    entries.append((actor.log_std, motors))
    mask = getattr(actor, "mask", None)
    if mask is not None:
        entries.append((mask, rows.view(-1, 1).expand_as(mask)))
    return entries


class FrozenBranches:
    """Keeps the policies of some branches exactly as they are.

    Args:
        actor_critic: the networks; its actor must have branch policies (demos, mappo).
        agents: the branches to freeze.
    """

    def __init__(self, actor_critic: ActorCritic, agents: Sequence[str]):
        actor = actor_critic.actor
        if not isinstance(actor, BranchActor):
            raise ConfigError(
                "only branch policies (demos, mappo) can be frozen; one network over every "
                "motor (ppo) has none"
            )
        self.agents = list(agents)
        self._entries = [
            (tensor, where, tensor.detach()[where].clone())
            for tensor, where in branch_entries(actor, agents)
        ]
        observed = torch.zeros(actor_critic.obs_normalizer.mean.shape[0], dtype=torch.bool)
        for agent in agents:
            observed[actor.obs_lists[actor.agents.index(agent)]] = True
        actor_critic.obs_normalizer.frozen.copy_(observed)

    @torch.no_grad()
    def restore(self) -> None:
        """Writes the frozen entries back (after an optimizer step or a decoupling)."""
        for tensor, where, values in self._entries:
            tensor[where] = values


@torch.no_grad()
def reinitialize(
    actor: BranchActor, fresh: BranchActor, agents: Sequence[str], std: float | None = None
) -> None:
    """Gives `agents` the policies of a freshly initialized actor `fresh` of the same shape,
    their motors' action std set to `std` (None: the fresh actor's)."""
    for (tensor, where), (new, _) in zip(
        branch_entries(actor, agents), branch_entries(fresh, agents), strict=True
    ):
        tensor[where] = new[where]
    if std is not None:
        for agent in agents:
            actor.log_std[actor.branch_motor_lists[actor.agents.index(agent)]] = math.log(std)
