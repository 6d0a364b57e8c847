"""Summarizes `mademos transfer` results over seeds as the table of docs/results/claim-5.md.

    python benchmarks/transfer_report.py RUN [RUN ...] [--skip-suffix own_arms]

Each RUN holds transfer/<task>-<checkpoint>.json (as `mademos transfer RUN --task T
--checkpoint C --json` writes them, or benchmarks' transfer scripts). Rows: per algorithm,
task and checkpoint, the mean ± standard deviation over the runs (seeds) of the velocity,
upright rate, held rate, spill rate and return, with each seed's upright and held rates in
brackets, seeds in run order.
"""

from __future__ import annotations

import argparse
import json
from collections import defaultdict
from pathlib import Path

import numpy as np

from mademos.workflows.compare import seeds_ci95

TASKS = {
    "humanoid_move_box": "move box",
    "humanoid_move_stick": "move stick",
    "humanoid_hold_cup": "hold cup",
}


def mean_ci95(values: list[float], digits: int) -> str:
    """The mean over seeds ± the 95% confidence half-width of that mean (Student's t)."""
    return f"{np.mean(values):.{digits}f} ± {seeds_ci95(np.array(values)):.{digits}f}"


def with_seeds(values: list[float]) -> str:
    return mean_ci95(values, 2) + " (" + ", ".join(f"{v:.2f}" for v in values) + ")"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+", type=Path)
    parser.add_argument("--skip-suffix", default="own_arms", help="result files to leave out")
    args = parser.parse_args()
    grouped: dict[tuple[str, str, str], list[dict]] = defaultdict(list)
    for run in args.runs:
        for path in sorted((run / "transfer").glob("*.json")):
            if args.skip_suffix and path.stem.endswith(args.skip_suffix):
                continue
            result = json.loads(path.read_text())
            grouped[(result["algo"], result["task"], result["checkpoint"])].append(result)
    print(
        "| algo | task | checkpoint | seeds | velocity [m/s] | upright | held | spilled | return |"
    )
    print("|---|---|---|---|---|---|---|---|---|")
    for (algo, task, checkpoint), results in sorted(grouped.items()):
        spilled = [r["spill_rate"] for r in results if "spill_rate" in r]
        cells = [
            algo,
            TASKS.get(task, task),
            checkpoint,
            str(len(results)),
            mean_ci95([r["forward_velocity"] for r in results], 3),
            with_seeds([r["survival_rate"] for r in results]),
            with_seeds([r["object_held_rate"] for r in results]),
            mean_ci95(spilled, 2) if spilled else "-",
            mean_ci95([r["episode_return"] for r in results], 1),
        ]
        print("| " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
