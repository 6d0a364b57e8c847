"""When does a run first walk? Evaluates every saved checkpoint of each run and reports the
env steps and the training minutes to the first one that walks.

Each checkpoint: the deterministic policy, 64 robots, one 20 s episode, seed 1, on the
curriculum's starting rows, and again all on row 9 (the hardest). A checkpoint walks when,
on the starting rows, its forward velocity is at least 90% of the target and at least 63 of
the 64 robots stay up. Training minutes are the collect and update seconds of metrics.csv
summed to the checkpoint's iteration (the run's own time, whatever else shared the cores); an
iteration that took more than `PAUSED` times the run's median (a stopped process, a suspended
machine) is counted at the median.

    python benchmarks/time_to_walk.py RUN [RUN ...] [--every K] [--out FIG.png] [--json FILE]
    python benchmarks/time_to_walk.py --from-json FILE [--out FIG.png]   # redraw only

`--every K` evaluates every K-th saved checkpoint (and the last).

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
PAUSED = 10.0
STRICT_VELOCITY = 0.95  # the bar for the main job's final policy


def training_minutes(run: Path) -> dict[int, float]:
    """iteration -> training minutes (collect + update) up to and including it, a paused
    iteration counted at the run's median."""
    with (run / "metrics.csv").open() as f:
        rows = list(csv.DictReader(f))
    seconds = np.array([float(r["collect_s"]) + float(r["update_s"]) for r in rows])
    median = float(np.median(seconds))
    seconds = np.where(seconds > PAUSED * median, median, seconds)
    minutes = {0: 0.0}
    minutes.update(
        {int(r["iteration"]): t / 60 for r, t in zip(rows, np.cumsum(seconds), strict=True)}
    )
    return minutes


def checkpoints(run: Path, every: int = 1) -> list[int]:
    saved = sorted(int(p.stem.split("_")[1]) for p in (run / "checkpoints").glob("iter_*.pt"))
    chosen = saved[::every]
    return chosen if chosen[-1] == saved[-1] else [*chosen, saved[-1]]


def evaluate_run(run: Path, every: int = 1) -> list[dict]:
    """One row per checkpoint: iteration, env steps, minutes and both evaluations."""
    minutes = training_minutes(run)
    rows = []
    for iteration in checkpoints(run, every):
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


def first_walking(rows: list[dict], velocity: float = WALKS_VELOCITY) -> dict | None:
    for row in rows:
        if row["velocity"] >= velocity and row["upright"] >= WALKS_UPRIGHT:
            return row
    return None


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="*", type=Path)
    parser.add_argument("--out", type=Path, help="the figure")
    parser.add_argument("--json", type=Path, help="every checkpoint's evaluation")
    parser.add_argument("--every", type=int, default=1, help="every K-th checkpoint")
    parser.add_argument("--from-json", type=Path, help="a --json file of an earlier call")
    args = parser.parse_args()
    if args.from_json is not None:  # redraw and retabulate without evaluating again
        results = json.loads(args.from_json.read_text())
    else:
        # keyed by the run's name: a path would name one machine's folders
        results = {run.name: evaluate_run(run, args.every) for run in args.runs}
    if args.json is not None:
        args.json.write_text(json.dumps(results, indent=2))
    print("\n| run | walks (>= 90%) at | env steps | training minutes | row 9 there | >= 95% at |")
    print("|---|---|---|---|---|---|")
    for run, rows in results.items():
        walking, strict = first_walking(rows), first_walking(rows, STRICT_VELOCITY)
        at95 = (
            "-"
            if strict is None
            else f"{strict['env_steps'] / 1e6:.1f}M, {strict['minutes']:.1f} min"
        )
        if walking is None:
            print(f"| {Path(run).name} | none of {len(rows)} | - | - | - | {at95} |")
            continue
        row9 = f"{walking['row9_velocity']:.0%} of target, {walking['row9_upright']:.0%} up"
        print(
            f"| {Path(run).name} | iteration {walking['iteration']} | "
            f"{walking['env_steps'] / 1e6:.1f}M | {walking['minutes']:.1f} | {row9} | {at95} |"
        )
    draw(results, args.out)


def draw(results: dict[str, list[dict]], out: Path | None) -> None:
    """Velocity and upright fraction of every checkpoint against training minutes (top) and
    env steps (bottom; the machine-independent axis), one line per run."""
    figure, axes = plt.subplots(2, 2, figsize=(11, 7.5))
    for run, rows in results.items():
        for row_axes, x in zip(axes, ("minutes", "env_steps"), strict=True):
            xs = np.array([r[x] for r in rows]) / (1e6 if x == "env_steps" else 1)
            row_axes[0].plot(xs, [r["velocity"] for r in rows], marker="o", label=Path(run).name)
            row_axes[1].plot(xs, [r["upright"] for r in rows], marker="o", label=Path(run).name)
    for row_axes, label in zip(axes, ("training minutes", "env steps [M]"), strict=True):
        row_axes[0].axhline(WALKS_VELOCITY, color="black", linestyle="--", linewidth=1)
        row_axes[1].axhline(WALKS_UPRIGHT, color="black", linestyle="--", linewidth=1)
        row_axes[0].set_ylabel("forward velocity / target (starting rows)")
        row_axes[1].set_ylabel("upright for 20 s (starting rows)")
        for panel in row_axes:
            panel.set_xlabel(label)
            panel.legend(fontsize=8)
    figure.tight_layout()
    if out is not None:
        figure.savefig(out, dpi=110)


if __name__ == "__main__":
    main()
