"""Each reward term against a hand computation on a set state."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from mademos.envs.config import RewardConfig
from mademos.envs.rewards import Rewards, StepQuantities

DT = 0.02


def quantities(**kw) -> StepQuantities:
    n, feet = 2, 2
    base = dict(
        lin_vel=np.array([[0.4, 0.1, 0.2]]),
        ang_vel=np.array([[0.3, -0.4, 0.5]]),
        gravity=np.array([[0.1, 0.2, -0.97]]),
        q=np.array([[0.5, -1.2]]),
        qd=np.array([[1.0, 2.0]]),
        torques=np.array([[3.0, -4.0]]),
        actions=np.array([[0.5, 0.5]]),
        last_actions=np.array([[0.0, 1.0]]),
        contacts=np.array([[True, False]]),
        body_contacts=np.array([2]),
        command=np.array([[0.6, 0.0, 0.0]]),
        q_ref=np.array([[0.4, -1.0]]),
        stance_ref=np.array([[True, True]]),
        phase=np.array([0.25]),
    )
    base.update(kw)
    assert base["q"].shape == (1, n) and base["contacts"].shape == (1, feet)
    return StepQuantities(**base)


def single(term: str, **config) -> float:
    rewards = Rewards(
        RewardConfig(scales={term: 1.0}, only_positive=False, **config),
        lower=np.array([-1.0, -2.0]),
        upper=np.array([1.0, 0.0]),
        dt=DT,
    )
    total, terms = rewards.compute(quantities())
    assert list(terms) == [term]
    assert total[0] == pytest.approx(terms[term][0])
    return terms[term][0] / DT


@pytest.mark.parametrize(
    ("term", "expected"),
    [
        ("tracking_lin_vel", np.exp(-((0.6 - 0.4) ** 2 + 0.1**2) / 0.25)),
        ("tracking_ang_vel", np.exp(-(0.5**2) / 0.25)),
        ("lin_vel_z", 0.04),
        ("ang_vel_xy", 0.09 + 0.16),
        ("orientation", 0.01 + 0.04),
        ("torques", 9.0 + 16.0),
        ("action_rate", 0.25 + 0.25),
        # soft limits at 90% of the range: [-0.9, 0.9] and [-1.9, -0.1]
        ("dof_pos_limits", 0.0 + 0.0),
        ("collision", 2.0),
        ("gait_pose", np.exp(-((0.1**2 + 0.2**2) / 2) / 0.05)),
        ("gait_contact", 0.5),
    ],
)
def test_term_matches_hand_computation(term, expected):
    assert single(term) == pytest.approx(expected)


def test_joint_limit_term_counts_the_excess_past_the_soft_limit():
    rewards = Rewards(
        RewardConfig(scales={"dof_pos_limits": 1.0}, only_positive=False),
        np.array([-1.0, -2.0]),
        np.array([1.0, 0.0]),
        DT,
    )
    _, terms = rewards.compute(quantities(q=np.array([[0.95, -1.95]])))
    assert terms["dof_pos_limits"][0] / DT == pytest.approx(0.05 + 0.05)


def test_continuous_joints_never_count_in_the_limit_term_and_never_warn():
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # inf - inf would raise RuntimeWarning here
        rewards = Rewards(
            RewardConfig(scales={"dof_pos_limits": 1.0}, only_positive=False),
            np.array([-1.0, -np.inf]),
            np.array([1.0, np.inf]),
            DT,
        )
        _, terms = rewards.compute(quantities(q=np.array([[0.95, 1e6]])))
    assert terms["dof_pos_limits"][0] / DT == pytest.approx(0.05)


@pytest.mark.parametrize("limits", [(-1.0, np.inf), (-np.inf, 0.0)])
def test_a_joint_with_one_finite_limit_has_no_soft_limits(limits):
    """A soft limit needs both ends (the middle and the half range): such a joint never counts,
    and never warns."""
    lower, upper = limits
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        rewards = Rewards(
            RewardConfig(scales={"dof_pos_limits": 1.0}, only_positive=False),
            np.array([-1.0, lower]),
            np.array([1.0, upper]),
            DT,
        )
        _, terms = rewards.compute(quantities(q=np.array([[0.95, -1e6]])))
        assert terms["dof_pos_limits"][0] / DT == pytest.approx(0.05)
        _, terms = rewards.compute(quantities(q=np.array([[0.0, 1e6]])))
    assert terms["dof_pos_limits"][0] == 0.0


def test_weights_scale_by_dt_and_sum():
    rewards = Rewards(
        RewardConfig(
            scales={"lin_vel_z": -2.0, "collision": -1.0, "torques": 0.0}, only_positive=False
        ),
        np.zeros(2) - 1,
        np.zeros(2) + 1,
        DT,
    )
    assert rewards.names == ["lin_vel_z", "collision"]  # zero-weight terms are not computed
    total, _ = rewards.compute(quantities())
    assert total[0] == pytest.approx(DT * (-2.0 * 0.04 - 1.0 * 2.0))


def test_only_positive_clips_the_sum():
    rewards = Rewards(
        RewardConfig(scales={"collision": -1.0}), np.zeros(2) - 1, np.zeros(2) + 1, DT
    )
    total, terms = rewards.compute(quantities())
    assert total[0] == 0.0 and terms["collision"][0] < 0


def test_unknown_term_is_refused():
    with pytest.raises(ValueError, match="unknown reward terms"):
        Rewards(RewardConfig(scales={"happiness": 1.0}), np.zeros(2), np.zeros(2), DT)


def two_robots(**kw) -> StepQuantities:
    """Two robots, three motors (the third continuous), three feet; every value differs."""
    base = dict(
        lin_vel=np.array([[1.0, -0.3, 0.1], [0.2, 0.4, -0.5]]),
        ang_vel=np.array([[0.2, 0.1, -0.7], [-0.6, 0.3, 1.2]]),
        gravity=np.array([[0.3, 0.0, -0.95], [-0.1, 0.4, -0.91]]),
        q=np.array([[0.1, 0.8, -1.0], [-0.6, -0.9, 0.3]]),
        qd=np.zeros((2, 3)),
        torques=np.array([[1.5, -2.0, 0.5], [0.0, 3.0, -1.0]]),
        actions=np.array([[0.2, -0.1, 0.4], [1.0, 0.0, -0.5]]),
        last_actions=np.array([[0.0, 0.3, 0.4], [0.5, 0.5, 0.5]]),
        contacts=np.array([[True, False, True], [False, False, True]]),
        body_contacts=np.array([0, 3]),
        command=np.array([[0.8, 0.0, -0.5], [0.0, 0.5, 0.5]]),
        q_ref=np.array([[0.0, 0.5, -1.2], [-0.5, -0.5, 0.0]]),
        stance_ref=np.array([[True, False, False], [True, True, True]]),
        phase=np.array([0.1, 0.6]),
    )
    base.update(kw)
    return StepQuantities(**base)


SCALES = {
    "tracking_lin_vel": 1.0,
    "tracking_ang_vel": 0.5,
    "lin_vel_z": -2.0,
    "ang_vel_xy": -0.05,
    "orientation": -1.5,
    "torques": -0.01,
    "action_rate": -0.1,
    "dof_pos_limits": -3.0,
    "collision": -0.5,
    "gait_pose": 0.7,
    "gait_contact": 0.3,
}
# by hand, robot by robot, with tracking_sigma 0.3 and pose_sigma 0.2 (-1 / sigma not a whole
# number) and soft_limit 0.8: the soft limits are 0.25 ± 0.6 and -0.25 ± 0.6 (middle ± 0.8 of
# the half range), none for motor 3
UNWEIGHTED = {
    "tracking_lin_vel": np.exp(-np.array([0.2**2 + 0.3**2, 0.2**2 + 0.1**2]) / 0.3),
    "tracking_ang_vel": np.exp(-np.array([0.2**2, 0.7**2]) / 0.3),
    "lin_vel_z": [0.01, 0.25],
    "ang_vel_xy": [0.04 + 0.01, 0.36 + 0.09],
    "orientation": [0.09, 0.01 + 0.16],
    "torques": [2.25 + 4.0 + 0.25, 9.0 + 1.0],
    "action_rate": [0.04 + 0.16, 0.25 + 0.25 + 1.0],
    "dof_pos_limits": [0.8 - 0.35, (0.6 - 0.35) + (0.9 - 0.85)],
    "collision": [0.0, 3.0],
    "gait_pose": np.exp(-np.array([0.01 + 0.09 + 0.04, 0.01 + 0.16 + 0.09]) / 3 / 0.2),
    "gait_contact": [2 / 3, 1 / 3],
}


def all_terms(only_positive: bool) -> Rewards:
    config = RewardConfig(
        scales=SCALES,
        only_positive=only_positive,
        tracking_sigma=0.3,
        pose_sigma=0.2,
        soft_limit=0.8,
    )
    lower, upper = np.array([-0.5, -1.0, -np.inf]), np.array([1.0, 0.5, np.inf])
    return Rewards(config, lower, upper, DT)


def test_every_term_and_the_sum_for_two_different_robots():
    total, terms = all_terms(only_positive=False).compute(two_robots())
    assert list(terms) == list(SCALES)
    for name, value in UNWEIGHTED.items():
        np.testing.assert_allclose(terms[name], DT * SCALES[name] * np.asarray(value), err_msg=name)
    expected = sum(DT * SCALES[name] * np.asarray(value) for name, value in UNWEIGHTED.items())
    np.testing.assert_allclose(total, expected)
    assert expected[0] > 0 > expected[1]
    clipped, _ = all_terms(only_positive=True).compute(two_robots())
    np.testing.assert_allclose(clipped, [expected[0], 0.0])  # only the negative sum is clipped


def test_a_robot_without_feet_gets_no_contact_reward():
    rewards = Rewards(
        RewardConfig(scales={"gait_contact": 1.0}, only_positive=False),
        np.full(3, -1.0),
        np.full(3, 1.0),
        DT,
    )
    no_feet = np.zeros((2, 0), dtype=bool)
    total, terms = rewards.compute(two_robots(contacts=no_feet, stance_ref=no_feet))
    np.testing.assert_array_equal(terms["gait_contact"], [0.0, 0.0])
    np.testing.assert_array_equal(total, [0.0, 0.0])
