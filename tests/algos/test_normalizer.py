"""Running observation normalization: statistics over everything seen, clipping, empty batches."""

from __future__ import annotations

import pytest
import torch

from mademos.algos.normalizer import RunningNormalizer


def test_running_statistics_are_those_of_all_batches_together():
    torch.manual_seed(0)
    batches = [torch.randn(n, 3) * torch.tensor([1.0, 5.0, 0.1]) + 2.0 for n in (7, 1, 40, 13)]
    normalizer = RunningNormalizer(3)
    for batch in batches:
        normalizer.update(batch)
    everything = torch.cat(batches)
    var, mean = torch.var_mean(everything, dim=0, unbiased=False)
    torch.testing.assert_close(normalizer.mean, mean, rtol=1e-5, atol=1e-5)
    torch.testing.assert_close(normalizer.var, var, rtol=1e-5, atol=1e-5)
    assert float(normalizer.count) == len(everything)


def test_normalized_values_are_standardized_and_clipped():
    normalizer = RunningNormalizer(1, clip=2.0)
    normalizer.update(torch.tensor([[-1.0], [1.0]]))  # mean 0, variance 1
    out = normalizer(torch.tensor([[0.5], [10.0], [-10.0]]))
    torch.testing.assert_close(out, torch.tensor([[0.5], [2.0], [-2.0]]), rtol=1e-4, atol=1e-4)


def test_an_empty_batch_changes_nothing():
    normalizer = RunningNormalizer(2)
    normalizer.update(torch.ones(4, 2))
    before = {k: v.clone() for k, v in normalizer.state_dict().items()}
    normalizer.update(torch.ones(0, 2))
    for name, value in normalizer.state_dict().items():
        assert torch.equal(value, before[name])


@pytest.mark.compile
def test_compiled_update_matches_eager_count_included():
    torch.manual_seed(0)
    eager, compiled = RunningNormalizer(3), RunningNormalizer(3)
    step = torch.compile(lambda n, x: (n.update(x), n(x))[1], dynamic=False)
    for _ in range(3):
        batch = torch.randn(32, 3) * 4.0 - 1.0
        expected = (eager.update(batch), eager(batch))[1]
        torch.testing.assert_close(step(compiled, batch), expected)
    for name, value in compiled.state_dict().items():
        torch.testing.assert_close(value, eager.state_dict()[name], msg=name)
    assert float(compiled.count) == 96
