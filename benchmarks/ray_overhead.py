"""What Ray costs `mademos compare` per run: the same small runs trained by the
serial launcher and as Ray tasks on a local instance, each run's wall time from its own
directory's timestamps and the whole launch's.

    python benchmarks/ray_overhead.py OUT [--steps 12288] [--cpus 2]

Both launchers train quadruped_flat demos and ppo, seeds 0 and 1, 64 robots, one physics
and one torch thread per run (so that the local instance runs two at once on 2 cores);
prints a markdown table. Ray's overhead per run is the Ray launch's wall time less the
serial one's divided by how many run at once, spread over the runs.
"""

from __future__ import annotations

import argparse
import shutil
import time
from pathlib import Path

from mademos.workflows import launchers
from mademos.workflows.compare import planned_runs

SETTINGS = {"runner.torch_threads": 1, "env.sim.nthread": 1, "runner.progress": False}


def launched(out: Path, launcher: str, steps: int) -> tuple[float, dict[str, float]]:
    """(the launch's wall seconds, {run: its own seconds from config.yaml to its last
    checkpoint})."""
    shutil.rmtree(out, ignore_errors=True)
    flags = {"runner.num_envs": 64, "runner.total_steps": steps}
    runs = planned_runs("quadruped_flat", ["demos", "ppo"], [0, 1], out, flags, SETTINGS)
    start = time.perf_counter()
    launchers.launch(runs, launcher)
    total = time.perf_counter() - start
    each = {
        run.path.name: (run.path / "checkpoints" / "last.pt").stat().st_mtime
        - (run.path / "config.yaml").stat().st_mtime
        for run in runs
    }
    return total, each


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("out", type=Path)
    parser.add_argument("--steps", type=int, default=64 * 24 * 8)
    parser.add_argument("--cpus", type=int, default=2)
    args = parser.parse_args()
    start = time.perf_counter()
    launchers.start_ray(num_cpus=args.cpus)
    started = time.perf_counter() - start
    serial_total, serial = launched(args.out / "serial", "serial", args.steps)
    ray_total, on_ray = launched(args.out / "ray", "ray", args.steps)
    print(f"Ray's local instance started in {started:.1f} s\n")
    print("| run | serial: its own wall time [s] | on Ray [s] |")
    print("|---|---|---|")
    for name in serial:
        print(f"| {name} | {serial[name]:.1f} | {on_ray[name]:.1f} |")
    print(f"| all four (the launch) | {serial_total:.1f} | {ray_total:.1f} |")
    at_once = min(args.cpus, len(serial))
    overhead = (ray_total - serial_total / at_once) / len(serial) * at_once
    print(f"\nRay's overhead per run, {at_once} at once: {overhead:.1f} s")


if __name__ == "__main__":
    main()
