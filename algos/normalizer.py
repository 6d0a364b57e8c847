"""Running observation normalization (as in rsl_rl's EmpiricalNormalization)."""

from __future__ import annotations

import torch
from torch import nn


class RunningNormalizer(nn.Module):
    """Normalizes [B, D] inputs by a running mean and variance over everything seen in training.

    Args:
        size: D.
        clip: normalized values are clipped to [-clip, clip].
        eps: added to the variance.
    """

    def __init__(self, size: int, clip: float = 5.0, eps: float = 1e-5):
        super().__init__()
        self.clip, self.eps = clip, eps
        self.register_buffer("mean", torch.zeros(size))
        self.register_buffer("var", torch.ones(size))
        self.register_buffer("count", torch.zeros((), dtype=torch.float64))

    @torch.no_grad()
    def update(self, x: torch.Tensor) -> None:
        """Folds a batch [B, D] into the running statistics (parallel variance formula)."""
        batch = x.shape[0]
        if batch == 0:
            return
        var, mean = torch.var_mean(x, dim=0, unbiased=False)
        total = float(self.count) + batch
        ratio = batch / total
        delta = mean - self.mean
        self.mean.add_(delta, alpha=ratio)
        # in place: this runs every rollout step, where each separate op costs more than its math
        self.var.mul_(1 - ratio).add_(var, alpha=ratio).addcmul_(
            delta, delta, value=ratio * (1 - ratio)
        )
        self.count.fill_(total)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return ((x - self.mean) / torch.sqrt(self.var + self.eps)).clamp(-self.clip, self.clip)
