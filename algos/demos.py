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
    on_j = outputs[:, :, None, :] * membership[None, None, :, :]  # [B, i, j, n]
    return lp_norm(on_j, p, dim=3).mean(dim=0)


def relative_strength(strength: torch.Tensor) -> torch.Tensor:
    """C_ij / C_jj [b, b]: influence of branch i on branch j relative to j's own."""
    return strength / strength.diagonal().clamp_min(EPS)[None, :]


def motor_strength(outputs: torch.Tensor) -> torch.Tensor:
    """S [b, n]: S_im = batch mean of |pi_i(o_i)[m]| (motor-level, for overlapping branches)."""
    return outputs.abs().mean(dim=0)
