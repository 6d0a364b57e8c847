"""The three actors. They differ only in how observations reach motors:

- `CentralizedActor` (ppo): one MLP, global observation -> all motors.
- `LocalActors` (mappo): one MLP per branch, local observation -> the branch's own motors.
- `DemosActor` (demos): one MLP per branch, local observation -> all motors; the action mean is
  the sum over branches of mask_i * pi_i(o_i) (paper, Methods).

Every actor reads the global observation [B, D] (the union of the agents' observations) and
picks each branch's local part with its index; every actor has a learned log std [n] and
reports per-agent action means for the multi-agent env's action mode.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import torch
from torch import nn

from mademos.algos.networks import GroupedMLP, mlp


class Actor(nn.Module):
    """Base: a diagonal Gaussian policy over n motors with a learned state-independent std.
    Every actor takes the same arguments (the algorithm registry builds any of them alike).

    Args:
        obs_index: agent -> indices of its local observation in the global one.
        branch_motor_index: agent -> indices of its branch's motors.
        obs_dim: D, the global observation size.
        num_motors: n.
        hidden: the hidden sizes of its MLPs (default: the actor's `HIDDEN`).
        init_std: the action std at the start.

    Attributes:
        agents: branch names.
        num_motors: n.
        log_std: [n] learned log standard deviation.
    """

    HIDDEN: tuple[int, ...] = ()

    def __init__(
        self,
        obs_index: Mapping[str, Sequence[int]],
        branch_motor_index: Mapping[str, Sequence[int]],
        obs_dim: int,
        num_motors: int,
        hidden: Sequence[int] | None = None,
        init_std: float = 1.0,
    ):
        super().__init__()
        self.agents, self.num_motors = list(obs_index), num_motors
        self.hidden = tuple(hidden or self.HIDDEN)
        self.log_std = nn.Parameter(torch.full((num_motors,), float(torch.tensor(init_std).log())))

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        """Action mean [B, n] from global observations [B, D]."""
        raise NotImplementedError

    def agent_means(self, obs: torch.Tensor) -> dict[str, torch.Tensor]:
        """Per-agent means in the agents' action spaces; combined by the env they give forward()."""
        raise NotImplementedError


def padded_index(indices: Sequence[Sequence[int]], pad: int) -> torch.Tensor:
    """[g, max len] index rows, short rows filled with `pad`."""
    width = max(len(i) for i in indices)
    return torch.tensor([list(i) + [pad] * (width - len(i)) for i in indices], dtype=torch.long)


class BranchNetworks(nn.Module):
    """One MLP per branch on its local observation, evaluated in one grouped pass.

    Args:
        obs_index: agent -> indices of its local observation in the global one (D entries).
        obs_dim: D.
        hidden: hidden sizes of every branch MLP.
        out_sizes: output size per agent.
    """

    def __init__(
        self,
        obs_index: Mapping[str, Sequence[int]],
        obs_dim: int,
        hidden: Sequence[int],
        out_sizes: Sequence[int],
    ):
        super().__init__()
        indices = [list(i) for i in obs_index.values()]
        # padding points at an extra zero column appended to the observation
        self.register_buffer("gather", padded_index(indices, pad=obs_dim), persistent=False)
        self.nets = GroupedMLP([len(i) for i in indices], hidden, out_sizes, output_gain=0.01)

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        """Global observations [B, D] -> branch outputs [g, B, max out]."""
        padded = torch.cat([obs, obs.new_zeros(obs.shape[0], 1)], dim=1)
        return self.nets(padded[:, self.gather].transpose(0, 1))


class CentralizedActor(Actor):
    """One MLP [512, 256, 128] ELU on the global observation. In the multi-agent env's global
    mode each agent carries an equal share of the action. Of `obs_index` only the agents'
    names are used (the network sees the whole observation), and `branch_motor_index` not at
    all."""

    HIDDEN = (512, 256, 128)

    def __init__(self, obs_index, branch_motor_index, obs_dim, num_motors, *args, **kwargs):
        super().__init__(obs_index, branch_motor_index, obs_dim, num_motors, *args, **kwargs)
        self.net = mlp(obs_dim, self.hidden, num_motors, output_gain=0.01)

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        return self.net(obs)

    def agent_means(self, obs: torch.Tensor) -> dict[str, torch.Tensor]:
        share = self(obs) / len(self.agents)
        return dict.fromkeys(self.agents, share)


class BranchActor(Actor):
    """Base of the per-branch actors: one MLP [256, 128, 64] per branch on its local
    observation, all evaluated in one grouped pass."""

    HIDDEN = (256, 128, 64)

    def __init__(self, obs_index, branch_motor_index, obs_dim, num_motors, *args, **kwargs):
        super().__init__(obs_index, branch_motor_index, obs_dim, num_motors, *args, **kwargs)
        self.branch_motor_lists = [list(branch_motor_index[a]) for a in self.agents]
        self.obs_lists = [list(obs_index[a]) for a in self.agents]
        self.branches = BranchNetworks(obs_index, obs_dim, self.hidden, self.output_sizes())

    def output_sizes(self) -> list[int]:
        """Each branch MLP's output size."""
        raise NotImplementedError


class DemosActor(BranchActor):
    """DEMOS: each branch maps its local observation to every motor; the mean is the sum.

    Attributes:
        mask: [branches, n] multiplies each branch's output; decoupling zeroes entries.
        branch_motors: [branches, n] 1 where the motor belongs to the branch.
    """

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        membership = torch.zeros(len(self.agents), self.num_motors)
        for i, motors in enumerate(self.branch_motor_lists):
            membership[i, motors] = 1.0
        self.register_buffer("branch_motors", membership)
        self.register_buffer("mask", torch.ones(len(self.agents), self.num_motors))

    def output_sizes(self) -> list[int]:
        return [self.num_motors] * len(self.agents)

    def branch_outputs(self, obs: torch.Tensor) -> torch.Tensor:
        """Masked outputs pi_i(o_i) [B, branches, n]."""
        return self.branches(obs).transpose(0, 1) * self.mask

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        return self.branch_outputs(obs).sum(dim=1)

    def agent_means(self, obs: torch.Tensor) -> dict[str, torch.Tensor]:
        outputs = self.branch_outputs(obs)
        return {agent: outputs[:, i] for i, agent in enumerate(self.agents)}


class LocalActors(BranchActor):
    """MAPPO: each branch maps its local observation to its own motors; a motor shared by
    overlapping branches gets the sum of its owners' outputs."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        # scatter target of every padded output: padding goes to an extra, dropped column
        self.register_buffer(
            "scatter", padded_index(self.branch_motor_lists, pad=self.num_motors), persistent=False
        )

    def output_sizes(self) -> list[int]:
        return [len(m) for m in self.branch_motor_lists]

    def agent_means(self, obs: torch.Tensor) -> dict[str, torch.Tensor]:
        outputs = self.branches(obs)
        return {
            agent: outputs[i, :, :size]
            for i, (agent, size) in enumerate(zip(self.agents, self.output_sizes(), strict=True))
        }

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        outputs = self.branches(obs)  # [g, B, max m]
        flat = outputs.transpose(0, 1).reshape(obs.shape[0], -1)
        mean = flat.new_zeros(obs.shape[0], self.num_motors + 1).index_add(
            1, self.scatter.reshape(-1), flat
        )
        return mean[:, : self.num_motors]
