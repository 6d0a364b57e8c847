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

    Attributes:
        frozen: [D] bool, entries whose statistics stay as they are (the inputs of frozen
            branch policies); not saved, the trainer sets it.
    """

    def __init__(self, size: int, clip: float = 5.0, eps: float = 1e-5):
        super().__init__()
        self.clip, self.eps = clip, eps
        self.register_buffer("mean", torch.zeros(size))
        self.register_buffer("var", torch.ones(size))
        # [1], not 0-dim: torch.compile drops in-place updates of 0-dim CPU buffers
        self.register_buffer("count", torch.zeros(1, dtype=torch.float64))
        self.register_buffer("frozen", torch.zeros(size, dtype=torch.bool), persistent=False)

    @torch.no_grad()
    def update(self, x: torch.Tensor) -> None:
        """Folds a batch [B, D] into the running statistics (parallel variance formula).
        Tensor ops only, so it compiles into the rollout step without graph breaks."""
        batch = x.shape[0]
        if batch == 0:
            return
        var, mean = torch.var_mean(x, dim=0, unbiased=False)
        total = self.count + batch
        ratio = (batch / total).to(x.dtype)
        delta = mean - self.mean
        new_mean = self.mean.clone().addcmul_(delta, ratio)
        new_var = self.var.clone().mul_(1 - ratio).addcmul_(var, ratio)
        new_var.addcmul_(delta, delta * ratio * (1 - ratio))
        self.mean.copy_(torch.where(self.frozen, self.mean, new_mean))
        self.var.copy_(torch.where(self.frozen, self.var, new_var))
        self.count.copy_(total)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return ((x - self.mean) / torch.sqrt(self.var + self.eps)).clamp(-self.clip, self.clip)
