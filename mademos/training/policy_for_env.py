"""Building the actor-critic for an algorithm, and splitting robot actions among agents.

The trainer samples one robot action a ~ N(mu, sigma) and hands every agent its share through
the multi-agent API: agent i gets its own mean plus its share of the exploration noise,
mu_i + (a - mu)[motors_i] / owners, where `owners` counts the agents acting on each motor.
Combined by the env (summed or scattered), the shares give back exactly a.
"""

from __future__ import annotations

import torch

from mademos.algos.critic import Critic
from mademos.algos.ppo import ActorCritic
from mademos.algos.registry import algorithm
from mademos.envs.multiagent import BatchedMultiAgentEnv
from mademos.training.train_config import TrainConfig


def make_actor_critic(config: TrainConfig, env: BatchedMultiAgentEnv) -> ActorCritic:
    """The actor of `config.algo`, the shared critic and the normalizers, for this env."""
    robot = env.robot
    actor = algorithm(config.algo).make_actor(
        {a: env.observation_index[a].tolist() for a in env.agents},
        {a: robot.motor_indices(a).tolist() for a in env.agents},
        env.layout.global_dim,
        robot.num_motors,
        config.actor_hidden,
        config.ppo.init_std,
    )
    critic = Critic(env.state_dim, config.critic_hidden)
    return ActorCritic(actor, critic, env.layout.global_dim, env.state_dim)


class ActionSplitter:
    """Agent means -> robot mean, and a sampled robot action -> per-agent actions.

    Args:
        env: the multi-agent env (its action mode decides which motors each agent acts on).
        device: where the policy's tensors live.
    """

    def __init__(self, env: BatchedMultiAgentEnv, device: torch.device):
        self.agents = env.agents
        self.index = {
            a: torch.as_tensor(i, dtype=torch.long, device=device)
            for a, i in env.actions.motor_index.items()
        }
        owners = torch.zeros(env.robot.num_motors, device=device)
        for index in self.index.values():
            owners[index] += 1.0
        self.share = 1.0 / owners.clamp_min(1.0)
        self.num_motors = env.robot.num_motors

    def combine(self, agent_means: dict[str, torch.Tensor]) -> torch.Tensor:
        """Robot mean [B, n] from {agent: [B, m_i]}, exactly as the env combines actions."""
        first = next(iter(agent_means.values()))
        mean = first.new_zeros(first.shape[0], self.num_motors)
        for agent, index in self.index.items():
            mean = mean.index_add(1, index, agent_means[agent])
        return mean

    def shares(
        self, action: torch.Tensor, mean: torch.Tensor, agent_means: dict[str, torch.Tensor]
    ) -> dict[str, torch.Tensor]:
        """{agent: [B, m_i]} actions whose combination is `action` [B, n]."""
        noise = (action - mean) * self.share
        return {agent: agent_means[agent] + noise[:, index] for agent, index in self.index.items()}
