"""A finished (or running) run loaded from its directory: `load_run` gives its config, its
envs and its deterministic policy, whole or per agent.

A loaded run's envs and its policy compose: `run.policy` takes the observations of whichever
env `run.make_env` or `run.parallel_env` gives and returns the actions that env takes.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np
import torch

from mademos import pretrained
from mademos.algos.decoupling import independent_subsets, subset_names
from mademos.algos.ppo import ActorCritic
from mademos.algos.registry import algorithm
from mademos.algos.torch_runtime import torch_threads
from mademos.config import merge
from mademos.envs.locomotion import LocomotionEnv
from mademos.envs.multiagent import BatchedMultiAgentEnv, merge_observations
from mademos.envs.pettingzoo_env import MademosParallelEnv
from mademos.errors import MademosError
from mademos.training import checkpoint as checkpoints
from mademos.training.old_records import upgrade_policy_state
from mademos.training.policy_for_env import make_actor_critic
from mademos.training.run_dir import RunDir
from mademos.training.run_env import run_env
from mademos.training.train_config import TrainConfig, from_record

View = Literal["agents", "robots"]
# one step of a few robots is too small to share between threads, and a second thread waiting
# for a busy core makes every step wait on a loaded machine
POLICY_THREADS = 1
Observations = Mapping[str, np.ndarray] | np.ndarray


@dataclass
class LoadedRun:
    """A run loaded from its directory.

    Attributes:
        config: the run's resolved TrainConfig.
        actor_critic: the networks and normalizers.
        checkpoint: the checkpoint's iteration and env steps.
        observation_index: agent -> indices of its local observation in the global one.
        decoupling: what `mademos decouple` recorded in a decoupled checkpoint, else None.
    """

    config: TrainConfig
    actor_critic: ActorCritic
    checkpoint: dict[str, int]
    observation_index: dict[str, np.ndarray]
    decoupling: dict[str, Any] | None = None

    def __repr__(self) -> str:
        """One line: what was trained where, how far, and its subsets when decoupled."""
        steps = f"{self.checkpoint['env_steps']:,} steps"
        where = f"iteration {self.checkpoint['iteration']}, {steps}"
        cut = ""
        if self.decoupling is not None:
            cut = ", decoupled into " + " ".join("{" + ", ".join(s) + "}" for s in self.subsets)
        return f"LoadedRun({self.config.algo} on {self.config.env_name}, {where}{cut})"

    @property
    def subsets(self) -> list[list[str]]:
        """The independent subsets of branches: those of the decoupling for a decoupled
        DEMOS checkpoint; all branches together for a DEMOS one that is not (every branch acts
        on every motor) and for ppo; for mappo, the branches, apart where no motor is shared."""
        actor = self.actor_critic.actor
        if not algorithm(self.config.algo).local_inputs:
            return [list(actor.agents)]
        own = torch.zeros(len(actor.agents), actor.num_motors)
        for i, motors in enumerate(actor.branch_motor_lists):
            own[i, motors] = 1.0
        outputs = getattr(actor, "mask", own)  # mappo acts on its own motors only
        return subset_names(independent_subsets(outputs), actor.agents)

    def subset_policy(self, agents: Sequence[str]) -> Callable[[Observations], np.ndarray]:
        """The deterministic policy of some DEMOS branches on their own: their local
        observations ({agent: [d_i]} or {agent: [N, d_i]}, these agents only) -> the sum of
        their outputs, a robot action [n] or [N, n] (zero where none of them acts). For an
        independent subset this is exactly its share of the whole policy's action."""
        if not algorithm(self.config.algo).measures_connections:
            raise MademosError(
                "subset policies need a demos run (branches over all motors), not "
                f"{self.config.algo}"
            )
        unknown = sorted(set(agents) - set(self.observation_index))
        if unknown or not agents:
            raise ValueError(f"agents must be some of {list(self.observation_index)}, got {agents}")
        chosen = list(agents)
        index = {a: self.observation_index[a] for a in chosen}

        def policy(obs: Observations) -> np.ndarray:
            if not isinstance(obs, Mapping) or set(obs) != set(chosen):
                raise ValueError(f"a subset policy takes the observations of {chosen} only")
            single = _single_robot(obs)
            batched = {
                a: np.asarray(obs[a], dtype=np.float32).reshape(-1, len(index[a])) for a in chosen
            }
            merged = np.zeros((len(next(iter(batched.values()))), self._obs_dim), np.float32)
            for agent, local in batched.items():
                merged[:, index[agent]] = local
            with torch.no_grad(), torch_threads(POLICY_THREADS):
                means = self.actor_critic.actor.agent_means(self._normalized(merged))
            action = sum(means[a] for a in chosen).double().numpy()
            return action[0] if single else action

        return policy

    def make_env(
        self, num_envs: int = 1, view: View = "agents", **overrides: Any
    ) -> BatchedMultiAgentEnv | LocomotionEnv:
        """The run's env with `num_envs` robots (and env config `overrides`): `agents`, the
        multi-agent env it trained on ({agent: [N, d_i]} in, {agent: [N, m_i]} out, in the
        run's action mode), or `robots`, the batched env below it ([N, D] in, [N, n] out)."""
        if view not in ("agents", "robots"):
            raise ValueError(f"view must be 'agents' or 'robots', got {view!r}")
        env = run_env(self.config, num_envs, **overrides)
        return env if view == "agents" else env.env

    def parallel_env(self, render_mode: str | None = None, **overrides: Any) -> MademosParallelEnv:
        """One robot of the run's env as a PettingZoo ParallelEnv, in the run's action mode."""
        overrides = merge({"sim": {"nthread": 1}}, overrides)  # one robot: one thread
        robot = run_env(self.config, 1, **overrides)
        return MademosParallelEnv(robot.env, robot.action_mode, render_mode)

    def policy(self, obs: Observations) -> Observations:
        """The deterministic policy (action means, DEMOS masks applied), in the form of the
        env the observations came from:

        - {agent: [N, d_i]} (`make_env(view="agents")`) -> {agent: [N, m_i]};
        - {agent: [d_i]} (`parallel_env()`, one robot) -> {agent: [m_i]};
        - [N, D] global observations (`make_env(view="robots")`) -> robot actions [N, n].
        """
        if isinstance(obs, Mapping):
            single = _single_robot(obs)
            batched = {a: np.asarray(o)[None] if single else np.asarray(o) for a, o in obs.items()}
            merged = merge_observations(
                self._checked(batched), self.observation_index, self._obs_dim
            )
            with torch.no_grad(), torch_threads(POLICY_THREADS):
                means = self.actor_critic.actor.agent_means(self._normalized(merged))
            return {a: m[0].numpy() if single else m.numpy() for a, m in _float64(means).items()}
        merged = np.asarray(obs, dtype=np.float32)
        if merged.ndim != 2 or merged.shape[1] != self._obs_dim:
            raise ValueError(
                f"policy takes a dict of agent observations or global observations of shape "
                f"[N, {self._obs_dim}], got an array of shape {merged.shape}"
            )
        with torch.no_grad(), torch_threads(POLICY_THREADS):
            return self.actor_critic.actor(self._normalized(merged)).numpy().astype(np.float64)

    @property
    def _obs_dim(self) -> int:
        return self.actor_critic.obs_normalizer.mean.shape[0]

    def _normalized(self, merged: np.ndarray) -> torch.Tensor:
        return self.actor_critic.obs_normalizer(torch.as_tensor(merged, dtype=torch.float32))

    def _checked(self, obs: Mapping[str, np.ndarray]) -> Mapping[str, np.ndarray]:
        if obs.keys() != self.observation_index.keys():
            raise ValueError(
                f"policy needs one observation per agent {list(self.observation_index)}, got "
                f"{list(obs)}"
            )
        for agent, index in self.observation_index.items():
            if obs[agent].ndim != 2 or obs[agent].shape[1] != len(index):
                raise ValueError(
                    f"agent '{agent}' observes {len(index)} values, got an observation of "
                    f"shape {obs[agent].shape}"
                )
        return obs

    def agent_policy(self) -> Callable[[str, np.ndarray], np.ndarray]:
        """The branch policies as `policy(agent, obs) -> action` for one robot (numpy in, numpy
        out), each agent seeing only its own local observation; its action lives in the agent's
        action space of the run's action mode (all motors for demos, its own for mappo)."""
        actor = self.actor_critic.actor
        if not algorithm(self.config.algo).local_inputs:
            raise MademosError(
                f"a {self.config.algo} actor needs every agent's observation; "
                "it has no per-agent policy to export (run.policy takes them all)"
            )
        normalizer = self.actor_critic.obs_normalizer
        index = {a: torch.as_tensor(i) for a, i in self.observation_index.items()}

        def policy(agent: str, obs: np.ndarray) -> np.ndarray:
            if agent not in index:
                raise ValueError(f"unknown agent '{agent}'; agents: {list(index)}")
            local = torch.as_tensor(np.asarray(obs, dtype=np.float32).reshape(1, -1))
            i = index[agent]
            if local.shape[1] != len(i):
                raise ValueError(f"agent '{agent}' observes {len(i)} values, got {local.shape[1]}")
            full = torch.zeros(1, normalizer.mean.shape[0])
            full[:, i] = local
            with torch.no_grad(), torch_threads(POLICY_THREADS):
                means = actor.agent_means(normalizer(full))  # only agent's own inputs matter
            return means[agent][0].numpy().astype(np.float64)

        return policy


