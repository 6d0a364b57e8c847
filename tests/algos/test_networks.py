"""The ELU used by every network: PyTorch's in eager mode, an exp-based fused form when compiled."""

from __future__ import annotations

import torch

from mademos.algos.networks import _CompiledELU, elu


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


def test_compiled_elu_is_the_fused_form():
    x = torch.randn(256, requires_grad=True)
    compiled = torch.compile(lambda t: elu(t).square().sum(), dynamic=False)
    compiled(x).backward()
    expected = torch.nn.functional.elu(x.detach())
    expected_grad = 2 * expected * torch.where(x.detach() > 0, 1.0, expected + 1)
    torch.testing.assert_close(x.grad, expected_grad, rtol=1e-5, atol=1e-6)
