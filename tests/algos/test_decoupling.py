"""Cutting weak connections: exactly the planted weak ones go, and the subsets are the
connected components of what remains."""

from __future__ import annotations

import pytest
import torch

from mademos.algos.decoupling import (
    cut_connections,
    decouple,
    independent_subsets,
    subset_names,
)
from mademos.algos.demos import connection_strength, relative_strength

# four branches of one motor each (motor i belongs to branch i)
FOUR = torch.eye(4)


def relative_with(strong: dict[tuple[int, int], float], weak: float = 0.01) -> torch.Tensor:
    """C_ij / C_jj: 1 on the diagonal, `weak` everywhere but the `strong` entries."""
    relative = torch.full((4, 4), weak)
    relative.fill_diagonal_(1.0)
    for (i, j), value in strong.items():
        relative[i, j] = value
    return relative


def test_only_the_weak_connections_are_removed():
    relative = relative_with({(0, 1): 0.5, (1, 0): 0.05})
    result = decouple(relative, FOUR, eta=0.04)
    kept = {(i, j) for i in range(4) for j in range(4) if i != j} - set(result.removed)
    assert kept == {(0, 1), (1, 0)}
    expected = torch.eye(4)
    expected[0, 1] = expected[1, 0] = 1.0
    assert torch.equal(result.mask, expected)
    assert result.subsets == [[0, 1], [2], [3]]


def test_a_chain_stays_one_subset_and_one_direction_is_enough():
    # 0 -> 1 -> 2 and nothing back: one subset of three; 3 alone
    result = decouple(relative_with({(0, 1): 0.3, (1, 2): 0.3}), FOUR, eta=0.04)
    assert result.subsets == [[0, 1, 2], [3]]
    assert result.mask[0, 1] == 1 and result.mask[1, 0] == 0 and result.mask[2, 1] == 0


def test_eta_zero_removes_nothing_and_a_huge_eta_leaves_every_branch_alone():
    relative = relative_with({(0, 1): 0.5})
    nothing = decouple(relative, FOUR, eta=0.0)
    assert nothing.removed == [] and torch.equal(nothing.mask, torch.ones(4, 4))
    assert nothing.subsets == [[0, 1, 2, 3]]
    everything = decouple(relative, FOUR, eta=1e9)
    assert torch.equal(everything.mask, FOUR)  # each branch keeps only its own motor
    assert everything.subsets == [[0], [1], [2], [3]]


def test_a_branch_keeps_its_own_motors_that_another_branch_shares():
    # branches 0 and 1 share motor 1 (a waist); the branch rule never cuts a branch's own motor,
    # and branches acting on one motor are one subset
    membership = torch.tensor([[1.0, 1.0, 0.0], [0.0, 1.0, 1.0]])
    result = decouple(torch.tensor([[1.0, 0.0], [0.0, 1.0]]), membership, eta=0.04)
    assert torch.equal(result.mask, membership)
    assert result.subsets == [[0, 1]]


def test_the_motor_level_rule_cuts_a_weak_output_on_a_shared_motor():
    membership = torch.tensor([[1.0, 1.0, 0.0], [0.0, 1.0, 1.0]])
    motor = torch.tensor([[2.0, 0.01, 0.0], [0.0, 0.99, 3.0]])  # S_im
    relative = torch.eye(2)
    result = decouple(relative, membership, eta=0.04, motor=motor, eta_motor=0.05)
    assert result.removed_motors == [(0, 1)]  # 0.01 / 1.0 of motor 1's influence
    assert result.mask.tolist() == [[1.0, 0.0, 0.0], [0.0, 1.0, 1.0]]
    assert result.subsets == [[0], [1]]  # no motor in common any more
    kept = decouple(relative, membership, eta=0.04, motor=motor, eta_motor=0.005)
    assert kept.removed_motors == [] and kept.subsets == [[0, 1]]
    # an eta' that would leave motor 1 with no owner's output is refused
    with pytest.raises(ValueError, match="removes every owner's output on motor 1"):
        decouple(relative, membership, eta=0.04, motor=motor, eta_motor=0.995)


def test_the_motor_level_share_is_of_the_motors_own_branches_only():
    """The paper's S_j sums over the branches that own motor j: a strong output of a
    non-owner on a shared motor does not dilute the owners' shares."""
    membership = torch.tensor([[1.0, 1.0, 0.0, 0.0], [0.0, 1.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]])
    motor = torch.tensor([[1.0, 0.3, 0.0, 0.0], [0.0, 0.7, 1.0, 0.0], [0.0, 9.0, 0.0, 1.0]])
    relative = torch.ones(3, 3)  # the branch rule keeps everything
    result = decouple(relative, membership, eta=0.04, motor=motor, eta_motor=0.25)
    # shares of motor 1 among its owners 0 and 1: 0.3 and 0.7, both kept; over all three
    # branches they would be 0.03 and 0.07, and both owners would go; the non-owner's 9.0 is 30
    # times the owners' 0.3 + 0.7 and stays
    assert result.removed_motors == []
    cut = decouple(relative, membership, eta=0.04, motor=motor, eta_motor=0.35)
    assert cut.removed_motors == [(0, 1)] and cut.mask[1, 1] == 1.0 and cut.mask[2, 1] == 1.0


def test_connections_cut_by_hand():
    mask = cut_connections(FOUR, [(0, 1), (2, 3)])
    expected = torch.ones(4, 4)
    expected[0, 1] = expected[2, 3] = 0.0
    assert torch.equal(mask, expected)
    assert independent_subsets(cut_connections(FOUR, [(0, 1), (1, 0)], mask=FOUR)) == [
        [0],
        [1],
        [2],
        [3],
    ]
    # a shared motor stays with the branch that owns it
    shared = torch.tensor([[1.0, 1.0, 0.0], [0.0, 1.0, 1.0]])
    assert cut_connections(shared, [(0, 1)]).tolist() == [[1.0, 1.0, 0.0], [1.0, 1.0, 1.0]]
    with pytest.raises(ValueError, match="own motors cannot be cut"):
        cut_connections(FOUR, [(2, 2)])


def test_decoupling_builds_on_an_earlier_mask():
    earlier = torch.ones(4, 4)
    earlier[2, 3] = 0.0
    result = decouple(relative_with({}, weak=0.5), FOUR, eta=0.04, mask=earlier)
    assert result.mask[2, 3] == 0 and result.removed == []


def test_measured_strengths_of_planted_outputs_decouple_as_planted():
    # branch 0 drives motor 1 strongly, branch 2 drives motor 3 at 1% of motor 3's own drive
    outputs = torch.zeros(10, 4, 4)
    for i in range(4):
        outputs[:, i, i] = 1.0
    outputs[:, 0, 1] = 0.8
    outputs[:, 2, 3] = 0.01
    relative = relative_strength(connection_strength(outputs, FOUR, p=2.0))
    result = decouple(relative, FOUR, eta=0.04)
    assert (2, 3) in result.removed and (0, 1) not in result.removed
    assert result.subsets == [[0, 1], [2], [3]]


def test_negative_thresholds_are_refused():
    with pytest.raises(ValueError, match="thresholds must be >= 0"):
        decouple(torch.eye(4), FOUR, eta=-0.1)


def test_subsets_by_name():
    assert subset_names([[0, 1], [2]], ["left_leg", "right_leg", "arm"]) == [
        ["left_leg", "right_leg"],
        ["arm"],
    ]
    assert independent_subsets(torch.ones(2, 2)) == [[0, 1]]
    assert independent_subsets(torch.tensor([[1.0, 0.0, 0.0], [0.0, 1.0, 1.0]])) == [[0], [1]]
