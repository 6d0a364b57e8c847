"""The compiled task kernel against its specification, the NumPy task code: observations,
every reward term, falls and resets agree step by step, with random commands, terrain, broken
motors and each `last_action` source in play."""

from __future__ import annotations

import numpy as np
import pytest

from mademos.envs import make
from mademos.envs.compiled_task import supports

CASES = {
    "terrain, noisy and stuck motors": (
        "quadruped_terrain",
        {},
        {"noise": ("FR_thigh_joint", 0.3), "stuck": ("RL_calf_joint", -1.6)},
    ),
    "own last actions, random commands": (
        "humanoid_flat",
        {"last_action": "own", "commands": {"random": True, "resample_s": 0.5}},
        {},
    ),
    "no last action, pushes, terrain": (
        "quadruped_arm_terrain",
        {"last_action": "none", "domain_rand": {"push_interval_s": 0.4}},
        {},
    ),
}


def pair(name: str, overrides: dict, broken: dict):
    """Two envs alike but for the task code: the kernel's and the NumPy specification's."""
    # short episodes: the resets at their ends are compared too
    envs = [make(name, num_envs=6, seed=1, episode_length_s=1.2, **overrides) for _ in range(2)]
    envs[1]._compiled = None
    for env in envs:
        if "noise" in broken:
            env.motor_noise(*broken["noise"])
        if "stuck" in broken:
            env.motor_stuck(*broken["stuck"])
        env.reset(seed=2)
    return envs


@pytest.mark.parametrize("case", CASES)
def test_the_kernel_computes_what_the_numpy_task_code_does(case):
    name, overrides, broken = CASES[case]
    compiled, reference = pair(name, overrides, broken)
    assert compiled._compiled is not None
    rng = np.random.default_rng(3)
    resets = 0
    for _ in range(150):
        actions = rng.normal(0.0, 1.0, compiled.action_space.shape)
        if compiled.config.last_action == "own":
            for env in (compiled, reference):
                env.report_own_actions(actions * 0.5)
        ours, theirs = compiled.step(actions), reference.step(actions)
        for a, b in zip(ours[:4], theirs[:4], strict=True):
            assert a.dtype == b.dtype
            np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-12)
        info, expected = ours[4], theirs[4]
        assert info.keys() == expected.keys()
        assert list(info["reward_terms"]) == list(expected["reward_terms"])
        for term, values in expected["reward_terms"].items():
            np.testing.assert_allclose(info["reward_terms"][term], values, rtol=1e-12, atol=1e-12)
        for key in ("forward_velocity", "target_velocity", "episode_length"):
            np.testing.assert_allclose(info[key], expected[key], rtol=1e-12, atol=1e-12)
        np.testing.assert_array_equal(info["fell"], expected["fell"])
        if "done_ids" in expected:
            resets += len(expected["done_ids"])
            np.testing.assert_array_equal(info["done_ids"], expected["done_ids"])
            np.testing.assert_allclose(info["final_state"], expected["final_state"], atol=1e-6)
    assert resets > 0  # the episodes' ends were compared too


def test_an_env_with_a_held_object_keeps_the_numpy_task_code():
    env = make("humanoid_move_box", num_envs=2, seed=0)
    assert not supports(env) and env._compiled is None
    env.reset(seed=0)
    _, reward, _, _, info = env.step(np.zeros(env.action_space.shape))
    assert np.isfinite(reward).all() and "object_held" in info
    env.close()


def test_a_nan_action_is_refused_before_anything_changes():
    env = make("quadruped_flat", num_envs=2, seed=0)
    env.reset(seed=0)
    env.step(np.full(env.action_space.shape, 0.1))
    before = env.state_dict()
    actions = np.zeros(env.action_space.shape)
    actions[1, 4] = np.inf
    with pytest.raises(ValueError, match=f"robot 1, motor '{env.robot.motors[4]}'"):
        env.step(actions)
    after = env.state_dict()
    for part in ("sim", "episode"):
        for key, value in before[part].items():
            np.testing.assert_array_equal(after[part][key], value)
    env.close()
