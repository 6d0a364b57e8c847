"""Where one training iteration goes, stage by stage: wall seconds per iteration of
the physics, the task kernel (rewards, observations, falls), the rest of the env step
(resets, curriculum, pushes), the multi-agent view, the policy's step, the rollout storage,
the critic's pass and GAE, the PPO update and the metrics row.

    python benchmarks/iteration_profile.py [--algo demos] [--env humanoid_terrain]
        [--iterations 10] [--set KEY=VALUE ...]

Builds the trainer as `mademos train` would (its defaults, compiled networks), runs two
untimed iterations (compiling, thread pools), then times `--iterations` of them by wrapping
each stage's function with a clock. Prints a markdown table of seconds per iteration, each
stage's share, and the iteration's own collect and update times. Keep the machine otherwise
idle.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from collections import defaultdict
from collections.abc import Callable
from pathlib import Path

from mademos.config import parse_assignment
from mademos.training import train_config
from mademos.training.trainer import Trainer


class StageClock:
    """Seconds spent inside wrapped callables, by stage name."""

    def __init__(self):
        self.seconds: dict[str, float] = defaultdict(float)

    def wrap(self, owner: object, attribute: str, stage: str) -> None:
        inner: Callable = getattr(owner, attribute)

        def timed(*args, **kwargs):
            start = time.perf_counter()
            try:
                return inner(*args, **kwargs)
            finally:
                self.seconds[stage] += time.perf_counter() - start

        setattr(owner, attribute, timed)


def instrument(trainer: Trainer) -> StageClock:
    """Wraps every stage of `trainer`'s iteration; nested stages are timed inclusively."""
    clock = StageClock()
    collector, multiagent = trainer.collector, trainer.env
    locomotion = multiagent.env
    clock.wrap(locomotion.sim, "step", "physics")
    clock.wrap(locomotion, "_compiled_task", "task kernel")
    clock.wrap(locomotion, "step", "env step")
    clock.wrap(multiagent, "step", "multi-agent step")
    clock.wrap(multiagent, "state", "privileged state")
    clock.wrap(collector, "act", "policy step")
    clock.wrap(collector.storage, "add", "rollout storage")
    clock.wrap(collector, "rollout_values", "critic over the rollout")
    clock.wrap(collector.storage, "finish", "GAE")
    clock.wrap(collector, "collect", "collect")
    clock.wrap(trainer.ppo, "update", "PPO update")
    clock.wrap(collector, "connections", "connection metrics")
    clock.wrap(trainer.metrics, "log", "metrics.csv")
    clock.wrap(trainer, "run_iteration", "iteration")
    return clock


def exclusive(seconds: dict[str, float]) -> dict[str, float]:
    """Inclusive stage times -> each stage without the stages it contains."""
    s = dict(seconds)
    return {
        "physics (MuJoCo rollout)": s["physics"],
        "task kernel": s["task kernel"],
        "rest of the env step (resets, curriculum, pushes)": s["env step"]
        - s["physics"]
        - s["task kernel"],
        "multi-agent view (split, merge)": s["multi-agent step"] - s["env step"],
        "privileged state": s["privileged state"],
        "policy step (normalizers, actor, sampling, shares)": s["policy step"],
        "rollout storage": s["rollout storage"],
        "critic over the rollout + GAE": s["critic over the rollout"] + s["GAE"],
        "rest of the collection (tensors, episode stats)": s["collect"]
        - s["multi-agent step"]
        - s["privileged state"]
        - s["policy step"]
        - s["rollout storage"]
        - s["critic over the rollout"]
        - s["GAE"],
        "PPO update": s["PPO update"],
        "metrics (connections, row)": s["connection metrics"] + s["metrics.csv"],
        "rest of the iteration": s["iteration"]
        - s["collect"]
        - s["PPO update"]
        - s["connection metrics"]
        - s["metrics.csv"],
    }


def reference_gflops() -> float:
    """One thread's float32 matrix product rate now: this machine's speed swings by about 2x
    over minutes (other tenants of its host), so a profile states the phase it ran in."""
    import torch

    a, b = torch.randn(3072, 512), torch.randn(512, 512)
    previous = torch.get_num_threads()
    torch.set_num_threads(1)
    try:
        for _ in range(3):
            a @ b
        start = time.perf_counter()
        for _ in range(30):
            a @ b
        return 30 * 2 * 3072 * 512 * 512 / (time.perf_counter() - start) / 1e9
    finally:
        torch.set_num_threads(previous)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--algo", default="demos")
    parser.add_argument("--env", default="humanoid_terrain")
    parser.add_argument("--iterations", type=int, default=10)
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    args = parser.parse_args()
    config = train_config.resolve(
        args.algo,
        args.env,
        flags={"runner.progress": False},
        assignments=dict(parse_assignment(text) for text in args.set),
    )
    before = reference_gflops()
    with tempfile.TemporaryDirectory() as run_dir:
        trainer = Trainer(config, Path(run_dir) / "run")
        try:
            for _ in range(2):
                trainer.run_iteration()
            clock = instrument(trainer)
            rows = [trainer.run_iteration() for _ in range(args.iterations)]
        finally:
            trainer.close()
    after = reference_gflops()
    n = args.iterations
    stages = exclusive(clock.seconds)
    total = clock.seconds["iteration"]
    print(
        f"{args.algo} on {args.env}, {config.runner.num_envs} robots x "
        f"{config.ppo.steps_per_env} steps, {n} iterations; --set {' '.join(args.set)}"
    )
    print("\n| stage | s / iteration | share |\n|---|---|---|")
    for stage, seconds in stages.items():
        print(f"| {stage} | {seconds / n:.3f} | {seconds / total:.0%} |")
    print(f"| **iteration** | **{total / n:.3f}** | |")
    collect = sum(r["collect_s"] for r in rows) / n
    update = sum(r["update_s"] for r in rows) / n
    print(
        f"\nmetrics.csv: collect {collect:.3f} s, update {update:.3f} s per iteration "
        f"(the clocks add {total / n - collect - update:+.3f} s)"
    )
    print(f"one thread's float32 matrix products: {before:.0f} GFLOP/s before, {after:.0f} after")


if __name__ == "__main__":
    main()
