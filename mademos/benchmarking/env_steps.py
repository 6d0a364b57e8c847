"""`mademos bench`: raw MuJoCo physics versus the full batched env step, on the same model.

Both rates count robot control steps per second (physics steps divided by substeps), with the
same compiled model, thread count, substeps and action sequence; the env step adds
observations, rewards, terminations and resets.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from mademos.benchmarking import DEFAULT_ENVS, DEFAULT_SIZES
from mademos.envs import make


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


class EnvStepper:
    """Steps one batched env with random actions around the standing pose and times it.

    Raw physics is the time spent inside MuJoCo's threaded stepping during the same steps, so
    both rates see the same states, contacts and resets.
    """

    def __init__(self, name: str, num_envs: int, threads: int = 2, seed: int = 0):
        self.env = make(name, num_envs=num_envs, seed=seed, sim={"nthread": threads})
        self.physics_time = 0.0
        physics_step = self.env.sim.step

        def timed_physics(ctrl: np.ndarray) -> np.ndarray:
            start = time.perf_counter()
            diverged = physics_step(ctrl)
            self.physics_time += time.perf_counter() - start
            return diverged

        self.env.reset(seed=seed)
        rng = np.random.default_rng(seed)
        self.actions = rng.normal(0.0, 0.5, size=(50, num_envs, self.env.robot.num_motors))
        self.env.step(self.actions[0])  # warm-up: thread pool start, first contacts
        self.env.sim.step = timed_physics
        self.count = 0

    def measure(self, seconds: float) -> tuple[float, float]:
        """(raw physics, env step) robot steps per second over about `seconds`."""
        self.physics_time, steps, start = 0.0, 0, time.perf_counter()
        while (elapsed := time.perf_counter() - start) < seconds or steps < 3:
            self.env.step(self.actions[self.count % len(self.actions)])
            self.count += 1
            steps += 1
        robot_steps = steps * self.env.num_envs
        return robot_steps / self.physics_time, robot_steps / elapsed

    def close(self) -> None:
        self.env.close()


def bench_env(
    name: str, num_envs: int, threads: int = 2, seconds: float = 3.0, seed: int = 0
) -> BenchResult:
    """Measures one env at one batch size (`EnvStepper`)."""
    stepper = EnvStepper(name, num_envs, threads, seed)
    try:
        raw, stepped = stepper.measure(seconds)
    finally:
        stepper.close()
    return BenchResult(name, num_envs, threads, raw, stepped, stepped / raw)


def bench_parallel_env(name: str, seconds: float = 3.0, seed: int = 0) -> float:
    """Steps per second of the single-robot PettingZoo env, as `parallel_steps_per_s`."""
    from mademos.envs import parallel_env

    return parallel_steps_per_s(parallel_env(name, seed=seed), seconds, seed)


def parallel_steps_per_s(env: Any, seconds: float = 3.0, seed: int = 0) -> float:
    """Steps per second of any PettingZoo parallel env (closed afterwards), random actions
    (normal, std 0.3, pre-sampled so that sampling is not timed), resetting when the agents
    leave."""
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
