"""DEMOS: summed mean, masks, the J_de gradient, connection strengths on known outputs."""

from __future__ import annotations

import pytest
import torch

from mademos.algos.actors import DemosActor, LocalActors
from mademos.algos.demos import (
    ConnectionMeter,
    connection_strength,
    decentralization_loss,
    motor_strength,
    relative_strength,
)

# two branches over three motors: A owns motors 0 and 1, B owns motor 2
MEMBERSHIP = torch.tensor([[1.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
OBS_INDEX = {"A": [0, 1, 2], "B": [0, 3]}
MOTORS = {"A": [0, 1], "B": [2]}


def test_decentralization_loss_is_the_off_branch_norm():
    outputs = torch.tensor([[[1.0, 2.0, 3.0], [4.0, 0.0, 5.0]]])  # [B=1, b=2, n=3]
    # branch A off-branch: motor 2 -> |3| ; branch B off-branch: motors 0, 1 -> sqrt(16 + 0) = 4
    assert float(decentralization_loss(outputs, MEMBERSHIP, p=2)) == pytest.approx(7.0, abs=1e-4)
    assert float(decentralization_loss(outputs, MEMBERSHIP, p=1)) == pytest.approx(7.0, abs=1e-4)


def test_decentralization_gradient_flows_only_into_off_branch_outputs():
    outputs = torch.tensor([[[1.0, 2.0, 3.0], [4.0, 1.0, 5.0]]], requires_grad=True)
    decentralization_loss(outputs, MEMBERSHIP).backward()
    gradient = outputs.grad[0]
    assert (gradient[MEMBERSHIP.bool()] == 0).all()
    assert (gradient[~MEMBERSHIP.bool()] != 0).all()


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


def test_connection_meter_over_steps_is_the_rollout_batch_mean():
    torch.manual_seed(0)
    steps = torch.randn(5, 7, 2, 3)  # [T, B, b, n]
    meter = ConnectionMeter(MEMBERSHIP)
    meter.add(torch.ones(2, 2), torch.ones(2, 3))  # from an earlier rollout: reset forgets it
    meter.reset()
    for outputs in steps:
        meter.add(connection_strength(outputs, MEMBERSHIP, p=2), motor_strength(outputs))
    batch = steps.reshape(-1, 2, 3)
    assert torch.allclose(meter.strength(), connection_strength(batch, MEMBERSHIP, p=2))
    assert torch.allclose(meter.motor(), motor_strength(batch))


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
