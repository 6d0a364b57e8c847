"""`mademos bench --train ALGO`: training throughput (whole iterations: collect, update,
metrics) against env-only stepping of the same env and batch size.

The two are measured in alternation in one process, round after round, and compared by their
medians, so a slower or faster stretch of a shared machine moves both figures alike. The
trainer runs with its defaults (precision, torch.compile) as `mademos train` would; its first
iteration (compiling, thread-pool start) is not timed.
"""

from __future__ import annotations

import statistics
import tempfile
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from pathlib import Path

import torch

from mademos.benchmarking.env_steps import EnvStepper
from mademos.training import train_config
from mademos.training.trainer import Trainer


@dataclass
class TrainBenchResult:
    algo: str
    env: str
    num_envs: int
    env_steps_per_s: float
    train_steps_per_s: float
    collect_s: float
    update_s: float
    ratio: float
    bfloat16: bool
    compiled: bool

    def as_dict(self) -> dict:
        return asdict(self)


def bench_training(
    algo: str,
    name: str,
    num_envs: int,
    rounds: int = 5,
    iterations_per_round: int = 2,
    assignments: dict | None = None,
) -> TrainBenchResult:
    """Medians over `rounds` of env-only stepping and of `iterations_per_round` training
    iterations; `assignments` are `--set`-style config overrides."""
    # every (algo, env) compiles its own graphs; torch.compile stops compiling a function
    # after 8 variants, so each measurement starts from empty caches
    torch.compiler.reset()
    config = train_config.resolve(
        algo,
        name,
        flags={"runner.num_envs": num_envs, "runner.progress": False},
        assignments=assignments,
    )
    with tempfile.TemporaryDirectory() as run_dir:
        trainer = Trainer(config, Path(run_dir) / "run")
        stepper = EnvStepper(name, num_envs, seed=1)
        try:
            trainer.run_iteration()
            env_rates, rows = [], []
            for _ in range(rounds):
                iteration = [trainer.run_iteration() for _ in range(iterations_per_round)]
                rows += iteration
                seconds = sum(r["collect_s"] + r["update_s"] for r in iteration)
                env_rates.append(stepper.measure(seconds / 2)[1])
        finally:
            stepper.close()
            trainer.close()
    collect = statistics.median(r["collect_s"] for r in rows)
    update = statistics.median(r["update_s"] for r in rows)
    train_rate = statistics.median(r["steps_per_s"] for r in rows)
    env_rate = statistics.median(env_rates)
    return TrainBenchResult(
        algo,
        name,
        num_envs,
        env_rate,
        train_rate,
        collect,
        update,
        train_rate / env_rate,
        trainer.bfloat16,
        trainer.ppo.minibatch_losses.compiled,
    )


def run(
    algos: Sequence[str],
    envs: Sequence[str],
    sizes: Sequence[int],
    rounds: int = 5,
    assignments: dict | None = None,
) -> list[TrainBenchResult]:
    return [
        bench_training(algo, name, n, rounds, assignments=assignments)
        for name in envs
        for n in sizes
        for algo in algos
    ]


def format_table(results: Sequence[TrainBenchResult]) -> str:
    header = ("env", "algo", "robots", "env steps/s", "train steps/s", "collect", "update")
    lines = ["{:<20} {:<6} {:>6} {:>12} {:>13} {:>8} {:>7}  of env-only".format(*header)]
    for r in results:
        lines.append(
            f"{r.env:<20} {r.algo:<6} {r.num_envs:>6} {r.env_steps_per_s:>12,.0f} "
            f"{r.train_steps_per_s:>13,.0f} {r.collect_s:>7.2f}s {r.update_s:>6.2f}s  "
            f"{r.ratio:.2f}"
        )
    return "\n".join(lines)
