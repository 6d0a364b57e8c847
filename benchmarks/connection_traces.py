"""The training-time connection strength from some branches to others, against env steps, for
several DEMOS runs on shared axes (docs/results/claim-3.md's "why" runs): the mean over the (source,
target) pairs of each run's relative `connection/i->j` (C_ij / C_jj) and absolute
`strength/i->j` (C_ij) columns in metrics.csv, one panel each; runs with the same label (the
run name without its `-s<seed>`) drawn as their mean with the spread.

    python benchmarks/connection_traces.py RUN [RUN ...] --sources left_leg,right_leg \
        --targets left_arm,right_arm [--at 2e6,5e6,10e6,20e6] [--eta 0.04] [--out FIG.png]

Prints a markdown table of the mean relative and absolute strengths at the `--at` budgets (the
last iteration at or before each). The training-time strengths come from the rollouts the
update sees (stochastic actions); `mademos decouple` measures on fresh deterministic
rollouts, so the two differ somewhat; within this figure every run is measured the same way.
Each run's strengths are L-p norms with its own `demos.p`.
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

KINDS = {"connection": "mean C_ij / C_jj", "strength": "mean C_ij"}


def trace(
    run: Path, sources: list[str], targets: list[str], kind: str = "connection"
) -> tuple[np.ndarray, np.ndarray]:
    """(env steps [T], the mean over the pairs [T] of C_ij / C_jj (`kind` connection) or C_ij
    (strength)) of one run."""
    with (run / "metrics.csv").open() as f:
        rows = list(csv.DictReader(f))
    keys = [f"{kind}/{i}->{j}" for i in sources for j in targets if i != j]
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
    groups: dict[str, list[str]] = defaultdict(list)
    for run in args.runs:
        groups[label(run)].append(run)
    figure, panels = plt.subplots(1, 2, figsize=(11, 4))
    for kind, axes in zip(KINDS, panels, strict=True):
        print(f"\n{KINDS[kind]}:\n")
        print("| runs | seeds | " + " | ".join(f"{b / 1e6:g}M" for b in budgets) + " |")
        print("|---|---|" + "---|" * len(budgets))
        for name, runs in groups.items():
            draw(axes, name, [trace(run, sources, targets, kind) for run in runs], budgets)
        if kind == "connection":
            axes.axhline(args.eta, color="black", linestyle="--", linewidth=1, label="eta")
        axes.set_xlabel("env steps")
        axes.set_ylabel(KINDS[kind])
        axes.set_yscale("log")
        axes.set_title(f"{args.sources} -> {args.targets}", fontsize=9)
        axes.legend(fontsize=8)
    figure.tight_layout()
    if args.out is not None:
        figure.savefig(args.out, dpi=120)


def draw(axes, name: str, traces: list[tuple[np.ndarray, np.ndarray]], budgets: list[float]):
    """One label's traces on `axes` (mean, min-max band) and its table row at `budgets`."""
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


if __name__ == "__main__":
    main()
