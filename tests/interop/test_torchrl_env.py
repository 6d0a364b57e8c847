"""The batched multi-agent env as a TorchRL EnvBase ([interop] extra): specs that TorchRL checks,
rollouts through episode ends, and partial resets of exactly the finished robots."""

from __future__ import annotations

import pytest
import torch

pytest.importorskip("torchrl")

from torchrl.envs.utils import check_env_specs

from mademos.interop.torchrl_env import TorchRLEnv

BRANCHES = ["left_arm", "right_arm", "left_leg", "right_leg"]


@pytest.mark.filterwarnings("ignore::UserWarning")
@pytest.mark.parametrize(("mode", "leg_action"), [("global", 16), ("local", 5)])
def test_specs_pass_torchrls_check_and_a_rollout_runs_through_episode_ends(mode, leg_action):
    env = TorchRLEnv("humanoid_flat", num_envs=4, action_mode=mode, seed=0, episode_length_s=0.2)
    check_env_specs(env)
    rollout = env.rollout(25, break_when_any_done=False)  # two 10-step episodes per robot
    assert rollout.batch_size == (4, 25)
    assert rollout["left_leg", "observation"].shape == (4, 25, 1, 20)
    assert rollout["left_leg", "action"].shape == (4, 25, 1, leg_action)
    assert rollout["state"].shape == (4, 25, env.env.env.state_dim)
    assert int(rollout["next", "done"].sum()) == 8
    rewards = [rollout["next", agent, "reward"] for agent in BRANCHES]
    assert all(torch.equal(rewards[0], r) for r in rewards)  # shared
    env.close()


def test_a_partial_reset_restarts_exactly_the_robots_asked_for():
    env = TorchRLEnv("quadruped_flat", num_envs=3, seed=0)
    start = env.reset()
    env.rollout(4, break_when_any_done=False, auto_reset=False, tensordict=start)
    before = env.env.env.episode.episode_step.copy()
    mask = torch.tensor([[False], [True], [False]])
    env.reset(env.full_done_spec.zero().set("_reset", mask))
    after = env.env.env.episode.episode_step
    assert after.tolist() == [before[0], 0, before[2]]
    env.close()
