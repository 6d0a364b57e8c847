"""DEMOS: the decentralization objective and connection strengths (paper, Methods).

Shapes: B samples, b branches, n motors. `outputs` are the branch policies' outputs
pi_i(o_i) [B, b, n]; `membership` is [b, n] with 1 where motor m belongs to branch i.
"""

from __future__ import annotations

import torch

EPS = 1e-8  # keeps the gradient of the p-norm finite at zero


def lp_norm(x: torch.Tensor, p: float, dim: int) -> torch.Tensor:
    """(sum |x|^p)^(1/p) over `dim`, smooth at zero."""
    return (x.abs().pow(p).sum(dim=dim) + EPS).pow(1.0 / p)


def decentralization_loss(
    outputs: torch.Tensor, membership: torch.Tensor, p: float = 2.0
) -> torch.Tensor:
    """J_de: for each branch the L-p norm of its outputs on motors outside the branch, summed
    over branches and averaged over the batch. Scalar; its gradient reaches only off-branch
    outputs (on-branch outputs are multiplied by zero)."""
    off_branch = outputs * (1.0 - membership)
    return lp_norm(off_branch, p, dim=2).sum(dim=1).mean()


def connection_strength(
    outputs: torch.Tensor, membership: torch.Tensor, p: float = 2.0
) -> torch.Tensor:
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


class ConnectionMeter:
    """C [b, b] and S [b, n] over a whole rollout, accumulated step by step from the outputs
    that chose the actions, so measuring them costs no extra pass through the networks.

    Every step adds the same number of robots, so the mean of the per-step batch means is the
    batch mean over the rollout.

    Args:
        membership: [b, n] 1 where motor m belongs to branch i.
    """

    def __init__(self, membership: torch.Tensor):
        self.membership = membership
        self.reset()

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
