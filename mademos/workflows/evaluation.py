"""Evaluating a loaded run: `evaluate` runs its deterministic policy (or a composition of it)
for whole episodes and reports velocity, survival and return with their 95% intervals."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from mademos.defaults import EVAL_ROBOTS, EVAL_SEED
from mademos.envs.multiagent import BatchedMultiAgentEnv
from mademos.errors import MademosError
from mademos.loaded_run import LoadedRun, Observations
from mademos.workflows import progress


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
        with progress.bar(episodes * steps) as bar:
            for episode in range(episodes):
                try:
                    obs, _ = env.reset(seed=seed + episode, options=options)
                except ValueError as err:
                    raise MademosError(f"env '{run.config.env_name}': {err}") from err
                target.append(float(robots.commands.values[:, 0].mean()))
                episodes_run.append(_episode(env, obs, policy, steps, by_term, holds, bar.update))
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
        # a crawl shows here: the base's mean height while up, against the standing one
        "base_height": float(totals["height"].sum() / max(alive_for.sum(), 1.0)),
        "standing_height": robots.home_height,
    }
    result["base_height_ratio"] = result["base_height"] / robots.home_height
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
    stepped: Callable[[], object],
) -> dict[str, np.ndarray]:
    """One episode of `steps` control steps from `obs` (`stepped()` after each), each of the N
    robots counted while it is up: its forward velocity summed (`moved`), its return
    (`earned`, and `term/<name>` per reward term with `by_term`), its steps up (`alive_for`),
    its base height above the ground summed (`height`),
    whether it stayed `upright` and, for a held object, whether it was `kept_object` and
    `unspilled`; each [N]."""
    robots, first = env.env, env.agents[0]
    num_envs = robots.num_envs
    fell = np.zeros(num_envs, dtype=bool)
    moved, earned, alive_for = np.zeros(num_envs), np.zeros(num_envs), np.zeros(num_envs)
    height = np.zeros(num_envs)
    dropped, spilled = np.zeros(num_envs, dtype=bool), np.zeros(num_envs, dtype=bool)
    earned_by_term = {name: np.zeros(num_envs) for name in robots.reward_names if by_term}
    for _ in range(steps):
        obs, rewards, terminations, _, infos = env.step(policy(obs))
        reward, terminated, info = rewards[first], terminations[first], infos[first]
        alive = ~fell
        moved += np.where(alive, info["forward_velocity"], 0.0)
        earned += np.where(alive, reward, 0.0)
        height += np.where(alive, robots.base_height(), 0.0)
        for name, sums in earned_by_term.items():
            sums += np.where(alive, info["reward_terms"][name], 0.0)
        alive_for += alive
        if holds:  # while the robot is up: after a fall the env starts its next episode
            dropped |= alive & info["dropped"]
            spilled |= alive & info["spilled"]
        fell |= terminated
        stepped()
    return {
        "moved": moved,
        "earned": earned,
        "alive_for": alive_for,
        "height": height,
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