def _single_robot(obs: Mapping[str, np.ndarray]) -> bool:
    """Whether a dict of agent observations is one robot's ({agent: [d_i]})."""
    return all(np.ndim(o) == 1 for o in obs.values())


def _float64(means: Mapping[str, torch.Tensor]) -> dict[str, torch.Tensor]:
    return {agent: mean.double() for agent, mean in means.items()}


def load_run(run_dir: str | Path, checkpoint: str = "last") -> LoadedRun:
    """Loads a run directory: its config, an env factory and a deterministic policy.

    Args:
        run_dir: the directory `mademos train` wrote, or `pretrained:NAME` (a shipped policy,
            `mademos.pretrained`).
        checkpoint: `last`, an iteration number, or a checkpoint file name.
    """
    files = RunDir(pretrained.run_dir(run_dir))
    files.require("load")
    path = files.checkpoint(checkpoint)
    payload = checkpoints.load(path)
    with checkpoints.reading(path):
        config = from_record(payload["config"], where=f"{path}")

    probe = run_env(config, 1)
    actor_critic = make_actor_critic(config, probe)
    observation_index = dict(probe.observation_index)
    probe.close()
    with checkpoints.reading(path):
        actor_critic.load_state_dict(upgrade_policy_state(payload["policy"]))
    actor_critic.eval()
    info = {"iteration": int(payload["iteration"]), "env_steps": int(payload["env_steps"])}
    return LoadedRun(config, actor_critic, info, observation_index, payload.get("decoupling"))
