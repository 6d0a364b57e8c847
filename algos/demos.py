"""DEMOS: the decentralization objective and connection strengths (paper, Methods).

What DEMOS adds to PPO is here (its settings, `DemosConfig`, and its loss term) and in
`actors.DemosActor`; its entry in `registry.py` joins them to the trainer.

Shapes: B samples, b branches, n motors. `outputs` are the branch policies' outputs
pi_i(o_i) [B, b, n]; `membership` is [b, n] with 1 where motor m belongs to branch i.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import partial
from typing import TYPE_CHECKING

import torch

from mademos.algos.ppo import ExtraLoss

if TYPE_CHECKING:
    from mademos.algos.actors import DemosActor

EPS = 1e-8  # keeps the gradient of the p-norm finite at zero


@dataclass
class DemosConfig:
    """DEMOS's settings: `demos.*` in a demos run's config, refused in any other.

    Attributes:
        weight: lambda, the weight of J_de in J = J_RL + lambda J_de (paper: 0.01); 0 trains
            the branch policies with PPO alone.
        p: the p of J_de's L-p norm and of the connection strengths C_ij. The paper says
            "L-P norm" and gives no p; 2 is our choice.
        threshold: eta: a connection i -> j is weak when C_ij / C_jj < eta (paper: 0.04).
            `mademos decouple` cuts them, and the connection-strength plot draws the line.
        decouple_at: at this many env steps, cut the weak connections over that iteration's
            rollout and train on with the mask fixed (our variant; the paper's Algorithm 1
            removes after training, as `mademos decouple` does); 0: never.
    """

    weight: float = 0.01
    p: float = 2.0
    threshold: float = 0.04
    decouple_at: int = 0

    def __post_init__(self):
        if self.weight < 0 or self.p < 1:
            raise ValueError(f"demos.weight must be >= 0 and demos.p >= 1, got {self}")
        if self.threshold < 0:
            raise ValueError(f"demos.threshold must be >= 0, got {self.threshold}")
        if self.decouple_at < 0:
            raise ValueError(f"demos.decouple_at must be >= 0 env steps, got {self.decouple_at}")

    def extra_loss(self) -> ExtraLoss:
        """lambda J_de, PPO's extra term."""
        return ExtraLoss("decentralization", self.weight, partial(decentralization_term, p=self.p))


def lp_norm(x: torch.Tensor, p: float, dim: int) -> torch.Tensor:
    """(sum |x|^p)^(1/p) over `dim`, smooth at zero."""
    return (x.abs().pow(p).sum(dim=dim) + EPS).pow(1.0 / p)


def decentralization_loss(
    outputs: torch.Tensor, membership: torch.Tensor, p: float
) -> torch.Tensor:
    """J_de: for each branch the L-p norm of its outputs on motors outside the branch, summed
    over branches and averaged over the batch. Scalar; its gradient reaches only off-branch
    outputs (on-branch outputs are multiplied by zero)."""
    off_branch = outputs * (1.0 - membership)
    return lp_norm(off_branch, p, dim=2).sum(dim=1).mean()


def decentralization_term(
    actor: DemosActor, obs: torch.Tensor, p: float
) -> tuple[torch.Tensor, torch.Tensor]:
    """DEMOS's extra PPO term: the action mean [B, n] and J_de (scalar, L-`p` norms) from one
    pass of the branch policies over normalized observations [B, D]."""
    outputs = actor.branch_outputs(obs).float()
    return outputs.sum(dim=1), decentralization_loss(outputs, actor.branch_motors, p)


def connection_strength(outputs: torch.Tensor, membership: torch.Tensor, p: float) -> torch.Tensor:
    """C [b, b]: C_ij = batch mean of the L-p norm of branch i's outputs on branch j's motors."""
    # membership is 0/1, so summing |x|^p over j's motors is a product with its transpose
    on_j = outputs.abs().pow(p) @ membership.T  # [B, i, j]
    return (on_j + EPS).pow(1.0 / p).mean(dim=0)


def relative_strength(strength: torch.Tensor) -> torch.Tensor:
    """C_ij / C_jj [b, b]: influence of branch i on branch j relative to j's own."""
    return strength / strength.diagonal().clamp_min(EPS)[None, :]


def motor_strength(outputs: torch.Tensor) -> torch.Tensor:
    """S [b, n]: S_im = batch mean of |pi_i(o_i)[m]| (motor-level, for overlapping branches)."""
    return outputs.abs().mean(dim=0)


def connection_column(source: str, target: str) -> str:
    """The metrics column of C_ij / C_jj for branches i = `source`, j = `target`."""
    return f"connection/{source}->{target}"


class ConnectionMeter:
    """C [b, b] and S [b, n] over a whole rollout, accumulated step by step from the outputs
    that chose the actions, so measuring them costs no extra pass through the networks.

    Every step adds the same number of robots, so the mean of the per-step batch means is the
    batch mean over the rollout.

    Args:
        membership: [b, n] 1 where motor m belongs to branch i.
        p: the p of the L-p norms.
    """

    def __init__(self, membership: torch.Tensor, p: float):
        self.membership, self.p = membership, p
        self.reset()

    def measure(self, outputs: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """One step's (C [b, b], S [b, n]) from its outputs [B, b, n], for `add`; a pure
        function of its input, so that it can run inside a compiled policy step."""
        return connection_strength(outputs, self.membership, self.p), motor_strength(outputs)

    def reset(self) -> None:
        branches = self.membership.shape[0]
        self.strength_sum = self.membership.new_zeros(branches, branches)
        self.motor_sum = torch.zeros_like(self.membership)
        self.count = 0

    def add(self, strength: torch.Tensor, motor: torch.Tensor) -> None:
        """Adds one step's `connection_strength` [b, b] and `motor_strength` [b, n]."""
        self.strength_sum += strength
        self.motor_sum += motor
        self.count += 1

    def strength(self) -> torch.Tensor:
        """C [b, b] over everything added since the last reset."""
        return self.strength_sum / max(self.count, 1)

    def motor(self) -> torch.Tensor:
        """S [b, n] over everything added since the last reset."""
        return self.motor_sum / max(self.count, 1)

    def row(self, agents: Sequence[str], motors: Sequence[str]) -> dict[str, float]:
        """The metrics of everything added since the last reset: C_ij (`strength/i->j`),
        C_ij / C_jj (`connection/i->j`, i != j) and, for motors on several branches, S_im
        (`motor_strength/i->m`). `agents` name the b branches and `motors` the n motors."""
        strength = self.strength()
        relative = relative_strength(strength).cpu().numpy()
        motor = self.motor().cpu().numpy()
        strength = strength.cpu().numpy()
        shared = (self.membership.sum(dim=0) > 1).nonzero().flatten().tolist()
        row = {
            f"strength/{a}->{b}": float(strength[i, j])
            for i, a in enumerate(agents)
            for j, b in enumerate(agents)
        }
        row.update(
            {
                connection_column(a, b): float(relative[i, j])
                for i, a in enumerate(agents)
                for j, b in enumerate(agents)
                if i != j
            }
        )
        row.update(
            {
                f"motor_strength/{a}->{motors[m]}": float(motor[i, m])
                for i, a in enumerate(agents)
                for m in shared
            }
        )
        return row
