"""The training-time connection strength C_ij / C_jj from some branches to others, against env
steps, for several DEMOS runs on shared axes (docs/RESULTS.md's "why" runs): the mean over
the (source, target) pairs of each run's `connection/i->j` column in metrics.csv, runs with
the same label (the run name without its `-s<seed>`) drawn as their mean with the spread.

    python benchmarks/connection_traces.py RUN [RUN ...] --sources left_leg,right_leg \
        --targets left_arm,right_arm [--at 2e6,5e6,10e6,20e6] [--eta 0.04] [--out FIG.png]

Prints a markdown table of the mean strength at the `--at` budgets (the last iteration at or
before each). The training-time strengths come from the rollouts the update sees
(stochastic actions); `mademos decouple` measures on fresh deterministic rollouts, so the two
differ somewhat; within this figure every run is measured the same way.
"""

from __future__ import annotations

import argparse
import csv
import re
from collections import defaultdict
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def trace(run: Path, sources: list[str], targets: list[str]) -> tuple[np.ndarray, np.ndarray]:
    """(env steps [T], mean C_ij / C_jj over the pairs [T]) of one run."""
    with (run / "metrics.csv").open() as f:
        rows = list(csv.DictReader(f))
    keys = [f"connection/{i}->{j}" for i in sources for j in targets if i != j]
    missing = [k for k in keys if k not in rows[0]]
    if missing:
        raise SystemExit(f"{run}: metrics.csv has no {', '.join(missing)}")
    steps = np.array([float(r["env_steps"]) for r in rows])
    values = np.array([[float(r[k]) for k in keys] for r in rows]).mean(axis=1)
    return steps, values


def label(run: Path) -> str:
    return re.sub(r"-s\d+(?=-|$)", "", run.name)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+", type=Path)
    parser.add_argument("--sources", required=True)
    parser.add_argument("--targets", required=True)
    parser.add_argument("--at", default="2e6,5e6,10e6,20e6")
    parser.add_argument("--eta", type=float, default=0.04)
    parser.add_argument("--out", type=Path)
    args = parser.parse_args()
    sources, targets = args.sources.split(","), args.targets.split(",")
    budgets = [float(b) for b in args.at.split(",")]
    groups: dict[str, list[tuple[np.ndarray, np.ndarray]]] = defaultdict(list)
    for run in args.runs:
        groups[label(run)].append(trace(run, sources, targets))

    print("| runs | seeds | " + " | ".join(f"{b / 1e6:g}M" for b in budgets) + " |")
    print("|---|---|" + "---|" * len(budgets))
    figure, axes = plt.subplots(figsize=(7, 4))
    for name, traces in groups.items():
        cells = []
        for budget in budgets:
            at = [v[steps <= budget][-1] for steps, v in traces if steps[-1] >= budget]
            cells.append(f"{np.mean(at):.3f}" if len(at) == len(traces) else "-")
        print(f"| {name} | {len(traces)} | " + " | ".join(cells) + " |")
        length = min(len(steps) for steps, _ in traces)
        steps = traces[0][0][:length]
        stacked = np.stack([v[:length] for _, v in traces])
        (line,) = axes.plot(steps, stacked.mean(axis=0), label=f"{name} ({len(traces)})")
        if len(traces) > 1:
            axes.fill_between(
                steps, stacked.min(axis=0), stacked.max(axis=0), color=line.get_color(), alpha=0.2
            )
    axes.axhline(args.eta, color="black", linestyle="--", linewidth=1, label=f"eta = {args.eta}")
    axes.set_xlabel("env steps")
    axes.set_ylabel("mean C_ij / C_jj")
    axes.set_yscale("log")
    axes.set_title(f"{args.sources} -> {args.targets}", fontsize=9)
    axes.legend(fontsize=8)
    figure.tight_layout()
    if args.out is not None:
        figure.savefig(args.out, dpi=120)


if __name__ == "__main__":
    main()
