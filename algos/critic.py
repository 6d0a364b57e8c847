"""The centralized critic shared by all three algorithms: privileged state -> value."""

from __future__ import annotations

from collections.abc import Sequence

import torch
from torch import nn

from mademos.algos.networks import mlp


class Critic(nn.Module):
    """MLP [512, 256, 128] ELU from the privileged state [B, S] to a value [B]."""

    def __init__(self, state_dim: int, hidden: Sequence[int] = (512, 256, 128)):
        super().__init__()
        self.net = mlp(state_dim, hidden, 1)

    def forward(self, state: torch.Tensor) -> torch.Tensor:
        return self.net(state).squeeze(-1)
