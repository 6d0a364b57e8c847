"""Collecting a rollout: the current policy acts in the multi-agent env and fills the rollout
storage, tracking each robot's episodes and, for DEMOS, the connection strengths on the way.

Shapes: N robots, D global observation, S privileged state, n motors, b branches.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
import torch

from mademos.algos.demos import ConnectionMeter
from mademos.algos.ppo import ActorCritic, PPOConfig
from mademos.algos.storage import RolloutStorage
from mademos.algos.torch_runtime import Compiled, network_precision, torch_threads
from mademos.envs.multiagent import BatchedMultiAgentEnv
from mademos.training.policy_for_env import ActionSplitter


class EpisodeTracker:
    """Per-robot returns and lengths; statistics of the episodes that ended this iteration.

    An episode ends in one of three ways, counted apart: a fall (terminated), a timeout
    (truncated by the time limit) or a diverged simulation (the robot was reset).
    """

    def __init__(self, num_envs: int):
        self.returns = np.zeros(num_envs)
        self.lengths = np.zeros(num_envs, dtype=np.int64)
        self.clear()

    def clear(self) -> None:
        self.finished_returns: list[float] = []
        self.finished_lengths: list[int] = []
        self.fell = 0
        self.timed_out = 0
        self.diverged = 0

    def step(
        self,
        reward: np.ndarray,
        terminated: np.ndarray,
        truncated: np.ndarray,
        diverged: np.ndarray,
    ) -> None:
        """Adds one step of rewards [N] and the episode ends [N] (bool)."""
        self.returns += reward
        self.lengths += 1
        done = np.flatnonzero(terminated | truncated)
        if len(done):
            self.finished_returns += self.returns[done].tolist()
            self.finished_lengths += self.lengths[done].tolist()
            fell, broke = terminated[done], diverged[done]
            self.fell += int(fell.sum())
            self.diverged += int(broke.sum())
            self.timed_out += int((truncated[done] & ~fell & ~broke).sum())
            self.returns[done] = 0.0
            self.lengths[done] = 0

    def summary(self) -> dict[str, float]:
        count = len(self.finished_returns)
        nan = float("nan")
        return {
            "episodes": float(count),
            "episode_return": float(np.mean(self.finished_returns)) if count else nan,
            "episode_length": float(np.mean(self.finished_lengths)) if count else nan,
            "fall_rate": self.fell / count if count else nan,
            "timeout_rate": self.timed_out / count if count else nan,
            "diverged_rate": self.diverged / count if count else nan,
        }


def gaussian_log_prob(noise: torch.Tensor, log_std: torch.Tensor) -> torch.Tensor:
    """log N(mean + std * noise; mean, std) summed over motors: noise [N, n], log_std [n] -> [N].
    From the noise itself, so no (action - mean) / std round trip."""
    return -(0.5 * noise.square() + log_std).sum(dim=-1) - 0.5 * math.log(2 * math.pi) * len(
        log_std
    )


class PolicyStep(NamedTuple):
    """What the policy does in one rollout step.

    Attributes:
        obs: [N, D] normalized observations.
        states: [N, S] normalized privileged states.
        actions, means, stds: [N, n] the sampled robot action and its distribution.
        log_probs: [N].
        agent_actions: {agent: [N, m_i]} float64, the shares the env combines into `actions`.
        connections: DEMOS's C [b, b] and S [b, n] of this step, or None when the algorithm
            measures no connections.
    """

    obs: torch.Tensor
    states: torch.Tensor
    actions: torch.Tensor
    means: torch.Tensor
    stds: torch.Tensor
    log_probs: torch.Tensor
    agent_actions: dict[str, torch.Tensor]
    connections: tuple[torch.Tensor, torch.Tensor] | None


class RolloutCollector:
    """Acts with `policy` in `env` and fills `storage`, one iteration at a time.

    Each step's whole policy pass (normalizer update, actor, sampling, the agents' shares,
    DEMOS's strengths) is one function, compiled when `compiled` is true: separately, its small
    ops cost more in dispatch than in arithmetic.

    Args:
        env: the multi-agent env.
        actor_critic: the actor-critic, on `device`.
        storage: the rollout storage it fills.
        config: PPO hyperparameters (steps per env, gamma, lambda, the DEMOS p).
        device: where the networks run.
        bfloat16: matrix products in bfloat16.
        compiled: compile the step and the critic's pass over the rollout.
        threads: torch CPU threads while collecting (0: leave as it is).
        connection_meter: measures DEMOS's connection strengths on the way (the algorithm's
            registry entry makes it), or None.

    Attributes:
        obs: [N, D] the current global observations.
        episodes: the robots' episode statistics.
    """

    def __init__(
        self,
        env: BatchedMultiAgentEnv,
        actor_critic: ActorCritic,
        storage: RolloutStorage,
        config: PPOConfig,
        device: torch.device,
        bfloat16: bool,
        compiled: bool,
        threads: int = 1,
        connection_meter: ConnectionMeter | None = None,
    ):
        self.env, self.actor_critic, self.storage, self.config = env, actor_critic, storage, config
        self.device, self.bfloat16, self.threads = device, bfloat16, threads
        self.splitter = ActionSplitter(env, device)
        self.episodes = EpisodeTracker(env.num_envs)
        self.connection_meter = connection_meter
        self.act = Compiled(self._act, compiled)
        # compiled for the one pass over a whole rollout's states; other batches vary in size
        self.rollout_values = Compiled(self.values, compiled)
        self.obs: np.ndarray = np.empty(0)

    def reset(self, seed: int) -> None:
        observations, _ = self.env.reset(seed=seed)
        self.obs = self.env.merge(observations)

    def state_dict(self) -> dict[str, np.ndarray]:
        """What a resumed run needs to continue collecting exactly: the current observations
        [N, D] and every robot's running episode return and length [N]."""
        return {
            "obs": self.obs,
            "episode_returns": self.episodes.returns,
            "episode_lengths": self.episodes.lengths,
        }

    def load_state_dict(self, state: dict[str, np.ndarray]) -> None:
        """Restores `state_dict()`'s arrays (same robots)."""
        self.obs = np.array(state["obs"])
        self.episodes.returns[:] = state["episode_returns"]
        self.episodes.lengths[:] = state["episode_lengths"]

    def collect(self) -> dict[str, float]:
        """Fills the rollout storage; returns per-step means of the reward and its terms."""
        steps = self.config.steps_per_env
        sums: dict[str, float] = {}
        self.episodes.clear()
        if self.connection_meter is not None:
            self.connection_meter.reset()
        with torch_threads(self.threads):
            for _ in range(steps):
                self._rollout_step(sums)
        # the critic does not change during a rollout: one pass over all its states
        states = self.storage.states
        values = self.rollout_values(states.reshape(-1, states.shape[-1]))
        self.storage.values.copy_(values.reshape(states.shape[:2]))
        last_values = self._values_of_raw_states(self.env.state())
        self.storage.finish(last_values, self.config.gamma, self.config.lam)
        return {name: total / steps for name, total in sums.items()}

    def _act(self, obs: torch.Tensor, state: torch.Tensor, noise: torch.Tensor) -> PolicyStep:
        """The policy's step from raw observations [N, D], states [N, S] and standard normal
        noise [N, n]; folds the batch into the normalizers first."""
        actor_critic = self.actor_critic
        with torch.no_grad():
            actor_critic.update_normalizers(obs, state)
            obs_n, state_n = actor_critic.normalize(obs, state)
            with network_precision(self.device, self.bfloat16):
                agent_means = {
                    a: m.float() for a, m in actor_critic.actor.agent_means(obs_n).items()
                }
            mean = self.splitter.combine(agent_means)
            log_std = actor_critic.actor.log_std
            std = log_std.exp().expand_as(mean)
            action = mean + std * noise
            shares = self.splitter.shares(action, mean, agent_means)
            connections = None
            if self.connection_meter is not None:
                outputs = torch.stack(list(agent_means.values()), dim=1)
                connections = self.connection_meter.measure(outputs)
            return PolicyStep(
                obs_n,
                state_n,
                action,
                mean,
                std,
                gaussian_log_prob(noise, log_std),
                {a: share.double() for a, share in shares.items()},
                connections,
            )

    def _rollout_step(self, sums: dict[str, float]) -> None:
        """Acts with the current policy for one control step of every robot and stores it."""
        env = self.env
        obs = torch.as_tensor(self.obs, dtype=torch.float32, device=self.device)
        state = torch.as_tensor(env.state(), dtype=torch.float32, device=self.device)
        # drawn on the CPU whatever the device: the checkpoint keeps the CPU generator's state,
        # so a resumed run continues the same noise, and a GPU run samples what a CPU run would
        noise = torch.randn(obs.shape[0], env.robot.num_motors).to(self.device)
        step = self.act(obs, state, noise)
        if step.connections is not None:
            self.connection_meter.add(*step.connections)
        observations, rewards, terminations, truncations, infos = env.step(
            {agent: share.cpu().numpy() for agent, share in step.agent_actions.items()}
        )
        agent = env.agents[0]
        reward, info = rewards[agent], infos[agent]
        terminated, truncated = terminations[agent], truncations[agent]
        diverged = info["diverged"]
        self.episodes.step(reward, terminated, truncated, diverged)
        bootstrapped = reward + self._timeout_values(info, terminated, truncated & ~diverged)
        self.storage.add(
            obs=step.obs,
            states=step.states,
            actions=step.actions,
            means=step.means,
            stds=step.stds,
            log_probs=step.log_probs,
            rewards=torch.as_tensor(bootstrapped, dtype=torch.float32, device=self.device),
            dones=torch.as_tensor(terminated | truncated, dtype=torch.float32, device=self.device),
        )
        self.obs = env.merge(observations)
        self._accumulate(sums, reward, info)

    def values(self, states: torch.Tensor) -> torch.Tensor:
        """V(s) [B] (float32) from normalized privileged states [B, S]."""
        with torch.no_grad(), network_precision(self.device, self.bfloat16):
            return self.actor_critic.critic(states).float()

    def _values_of_raw_states(self, states: np.ndarray) -> torch.Tensor:
        """V(s) [B] from privileged states [B, S] as the env gives them (not yet normalized)."""
        return self.values(
            self.actor_critic.state_normalizer(torch.as_tensor(states, device=self.device))
        )

    def _timeout_values(
        self, info: dict, terminated: np.ndarray, timed_out: np.ndarray
    ) -> np.ndarray:
        """gamma * V(final state) for robots whose episode was cut by the time limit: the
        return continues past a timeout, so it is bootstrapped rather than ended. A diverged
        robot is not among `timed_out`: its final state is the one after its reset."""
        extra = np.zeros(len(terminated))
        if "done_ids" not in info:
            return extra
        ids = info["done_ids"]
        cut = timed_out[ids] & ~terminated[ids]
        if cut.any():
            values = self._values_of_raw_states(info["final_state"][cut]).cpu().numpy()
            extra[ids[cut]] = self.config.gamma * values
        return extra

    @staticmethod
    def _accumulate(sums: dict[str, float], reward: np.ndarray, info: dict) -> None:
        values = {
            "reward": reward.mean(),
            "forward_velocity": info["forward_velocity"].mean(),
            "target_velocity": info["target_velocity"].mean(),
            "diverged": float(np.count_nonzero(info["diverged"])),
            **{f"reward/{k}": v.mean() for k, v in info["reward_terms"].items()},
        }
        if "terrain_level" in info:
            values["terrain_level"] = info["terrain_level"].mean()
        for name, value in values.items():
            sums[name] = sums.get(name, 0.0) + float(value)

    def connections(self) -> dict[str, float]:
        """DEMOS's connection metrics over the last rollout and the policy that collected it
        (`ConnectionMeter.row`); empty when the algorithm measures none."""
        if self.connection_meter is None:
            return {}
        return self.connection_meter.row(self.actor_critic.actor.agents, self.env.robot.motors)
