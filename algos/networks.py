"""MLP building block shared by every actor and the critic."""

from __future__ import annotations

import itertools
from collections.abc import Sequence

import torch
from torch import nn


class _CompiledELU(torch.autograd.Function):
    """ELU written for the compiler: exp instead of expm1, and the backward from the output
    (dELU/dx = y + 1 where x <= 0), so the backward needs no exp and no saved input."""

    @staticmethod
    def forward(ctx, x: torch.Tensor) -> torch.Tensor:
        y = torch.where(x > 0, x, torch.exp(x) - 1)
        ctx.save_for_backward(y)
        return y

    @staticmethod
    def backward(ctx, grad: torch.Tensor) -> torch.Tensor:
        (y,) = ctx.saved_tensors
        return torch.where(y > 0, grad, grad * (y + 1))


def elu(x: torch.Tensor) -> torch.Tensor:
    """ELU (alpha 1). Eager mode uses PyTorch's kernel; under torch.compile the fused form
    above, which made compiled updates faster on CPU (docs/BENCHMARKS.md has the figures). In eager
    mode that form is slower: each of its ops is a separate pass over memory."""
    if torch.compiler.is_compiling():
        return _CompiledELU.apply(x)
    return nn.functional.elu(x)


class ELU(nn.Module):
    """`elu` as a layer."""

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return elu(x)


def mlp(
    inputs: int, hidden: Sequence[int], outputs: int, output_gain: float = 1.0
) -> nn.Sequential:
    """ELU MLP inputs -> hidden... -> outputs; orthogonal init, small last layer."""
    sizes = [inputs, *hidden]
    layers: list[nn.Module] = []
    for a, b in itertools.pairwise(sizes):
        linear = nn.Linear(a, b)
        nn.init.orthogonal_(linear.weight, gain=2**0.5)
        nn.init.zeros_(linear.bias)
        layers += [linear, ELU()]
    last = nn.Linear(sizes[-1], outputs)
    nn.init.orthogonal_(last.weight, gain=output_gain)
    nn.init.zeros_(last.bias)
    layers.append(last)
    return nn.Sequential(*layers)


class GroupedMLP(nn.Module):
    """`g` independent ELU MLPs (one per branch) evaluated together with batched matmuls.

    Branches may have different input and output sizes: inputs are zero-padded to the largest
    (a zero input never moves its weights) and outputs beyond a branch's size are ignored.

    Args:
        in_sizes: [g] input sizes.
        hidden: hidden layer sizes, shared by all branches.
        out_sizes: [g] output sizes.
    """

    def __init__(
        self,
        in_sizes: Sequence[int],
        hidden: Sequence[int],
        out_sizes: Sequence[int],
        output_gain: float = 1.0,
    ):
        super().__init__()
        self.in_sizes, self.out_sizes = list(in_sizes), list(out_sizes)
        sizes = [max(in_sizes), *hidden, max(out_sizes)]
        groups = len(in_sizes)
        self.weights = nn.ParameterList()
        self.biases = nn.ParameterList()
        for k, (a, b) in enumerate(itertools.pairwise(sizes)):
            last = k == len(sizes) - 2
            weight = torch.zeros(groups, a, b)
            for g in range(groups):
                rows = in_sizes[g] if k == 0 else a
                cols = out_sizes[g] if last else b
                block = torch.empty(cols, rows)  # nn.Linear's (out, in) layout, as in `mlp`
                nn.init.orthogonal_(block, gain=output_gain if last else 2**0.5)
                weight[g, :rows, :cols] = block.T
            self.weights.append(nn.Parameter(weight))
            self.biases.append(nn.Parameter(torch.zeros(groups, 1, b)))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        """[g, B, max in] -> [g, B, max out]."""
        last = len(self.weights) - 1
        for k, (weight, bias) in enumerate(zip(self.weights, self.biases, strict=True)):
            if torch.is_grad_enabled():
                # inductor's backward of bmm + bias sums the bias gradient slowly; baddbmm's
                # is fast, though its forward first copies the broadcast bias into the output
                x = torch.baddbmm(bias, x, weight)
            else:
                # acting: compiled, the bias add fuses into the activation (docs/BENCHMARKS.md)
                x = torch.bmm(x, weight) + bias
            if k < last:
                x = elu(x)
        return x
