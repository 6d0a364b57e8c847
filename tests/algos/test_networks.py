"""The networks' building blocks: the ELU (PyTorch's in eager mode, an exp-based fused form when
compiled) and the grouped branch MLPs."""

from __future__ import annotations

import pytest
import torch

from mademos.algos.networks import GroupedMLP, _CompiledELU, elu


@pytest.mark.compile
def test_compiled_form_matches_pytorch_elu_and_its_gradient():
    x = torch.linspace(-6.0, 6.0, 241, dtype=torch.float64, requires_grad=True)
    reference = torch.nn.functional.elu(x)
    (expected,) = torch.autograd.grad(reference.sum(), x)
    y = _CompiledELU.apply(x)
    (gradient,) = torch.autograd.grad(y.sum(), x)
    torch.testing.assert_close(y, reference)
    torch.testing.assert_close(gradient, expected)
    assert torch.autograd.gradcheck(_CompiledELU.apply, (x[::20].detach().requires_grad_(),))


def test_eager_elu_is_pytorchs():
    x = torch.randn(64)
    assert torch.equal(elu(x), torch.nn.functional.elu(x))


@pytest.mark.compile
def test_compiled_elu_is_the_fused_form():
    x = torch.randn(256, requires_grad=True)
    compiled = torch.compile(lambda t: elu(t).square().sum(), dynamic=False)
    compiled(x).backward()
    expected = torch.nn.functional.elu(x.detach())
    expected_grad = 2 * expected * torch.where(x.detach() > 0, 1.0, expected + 1)
    torch.testing.assert_close(x.grad, expected_grad, rtol=1e-5, atol=1e-6)


def test_grouped_mlp_is_one_mlp_per_group_with_or_without_autograd():
    torch.manual_seed(0)
    net = GroupedMLP([3, 2], hidden=(8, 4), out_sizes=[2, 1])
    x = torch.randn(2, 5, 3)
    x[1, :, 2] = 0.0  # the second group's padding
    with torch.no_grad():
        acting = net(x)  # bmm + bias
    training = net(x)  # baddbmm
    torch.testing.assert_close(acting, training)
    for g, width in enumerate((3, 2)):
        h = x[g, :, :width]
        for k, (weight, bias) in enumerate(zip(net.weights, net.biases, strict=True)):
            h = h @ weight[g, : h.shape[1]] + bias[g]
            h = torch.nn.functional.elu(h) if k < len(net.weights) - 1 else h
        torch.testing.assert_close(training[g], h)
