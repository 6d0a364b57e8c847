"""DEMOS: J_de, connection and motor strengths against hand computations (values where p,
the batch mean and the C_ij / C_jj orientation matter), the gradient, masks, summed means."""

from __future__ import annotations

import pytest
import torch

from mademos.algos.actors import DemosActor, LocalActors
from mademos.algos.demos import (
    ConnectionMeter,
    DemosConfig,
    connection_strength,
    decentralization_loss,
    motor_strength,
    relative_strength,
)

# two branches over three motors: A owns motors 0 and 1, B owns motor 2
MEMBERSHIP = torch.tensor([[1.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
OBS_INDEX = {"A": [0, 1, 2], "B": [0, 3]}
MOTORS = {"A": [0, 1], "B": [2]}


# three branches over four motors: A owns motors 0 and 1, B owns motor 2, C owns motor 3
MEMBERSHIP3 = torch.tensor([[1.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]])
# [B=2, b=3, n=4]; every branch has two or three nonzero off-branch outputs, so p matters, and
# the two samples differ, so the batch mean differs from the sum and from either sample
OUTPUTS3 = torch.tensor(
    [
        [[9.0, 9.0, 3.0, -4.0], [1.0, -2.0, 9.0, 2.0], [6.0, 0.0, -8.0, 9.0]],
        [[1.0, 0.0, 1.0, 2.0], [2.0, 2.0, 5.0, 1.0], [0.0, 3.0, 4.0, 1.0]],
    ]
)


@pytest.mark.parametrize(
    ("p", "expected"),
    [
        # sample 0: A off (3, -4), B off (1, -2, 2), C off (6, 0, -8)
        # sample 1: A off (1, 2), B off (2, 2, 1), C off (0, 3, 4)
        # p = 1: (7 + 5 + 14 = 26, 3 + 5 + 7 = 15) -> mean 20.5 (the sum would be 41)
        (1.0, 20.5),
        # p = 2: (5 + 3 + 10 = 18, sqrt 5 + 3 + 5) -> mean (26 + sqrt 5) / 2
        (2.0, (26.0 + 5.0**0.5) / 2),
        # p = 3: (91^(1/3) + 17^(1/3) + 728^(1/3), 9^(1/3) + 17^(1/3) + 91^(1/3)) / 2
        (3.0, (2 * 91 ** (1 / 3) + 2 * 17 ** (1 / 3) + 728 ** (1 / 3) + 9 ** (1 / 3)) / 2),
    ],
)
def test_decentralization_loss_is_the_batch_mean_of_the_summed_off_branch_p_norms(p, expected):
    loss = decentralization_loss(OUTPUTS3, MEMBERSHIP3, p=p)
    assert loss.shape == ()
    assert float(loss) == pytest.approx(expected, abs=1e-4)


def test_the_default_p_is_the_l2_norm():
    expected = (26.0 + 5.0**0.5) / 2
    loss = decentralization_loss(OUTPUTS3, MEMBERSHIP3, p=DemosConfig().p)
    assert float(loss) == pytest.approx(expected, abs=1e-4)


def reference_decentralization_loss(outputs, membership, p):
    """J_de written out as the paper's sums, one scalar at a time."""
    total = 0.0
    for sample in outputs.tolist():
        for i, branch in enumerate(sample):
            off = [abs(x) ** p for m, x in enumerate(branch) if membership[i, m] == 0]
            total += sum(off) ** (1 / p)
    return total / len(outputs)


@pytest.mark.parametrize("p", [1.0, 1.5, 2.0, 4.0])
def test_decentralization_loss_matches_the_written_out_sums_on_random_outputs(p):
    outputs = torch.randn(5, 3, 4, generator=torch.Generator().manual_seed(1), dtype=torch.float64)
    expected = reference_decentralization_loss(outputs, MEMBERSHIP3, p)
    assert float(decentralization_loss(outputs, MEMBERSHIP3, p)) == pytest.approx(expected, 1e-6)


def test_decentralization_loss_is_unchanged_by_on_branch_outputs():
    changed = OUTPUTS3.clone()
    changed[MEMBERSHIP3.bool().expand_as(changed)] = 100.0
    torch.testing.assert_close(
        decentralization_loss(changed, MEMBERSHIP3, p=2.0),
        decentralization_loss(OUTPUTS3, MEMBERSHIP3, p=2.0),
    )


def test_decentralization_gradient_flows_only_into_off_branch_outputs():
    outputs = torch.tensor([[[1.0, 2.0, 3.0], [4.0, 1.0, 5.0]]], requires_grad=True)
    decentralization_loss(outputs, MEMBERSHIP, p=2.0).backward()
    gradient = outputs.grad[0]
    assert (gradient[MEMBERSHIP.bool()] == 0).all()
    assert (gradient[~MEMBERSHIP.bool()] != 0).all()


def test_decentralization_gradient_is_finite_when_off_branch_outputs_are_zero():
    # a fully decentralized policy: the p-norm's gradient at zero must not be NaN or inf
    outputs = (MEMBERSHIP3 * 2.0).expand(3, 3, 4).clone().requires_grad_(True)
    loss = decentralization_loss(outputs, MEMBERSHIP3, p=2)
    loss.backward()
    assert float(loss.detach()) == pytest.approx(0.0, abs=1e-3)
    assert torch.isfinite(outputs.grad).all()


@pytest.mark.parametrize(
    ("p", "expected"),
    [
        # C_ij = mean over the two samples of ||outputs[:, i, motors of j]||_p
        # C_AA: p = 1: (|9| + |9|, |1| + |0|) -> 9.5; B and C own one motor, so p cannot matter
        # there: C_AB = mean(3, 1) = 2, C_AC = mean(4, 2) = 3, C_BB = mean(9, 5) = 7, ...
        (1.0, [[9.5, 2.0, 3.0], [3.5, 7.0, 1.5], [4.5, 6.0, 5.0]]),
        # p = 2: C_AA = (sqrt 162 + 1) / 2, C_BA = (sqrt 5 + sqrt 8) / 2, C_CA = (6 + 3) / 2
        (2.0, [[(162**0.5 + 1) / 2, 2.0, 3.0], [(5**0.5 + 8**0.5) / 2, 7.0, 1.5], [4.5, 6, 5]]),
        # p = 3: C_AA = (1458^(1/3) + 1) / 2, C_BA = (9^(1/3) + 16^(1/3)) / 2, C_CA = 4.5
        (
            3.0,
            [
                [(1458 ** (1 / 3) + 1) / 2, 2.0, 3.0],
                [(9 ** (1 / 3) + 16 ** (1 / 3)) / 2, 7.0, 1.5],
                [4.5, 6.0, 5.0],
            ],
        ),
    ],
)
def test_connection_strength_against_a_hand_computation(p, expected):
    strength = connection_strength(OUTPUTS3, MEMBERSHIP3, p=p)
    torch.testing.assert_close(strength, torch.tensor(expected), atol=1e-4, rtol=1e-5)


def test_relative_strength_divides_each_column_by_its_own_branch():
    strength = torch.tensor([[0.5, 0.2, 0.9], [0.1, 0.25, 0.3], [0.4, 0.05, 0.6]])
    # C_ij / C_jj: column j over the diagonal entry of column j (not of row i)
    expected = torch.tensor(
        [[1.0, 0.2 / 0.25, 0.9 / 0.6], [0.1 / 0.5, 1.0, 0.3 / 0.6], [0.4 / 0.5, 0.05 / 0.25, 1.0]]
    )
    torch.testing.assert_close(relative_strength(strength), expected)


def test_relative_strength_of_a_silent_branch_is_finite():
    # branch B never drives its own motor: C_BB = 0 must not give inf or NaN
    strength = torch.tensor([[2.0, 1e-9], [0.0, 0.0]])
    relative = relative_strength(strength)
    assert torch.isfinite(relative).all()
    torch.testing.assert_close(relative[:, 0], torch.tensor([1.0, 0.0]))
    assert float(relative[0, 1]) == pytest.approx(0.1, rel=1e-3)  # 1e-9 / EPS


def test_connection_strength_on_known_outputs():
    outputs = torch.tensor(
        [
            [[3.0, 4.0, 1.0], [0.0, 0.0, 2.0]],
            [[3.0, 4.0, 3.0], [0.0, 0.0, 2.0]],
        ]
    )  # [B=2, b=2, n=3]
    strength = connection_strength(outputs, MEMBERSHIP, p=2)
    # C_AA = mean(||(3,4)||) = 5; C_AB = mean(|1|, |3|) = 2; C_BA = 0; C_BB = 2
    assert torch.allclose(strength, torch.tensor([[5.0, 2.0], [0.0, 2.0]]), atol=1e-3)
    relative = relative_strength(strength)
    assert torch.allclose(relative, torch.tensor([[1.0, 1.0], [0.0, 1.0]]), atol=1e-3)
    expected = torch.tensor([[3.0, 4.0, 2.0], [0.0, 0.0, 2.0]])
    assert torch.allclose(motor_strength(outputs), expected)


def test_motor_strength_is_the_batch_mean_of_absolute_outputs():
    # S_im = mean over the two samples of |outputs[:, i, m]|, e.g. S_A0 = (9 + 1) / 2
    expected = torch.tensor([[5.0, 4.5, 2.0, 3.0], [1.5, 2.0, 7.0, 1.5], [3.0, 1.5, 6.0, 5.0]])
    torch.testing.assert_close(motor_strength(OUTPUTS3), expected)


def test_connection_meter_over_steps_is_the_rollout_batch_mean():
    torch.manual_seed(0)
    steps = torch.randn(5, 7, 2, 3)  # [T, B, b, n]
    meter = ConnectionMeter(MEMBERSHIP, p=2.0)
    meter.add(torch.ones(2, 2), torch.ones(2, 3))  # from an earlier rollout: reset forgets it
    meter.reset()
    for outputs in steps:
        meter.add(connection_strength(outputs, MEMBERSHIP, p=2), motor_strength(outputs))
    batch = steps.reshape(-1, 2, 3)
    assert torch.allclose(meter.strength(), connection_strength(batch, MEMBERSHIP, p=2))
    assert torch.allclose(meter.motor(), motor_strength(batch))


def test_connection_meter_of_one_step_is_that_step_and_empty_is_zero():
    meter = ConnectionMeter(MEMBERSHIP3, p=2.0)
    assert torch.equal(meter.strength(), torch.zeros(3, 3))  # nothing added: zeros, not NaN
    assert torch.equal(meter.motor(), torch.zeros(3, 4))
    strength = connection_strength(OUTPUTS3, MEMBERSHIP3, p=2.0)
    meter.add(strength, motor_strength(OUTPUTS3))
    torch.testing.assert_close(meter.strength(), strength)
    torch.testing.assert_close(meter.motor(), motor_strength(OUTPUTS3))


def test_demos_mean_is_the_sum_of_masked_branch_outputs():
    torch.manual_seed(0)
    actor = DemosActor(OBS_INDEX, MOTORS, obs_dim=4, num_motors=3, hidden=(8,))
    obs = torch.randn(5, 4)
    outputs = actor.branch_outputs(obs)
    assert outputs.shape == (5, 2, 3)
    assert torch.allclose(actor(obs), outputs.sum(dim=1))
    actor.mask[1, 0] = 0.0  # decouple B -> motor 0
    assert (actor.branch_outputs(obs)[:, 1, 0] == 0).all()
    assert torch.allclose(actor(obs)[:, 0], actor.branch_outputs(obs)[:, 0, 0])
    actor.agent_means(obs)["B"][:, 0].sum().backward()
    assert all(
        p.grad is None or (p.grad == 0).all() for p in actor.parameters()
    )  # masked: no gradient


def test_each_branch_sees_only_its_own_observation():
    torch.manual_seed(0)
    actor = DemosActor(OBS_INDEX, MOTORS, obs_dim=4, num_motors=3, hidden=(8, 8))
    obs = torch.randn(3, 4)
    changed = obs.clone()
    changed[:, 3] += 1.0  # only branch B observes entry 3
    before, after = actor.branch_outputs(obs), actor.branch_outputs(changed)
    assert torch.equal(before[:, 0], after[:, 0])
    assert not torch.allclose(before[:, 1], after[:, 1])


def test_local_actors_scatter_and_sum_shared_motors():
    torch.manual_seed(0)
    shared = {"A": [0, 1], "B": [1, 2]}  # motor 1 is on both branches
    actor = LocalActors(OBS_INDEX, shared, obs_dim=4, num_motors=3, hidden=(8,))
    obs = torch.randn(4, 4)
    means = actor.agent_means(obs)
    assert means["A"].shape == (4, 2) and means["B"].shape == (4, 2)
    expected = torch.stack(
        [means["A"][:, 0], means["A"][:, 1] + means["B"][:, 0], means["B"][:, 1]], 1
    )
    assert torch.allclose(actor(obs), expected)
