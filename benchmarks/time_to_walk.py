"""When does a run first walk? Evaluates every saved checkpoint of each run and reports the
env steps and the training minutes to the first one that walks (issue 32).

Each checkpoint: the deterministic policy, 64 robots, one 20 s episode, seed 1, on the
curriculum's starting rows, and again all on row 9 (the hardest). A checkpoint walks when,
on the starting rows, its forward velocity is at least 90% of the target and at least 63 of
the 64 robots stay up. Training minutes are the collect and update seconds of metrics.csv
summed to the checkpoint's iteration (the run's own time, whatever else shared the cores).

    python benchmarks/time_to_walk.py RUN [RUN ...] [--out FIG.png] [--json FILE]

Prints a markdown table, one row per run, and draws the evaluated velocity and upright
fraction of every checkpoint against training minutes, one line per run.
"""

from __future__ import annotations

import argparse
import csv
import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from mademos.loaded_run import load_run
from mademos.workflows.evaluation import evaluate

ROBOTS, SEED, HARDEST_ROW = 64, 1, 9
WALKS_VELOCITY, WALKS_UPRIGHT = 0.9, 63 / 64


def training_minutes(run: Path) -> dict[int, float]:
    """iteration -> training minutes (collect + update) up to and including it."""
    with (run / "metrics.csv").open() as f:
        rows = list(csv.DictReader(f))
    total, minutes = 0.0, {0: 0.0}
    for row in rows:
        total += float(row["collect_s"]) + float(row["update_s"])
        minutes[int(row["iteration"])] = total / 60
    return minutes


def checkpoints(run: Path) -> list[int]:
    return sorted(int(p.stem.split("_")[1]) for p in (run / "checkpoints").glob("iter_*.pt"))


def evaluate_run(run: Path) -> list[dict]:
    """One row per checkpoint: iteration, env steps, minutes and both evaluations."""
    minutes = training_minutes(run)
    rows = []
    for iteration in checkpoints(run):
        loaded = load_run(run, str(iteration))
        start = evaluate(loaded, ROBOTS, seed=SEED)
        hardest = evaluate(loaded, ROBOTS, seed=SEED, terrain_level=HARDEST_ROW)
        rows.append(
            {
                "iteration": iteration,
                "env_steps": loaded.checkpoint["env_steps"],
                "minutes": minutes.get(iteration, float("nan")),
                "velocity": start["forward_velocity"] / start["target_velocity"],
                "upright": start["survival_rate"],
                "row9_velocity": hardest["forward_velocity"] / hardest["target_velocity"],
                "row9_upright": hardest["survival_rate"],
            }
        )
        print(f"{run.name} {rows[-1]}", flush=True)
    return rows


def first_walking(rows: list[dict]) -> dict | None:
    for row in rows:
        if row["velocity"] >= WALKS_VELOCITY and row["upright"] >= WALKS_UPRIGHT:
            return row
    return None


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+", type=Path)
    parser.add_argument("--out", type=Path, help="the figure")
    parser.add_argument("--json", type=Path, help="every checkpoint's evaluation")
    args = parser.parse_args()
    results = {str(run): evaluate_run(run) for run in args.runs}
    if args.json is not None:
        args.json.write_text(json.dumps(results, indent=2))
    print("\n| run | first walking checkpoint | env steps | training minutes | row 9 |")
    print("|---|---|---|---|---|")
    for run, rows in results.items():
        walking = first_walking(rows)
        if walking is None:
            print(f"| {Path(run).name} | none of {len(rows)} | - | - | - |")
            continue
        row9 = f"{walking['row9_velocity']:.0%} of target, {walking['row9_upright']:.0%} up"
        print(
            f"| {Path(run).name} | iteration {walking['iteration']} | "
            f"{walking['env_steps'] / 1e6:.1f}M | {walking['minutes']:.1f} | {row9} |"
        )
    figure, (speed, up) = plt.subplots(1, 2, figsize=(11, 4))
    for run, rows in results.items():
        minutes = np.array([r["minutes"] for r in rows])
        speed.plot(minutes, [r["velocity"] for r in rows], marker="o", label=Path(run).name)
        up.plot(minutes, [r["upright"] for r in rows], marker="o", label=Path(run).name)
    speed.axhline(WALKS_VELOCITY, color="black", linestyle="--", linewidth=1)
    up.axhline(WALKS_UPRIGHT, color="black", linestyle="--", linewidth=1)
    speed.set_ylabel("forward velocity / target (starting rows)")
    up.set_ylabel("upright for 20 s (starting rows)")
    for axes in (speed, up):
        axes.set_xlabel("training minutes")
        axes.legend(fontsize=8)
    figure.tight_layout()
    if args.out is not None:
        figure.savefig(args.out, dpi=120)


if __name__ == "__main__":
    main()
