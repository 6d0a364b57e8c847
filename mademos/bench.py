"""`mademos bench`: raw MuJoCo physics versus the full batched env step, on the same model.

Both rates count robot control steps per second (physics steps divided by substeps), with the
same compiled model, thread count, substeps and action sequence; the env step adds
observations, rewards, terminations and resets.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import asdict, dataclass

import numpy as np

from mademos.envs import make

DEFAULT_ENVS = ("quadruped_flat", "humanoid_flat", "quadruped_arm_flat")
DEFAULT_SIZES = (256, 1024)


@dataclass
class BenchResult:
    env: str
    num_envs: int
    threads: int
    raw_steps_per_s: float
    env_steps_per_s: float
    ratio: float

    def as_dict(self) -> dict:
        return asdict(self)


def bench_env(
    name: str, num_envs: int, threads: int = 2, seconds: float = 3.0, seed: int = 0
) -> BenchResult:
    """Measures one env at one batch size, stepping random actions around the standing pose.

    Raw physics is the time spent inside MuJoCo's threaded stepping during the same run, so
    both figures see the same states, contacts and resets.
    """
    env = make(name, num_envs=num_envs, seed=seed, sim={"nthread": threads})
    physics_time = 0.0
    physics_step = env.sim.step

    def timed_physics(ctrl: np.ndarray) -> np.ndarray:
        nonlocal physics_time
        start = time.perf_counter()
        diverged = physics_step(ctrl)
        physics_time += time.perf_counter() - start
        return diverged

    try:
        env.reset(seed=seed)
        rng = np.random.default_rng(seed)
        actions = rng.normal(0.0, 0.5, size=(50, num_envs, env.robot.num_motors))
        env.step(actions[0])  # warm-up: thread pool start, first contacts
        env.sim.step = timed_physics
        count, start = 0, time.perf_counter()
        while (elapsed := time.perf_counter() - start) < seconds or count < 3:
            env.step(actions[count % len(actions)])
            count += 1
    finally:
        env.close()
    steps = count * num_envs
    return BenchResult(
        name, num_envs, threads, steps / physics_time, steps / elapsed, physics_time / elapsed
    )


def bench_parallel_env(name: str, seconds: float = 3.0, seed: int = 0) -> float:
    """Steps per second of the single-robot PettingZoo env, random actions (pre-sampled, so
    sampling is not timed), resetting when the episode ends."""
    from mademos.envs import parallel_env

    env = parallel_env(name, seed=seed)
    try:
        env.reset(seed=seed)
        rng = np.random.default_rng(seed)
        actions = [
            {a: rng.normal(0.0, 0.3, env.action_space(a).shape) for a in env.possible_agents}
            for _ in range(50)
        ]
        count, start = 0, time.perf_counter()
        while (elapsed := time.perf_counter() - start) < seconds or count < 3:
            env.step(actions[count % len(actions)])
            count += 1
            if not env.agents:
                env.reset()
    finally:
        env.close()
    return count / elapsed


def run(
    envs: Sequence[str] = DEFAULT_ENVS,
    sizes: Sequence[int] = DEFAULT_SIZES,
    threads: int = 2,
    seconds: float = 3.0,
) -> list[BenchResult]:
    return [bench_env(name, n, threads, seconds) for name in envs for n in sizes]


def format_table(results: Sequence[BenchResult]) -> str:
    header = ("env", "robots", "threads", "raw steps/s", "env steps/s", "ratio")
    lines = ["{:<22} {:>6} {:>7} {:>12} {:>12} {:>6}".format(*header)]
    for r in results:
        lines.append(
            f"{r.env:<22} {r.num_envs:>6} {r.threads:>7} {r.raw_steps_per_s:>12,.0f} "
            f"{r.env_steps_per_s:>12,.0f} {r.ratio:>6.2f}"
        )
    return "\n".join(lines)
