"""The batched multi-agent env as a TorchRL `EnvBase` (the `[interop]` extra): batch size [N],
one group per branch agent with its agent dimension (as TorchRL's multi-agent envs such as
VMAS and its PettingZoo wrapper lay groups out, so BenchMARL's models take it), the shared
reward per group, and the privileged `state` for centralized critics.

    env = TorchRLEnv("humanoid_terrain", num_envs=1024)
    rollout = env.rollout(100)   # rollout["left_leg", "observation"]: [1024, 100, 1, d]

Keys: (agent, "observation") [N, 1, d_i], (agent, "action") [N, 1, m_i] within the action
bounds, (agent, "reward") [N, 1, 1], "state" [N, S]; "done", "terminated", "truncated"
[N, 1]. A finished robot keeps its last observation until TorchRL resets it (`_reset` with a
mask); the batched env runs in next-step autoreset mode underneath and restarts exactly the
robots asked for.
"""

from __future__ import annotations

import multiprocessing
from typing import Any

# Importing torchrl sets the process's start method to spawn where nothing has fixed one, and
# then an unguarded script (the README's example saved as a file) hangs in SuperSuit's worker
# processes, which re-import it. Fixing the platform's own default first leaves the process
# as it would be without torchrl (which keeps a method already set).
multiprocessing.get_start_method()

import numpy as np  # noqa: E402
import torch  # noqa: E402
from tensordict import TensorDict, TensorDictBase  # noqa: E402
from torchrl.data import Bounded, Categorical, Composite, Unbounded  # noqa: E402
from torchrl.envs import EnvBase  # noqa: E402

from mademos.envs.multiagent import ActionMode, BatchedMultiAgentEnv  # noqa: E402
from mademos.envs.registry import make  # noqa: E402


class TorchRLEnv(EnvBase):
    """A registered env's robots as one batched TorchRL env.

    Args:
        name: a registered env.
        num_envs: N robots.
        action_mode: `global` (every agent over all motors, summed: demos, ppo) or `local`
            (each agent over its branch's motors: mappo).
        seed: the first reset's seed.
        overrides: env config overrides.
    """

    def __init__(
        self,
        name: str,
        num_envs: int,
        action_mode: ActionMode = "global",
        seed: int | None = None,
        **overrides: Any,
    ):
        super().__init__(batch_size=torch.Size([num_envs]), device="cpu")
        robots = make(name, num_envs=num_envs, seed=seed, autoreset_mode="NextStep", **overrides)
        self.env = BatchedMultiAgentEnv(robots, action_mode)
        self.agents = list(self.env.agents)
        self.num_envs = num_envs
        self._seed = seed
        self._make_specs()

    def _make_specs(self) -> None:
        n = self.num_envs
        observation, action, reward = {}, {}, {}
        for agent in self.agents:
            d = self.env.observation_space(agent).shape[0]
            space = self.env.action_space(agent)
            group = (n, 1)
            observation[agent] = Composite(observation=Unbounded(shape=(*group, d)), shape=group)
            bounds = [
                torch.as_tensor(np.broadcast_to(b, (*group, *space.shape)).copy())
                for b in (space.low, space.high)
            ]
            action[agent] = Composite(
                action=Bounded(*bounds, shape=(*group, *space.shape)), shape=group
            )
            reward[agent] = Composite(reward=Unbounded(shape=(*group, 1)), shape=group)
        state = Unbounded(shape=(n, self.env.env.state_dim))
        self.observation_spec = Composite(**observation, state=state, shape=(n,))
        self.action_spec = Composite(**action, shape=(n,))
        self.reward_spec = Composite(**reward, shape=(n,))
        flag = Categorical(n=2, shape=(n, 1), dtype=torch.bool)
        self.done_spec = Composite(
            done=flag, terminated=flag.clone(), truncated=flag.clone(), shape=(n,)
        )

    def _observations(self, obs: dict[str, np.ndarray]) -> dict[str, Any]:
        out: dict[str, Any] = {
            agent: TensorDict(
                {"observation": torch.as_tensor(obs[agent]).unsqueeze(1)},
                batch_size=[self.num_envs, 1],
            )
            for agent in self.agents
        }
        out["state"] = torch.as_tensor(self.env.state())
        return out

    def _reset(self, tensordict: TensorDictBase | None = None, **kwargs: Any) -> TensorDictBase:
        mask = None if tensordict is None else tensordict.get("_reset", None)
        if mask is None or bool(mask.all()):
            obs, _ = self.env.reset(seed=self._seed)
            self._seed = None  # later full resets continue the random streams
        else:
            ids = mask.reshape(-1).nonzero().reshape(-1).numpy()
            if len(ids):
                self.env.env.restart(ids)
            obs = self.env.split(self.env.env.episode.obs.copy())
        flags = torch.zeros(self.num_envs, 1, dtype=torch.bool)
        return TensorDict(
            {
                **self._observations(obs),
                "done": flags,
                "terminated": flags.clone(),
                "truncated": flags.clone(),
            },
            batch_size=self.batch_size,
        )

    def _step(self, tensordict: TensorDictBase) -> TensorDictBase:
        actions = {
            a: tensordict.get((a, "action")).squeeze(1).double().numpy() for a in self.agents
        }
        obs, rewards, terminations, truncations, _ = self.env.step(actions)
        first = self.agents[0]
        terminated = torch.as_tensor(terminations[first]).reshape(-1, 1)
        truncated = torch.as_tensor(truncations[first]).reshape(-1, 1)
        reward = torch.as_tensor(rewards[first], dtype=torch.float32).reshape(-1, 1, 1)
        out = self._observations(obs)
        for agent in self.agents:
            out[agent]["reward"] = reward.clone()
        return TensorDict(
            {
                **out,
                "done": terminated | truncated,
                "terminated": terminated,
                "truncated": truncated,
            },
            batch_size=self.batch_size,
        )

    def _set_seed(self, seed: int | None) -> None:
        self._seed = seed

    def close(self, *, raise_if_closed: bool = True) -> None:
        self.env.close()
        super().close(raise_if_closed=raise_if_closed)
