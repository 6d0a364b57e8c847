"""One process with T threads against T processes with one thread each, on the same robots in
total: env steps/s (the batched env alone, under random actions as an untrained policy's)
and training steps/s (`mademos
train`, the second one under torchrun), measured back to back in one run.

    python benchmarks/distributed_bench.py [--env humanoid_terrain] [--robots 512]
        [--processes 2] [--iterations 12]

Prints a markdown table for docs/BENCHMARKS.md. Keep the machine otherwise idle.
"""

from __future__ import annotations

import argparse
import csv
import subprocess
import sys
import tempfile
import textwrap
import time
from pathlib import Path

import numpy as np

WARMUP = 2  # iterations (or env chunks) left out of the means

ENV_STEPS = textwrap.dedent(
    """
    import sys, time
    import numpy as np
    from mademos.envs.registry import make
    env = make(sys.argv[1], num_envs=int(sys.argv[2]), seed=0, sim={"nthread": int(sys.argv[3])})
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    rates = []
    for _ in range(int(sys.argv[4])):
        start = time.perf_counter()
        for _ in range(50):
            env.step(rng.uniform(-1.0, 1.0, size=env.action_space.shape))
        rates.append(50 * env.num_envs / (time.perf_counter() - start))
    print(" ".join(str(r) for r in rates))
    """
)


def env_rates(env: str, robots: int, processes: int, chunks: int) -> float:
    """Total env steps/s of `processes` simultaneous envs of robots / processes robots each,
    each with (cores / processes) simulator threads."""
    threads = max(1, processes_cores() // processes)
    with tempfile.TemporaryDirectory() as folder:
        script = Path(folder) / "steps.py"
        script.write_text(ENV_STEPS)
        args = [env, str(robots // processes), str(threads), str(chunks)]
        running = [
            subprocess.Popen(
                [sys.executable, str(script), *args], stdout=subprocess.PIPE, text=True
            )
            for _ in range(processes)
        ]
        outputs = [p.communicate()[0] for p in running]
    per_process = [np.mean([float(x) for x in out.split()][WARMUP:]) for out in outputs]
    return float(sum(per_process))


def train_rate(env: str, robots: int, processes: int, iterations: int) -> float:
    """Training steps/s (all ranks' robots) of `mademos train`, under torchrun for several
    processes, mean over the iterations after the warm-up."""
    per_rank = robots // processes
    steps = per_rank * processes * 24 * iterations
    with tempfile.TemporaryDirectory() as folder:
        run = Path(folder) / "run"
        train = [
            "-m", "mademos", "train", "--algo", "demos", "--env", env, "--num-envs",
            str(per_rank), "--steps", str(steps), "--run-dir", str(run),
            "--set", "runner.progress=false", "--set", "runner.compile=false",
        ]  # fmt: skip
        if processes == 1:
            threads = processes_cores()
            command = [sys.executable, *train, "--set", f"runner.torch_threads={threads}"]
        else:
            command = [
                sys.executable, "-m", "torch.distributed.run", "--standalone",
                f"--nproc_per_node={processes}", *train,
            ]  # fmt: skip
        subprocess.run(command, check=True, capture_output=True)
        with open(run / "metrics.csv", newline="") as handle:
            rates = [float(row["steps_per_s"]) for row in csv.DictReader(handle)]
    return float(np.mean(rates[WARMUP:]))


def processes_cores() -> int:
    import os

    return os.cpu_count() or 1


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--env", default="humanoid_terrain")
    parser.add_argument("--robots", type=int, default=512, help="robots in all processes")
    parser.add_argument("--processes", type=int, default=2)
    parser.add_argument("--iterations", type=int, default=12)
    args = parser.parse_args()
    cores = processes_cores()
    rows = []
    for processes in (1, args.processes):
        started = time.perf_counter()
        env = env_rates(args.env, args.robots, processes, args.iterations)
        train = train_rate(args.env, args.robots, processes, args.iterations)
        threads = max(1, cores // processes)
        rows.append((processes, threads, env, train, time.perf_counter() - started))
    print(f"{args.env}, {args.robots} robots in all, {cores} cores\n")
    print("| processes x threads | env steps/s | of 1 process | training steps/s | of 1 process |")
    print("|---|---|---|---|---|")
    for processes, threads, env, train, _ in rows:
        env_share, train_share = env / rows[0][2], train / rows[0][3]
        print(
            f"| {processes} x {threads} | {env:,.0f} | {env_share:.2f} | {train:,.0f} | "
            f"{train_share:.2f} |"
        )
    print(f"\nmeasured in {sum(r[4] for r in rows):.0f} s")


if __name__ == "__main__":
    main()
