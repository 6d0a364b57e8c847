"""Training speed beside other work: seconds per iteration of a training run with
each thread setting, alone and beside one or two processes that spin on a core each.

    python benchmarks/threads_under_load.py [--env humanoid_terrain] [--robots 512,16]
        [--iterations 6] [--loads 0,1,2] [--settings "defaults,1 thread"]

Each measurement is its own `mademos train` process (OMP_WAIT_POLICY is read once, when
torch loads), started after the spinning processes; the figure is the median of collect_s +
update_s over its iterations after the first two (compiling, warm-up), and their mean.
Settings:

- `defaults`: mademos's, OMP_WAIT_POLICY=PASSIVE (set by `import mademos`) and torch's
  default threads (one for a minibatch under 1,024 samples);
- `2 threads`: `runner.torch_threads=2` with OpenMP's default (spinning) wait, mademos's
  defaults before threads were shared out, on a 2-core machine;
- `1 thread`: `runner.torch_threads=1`, spinning.

Prints a markdown table per robot count. Keep the machine otherwise idle.
"""

from __future__ import annotations

import argparse
import csv
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

SPIN = "while True: pass"
# libgomp's default, the variable unset: spin 300,000 times before sleeping (spelled out, so
# that a setting does not depend on what mademos sets)
SPINNING = {"OMP_WAIT_POLICY": "ACTIVE", "GOMP_SPINCOUNT": "300000"}
SETTINGS = ("defaults", "2 threads", "1 thread")


def setting_of(name: str) -> tuple[dict[str, str], list[str]]:
    """The environment variables and `mademos train` flags of one setting."""
    if name == "defaults":
        return {}, []
    return SPINNING, ["--set", f"runner.torch_threads={name.split()[0]}"]


def iteration_seconds(env: str, robots: int, iterations: int, setting: str) -> dict:
    """Median collect, update and whole-iteration seconds of one fresh training process, and
    the mean iteration."""
    variables, flags = setting_of(setting)
    environment = {k: v for k, v in os.environ.items() if k != "OMP_WAIT_POLICY"} | variables
    with tempfile.TemporaryDirectory() as folder:
        run = Path(folder) / "run"
        steps = robots * 24 * (iterations + 2)
        command = [sys.executable, "-m", "mademos", "train", "--env", env]
        command += ["--num-envs", str(robots), "--steps", str(steps), "--run-dir", str(run)]
        command += ["--set", "runner.progress=false", *flags]
        subprocess.run(command, env=environment, check=True, capture_output=True)
        with (run / "metrics.csv").open() as f:
            rows = list(csv.DictReader(f))[2:]
    collect = [float(r["collect_s"]) for r in rows]
    update = [float(r["update_s"]) for r in rows]
    whole = [c + u for c, u in zip(collect, update, strict=True)]
    return {
        "collect": statistics.median(collect),
        "update": statistics.median(update),
        "iteration": statistics.median(whole),
        "mean": statistics.fmean(whole),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--env", default="humanoid_terrain")
    parser.add_argument("--robots", default="512,16")
    parser.add_argument("--iterations", type=int, default=6)
    parser.add_argument("--loads", default="0,1,2")
    parser.add_argument("--settings", default=",".join(SETTINGS), help="comma-separated")
    args = parser.parse_args()
    settings = args.settings.split(",")
    unknown = sorted(set(settings) - set(SETTINGS))
    if unknown:
        parser.error(f"--settings: unknown {', '.join(unknown)}; the settings are {SETTINGS}")
    for robots in map(int, args.robots.split(",")):
        print(f"\n{args.env}, {robots} robots: s per iteration, median (collect + update), mean")
        print("\n| busy processes beside it | " + " | ".join(settings) + " |")
        print("|---|" + "---|" * len(settings))
        for load in map(int, args.loads.split(",")):
            hogs = [subprocess.Popen([sys.executable, "-c", SPIN]) for _ in range(load)]
            try:
                measured = {
                    s: iteration_seconds(args.env, robots, args.iterations, s) for s in settings
                }
            finally:
                for hog in hogs:
                    hog.kill()
            cells = [
                f"{m['iteration']:.2f} ({m['collect']:.2f} + {m['update']:.2f}), {m['mean']:.2f}"
                for m in measured.values()
            ]
            print(f"| {load} | " + " | ".join(cells) + " |", flush=True)


if __name__ == "__main__":
    main()
