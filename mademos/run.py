"""Using a finished (or running) run: `load_run`, evaluation, and per-agent policy export.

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

from mademos.algos.acceleration import torch_threads
from mademos.algos.decoupling import independent_subsets, subset_names
from mademos.algos.ppo import ActorCritic
from mademos.algos.registry import algorithm
from mademos.config import merge
from mademos.defaults import EVAL_ROBOTS, EVAL_SEED
from mademos.envs.locomotion import LocomotionEnv
from mademos.envs.multiagent import BatchedMultiAgentEnv, merge_observations
from mademos.envs.pettingzoo_env import MademosParallelEnv
from mademos.errors import MademosError
from mademos.training import checkpoint as checkpoints
from mademos.training.old_records import upgrade_policy_state
from mademos.training.policies import make_actor_critic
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
        run_dir: the directory `mademos train` wrote.
        checkpoint: `last`, an iteration number, or a checkpoint file name.
    """
    files = RunDir(run_dir)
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


def evaluate(
    run: LoadedRun,
    num_envs: int = EVAL_ROBOTS,
    seconds: float | None = None,
    seed: int = EVAL_SEED,
    terrain_level: int | None = None,
    episodes: int = 1,
    make_policy: Callable[[BatchedMultiAgentEnv], Callable[[Observations], Observations]]
    | None = None,
    by_term: bool = False,
    steps: int | None = None,
    per_robot: bool = False,
    **env_overrides: Any,
) -> dict[str, Any]:
    """Runs the deterministic policy for `episodes` episodes (or `seconds` each) of
    `num_envs` robots, started on the curriculum's starting rows or, with `terrain_level`,
    all on that row; episode k resets with seed `seed + k`. `env_overrides` change the env
    (e.g. `malfunctions=[{"kind": "stuck", "motors": ["FL_calf_joint"], "level": 0.3}]`).
    `make_policy(env)` gives the policy to run in the env instead of the run's own (a
    composition with controllers).

    Returns the mean forward velocity over the steps robots were up, the target velocity, the
    fraction of robots that reached the end without falling, and the mean return; each of the
    three with `_ci95`, the half-width of its 95% confidence interval over the robots'
    episodes (normal approximation; the velocity's from each robot-episode's own mean). In an
    env with a held object, also the fraction of robot-episodes that end (or fall) with the
    object still held, `object_held_rate`, and, for an object that can spill, `spill_rate`.
    With `by_term`, also `return_<term>`: the mean return of each weighted reward term (they
    add up to the return unless the summed reward was clipped at zero). `steps` control steps
    replace `seconds`. With `per_robot`, also `episode_returns`, the [episodes * N] returns
    robot-episode by robot-episode (for paired comparisons of two policies on the same starts).
    """
    # the multi-agent view the run trained in: it reports what an env with `last_action: own`
    # observes
    env = run.make_env(num_envs, view="agents", **env_overrides)
    robots = env.env
    holds = robots.held_object is not None
    try:
        policy = run.policy if make_policy is None else make_policy(env)
        options = None if terrain_level is None else {"terrain_level": terrain_level}
        if steps is None:
            steps = robots.max_episode_steps if seconds is None else round(seconds / robots.dt)
        episodes_run, target = [], []
        for episode in range(episodes):
            try:
                obs, _ = env.reset(seed=seed + episode, options=options)
            except ValueError as err:
                raise MademosError(f"env '{run.config.env_name}': {err}") from err
            target.append(float(robots.commands.values[:, 0].mean()))
            episodes_run.append(_episode(env, obs, policy, steps, by_term, holds))
    finally:
        env.close()
    totals = {key: np.concatenate([e[key] for e in episodes_run]) for key in episodes_run[0]}
    moved, earned, alive_for = totals["moved"], totals["earned"], totals["alive_for"]
    result = {
        "forward_velocity": float(moved.sum() / max(alive_for.sum(), 1.0)),
        "forward_velocity_ci95": ci95(moved / np.maximum(alive_for, 1.0)),
        "target_velocity": float(np.mean(target)),
        **_rate("survival_rate", totals["upright"]),
        "episode_return": float(earned.mean()),
        "episode_return_ci95": ci95(earned),
    }
    if by_term:
        result.update(
            {f"return_{name}": float(totals[f"term/{name}"].mean()) for name in robots.reward_names}
        )
    if per_robot:
        result["episode_returns"] = earned.tolist()
    if holds:
        result.update(_rate("object_held_rate", totals["kept_object"]))
        if robots.config.held_object.spill_tilt is not None:
            result.update(_rate("spill_rate", ~totals["unspilled"]))
    return result


def _episode(
    env: BatchedMultiAgentEnv,
    obs: Observations,
    policy: Callable[[Observations], Observations],
    steps: int,
    by_term: bool,
    holds: bool,
) -> dict[str, np.ndarray]:
    """One episode of `steps` control steps from `obs`, each of the N robots counted while it
    is up: its forward velocity summed (`moved`), its return (`earned`, and `term/<name>` per
    reward term with `by_term`), its steps up (`alive_for`), whether it stayed `upright` and,
    for a held object, whether it was `kept_object` and `unspilled`; each [N]."""
    robots, first = env.env, env.agents[0]
    num_envs = robots.num_envs
    fell = np.zeros(num_envs, dtype=bool)
    moved, earned, alive_for = np.zeros(num_envs), np.zeros(num_envs), np.zeros(num_envs)
    dropped, spilled = np.zeros(num_envs, dtype=bool), np.zeros(num_envs, dtype=bool)
    earned_by_term = {name: np.zeros(num_envs) for name in robots.reward_names if by_term}
    for _ in range(steps):
        obs, rewards, terminations, _, infos = env.step(policy(obs))
        reward, terminated, info = rewards[first], terminations[first], infos[first]
        alive = ~fell
        moved += np.where(alive, info["forward_velocity"], 0.0)
        earned += np.where(alive, reward, 0.0)
        for name, sums in earned_by_term.items():
            sums += np.where(alive, info["reward_terms"][name], 0.0)
        alive_for += alive
        if holds:  # while the robot is up: after a fall the env starts its next episode
            dropped |= alive & info["dropped"]
            spilled |= alive & info["spilled"]
        fell |= terminated
    return {
        "moved": moved,
        "earned": earned,
        "alive_for": alive_for,
        "upright": ~fell,
        "kept_object": ~dropped,
        "unspilled": ~spilled,
        **{f"term/{name}": sums for name, sums in earned_by_term.items()},
    }


def _rate(name: str, events: np.ndarray) -> dict[str, float]:
    """{name: the fraction of `events` [K] that are true, name_ci95: its 95% half-width}."""
    return {name: float(events.mean()), f"{name}_ci95": ci95(events.astype(np.float64))}


def ci95(values: np.ndarray) -> float:
    """Half-width of the normal-approximation 95% confidence interval of the mean of
    `values` [K] (0 for fewer than two)."""
    if len(values) < 2:
        return 0.0
    return float(1.96 * np.std(values, ddof=1) / np.sqrt(len(values)))
