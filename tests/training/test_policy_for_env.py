"""Splitting a sampled robot action among agents: the env's combination gives it back."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from mademos.envs import BatchedMultiAgentEnv, make
from mademos.training.policy_for_env import ActionSplitter

WAIST_ROBOT = [
    ("waist", "revolute", "pelvis", "chest"),
    ("left_shoulder", "revolute", "chest", "left_upper"),
    ("right_shoulder", "revolute", "chest", "right_upper"),
]


@pytest.mark.parametrize("mode", ["global", "local"])
def test_split_actions_combine_back_to_the_robot_action(mode, write_urdf):
    env = BatchedMultiAgentEnv(
        make("terrain", num_envs=3, seed=0, urdf=write_urdf(WAIST_ROBOT), terrain=None), mode
    )
    splitter = ActionSplitter(env, torch.device("cpu"))
    generator = torch.Generator().manual_seed(0)
    agent_means = {
        a: torch.randn(3, env.action_space(a).shape[0], generator=generator) for a in env.agents
    }
    mean = splitter.combine(agent_means)
    expected = env.actions.combine({a: m.numpy() for a, m in agent_means.items()}, 3)
    np.testing.assert_allclose(mean.numpy(), expected, atol=1e-6)  # same rule as the env
    action = mean + torch.randn(3, 3, generator=generator)
    shares = {a: s.numpy() for a, s in splitter.shares(action, mean, agent_means).items()}
    np.testing.assert_allclose(env.actions.combine(shares, 3), action.numpy(), atol=1e-6)
    env.close()
