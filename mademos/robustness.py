"""`mademos robustness`: the paper's robustness experiment. Runs of one env (several
algorithms and seeds) are evaluated with one broken motor at a range of levels; the result is
a CSV and a plot of return, forward velocity and the upright fraction against the level, one
line per algorithm (DEMOS's decoupled checkpoint as `demos(removal)`), mean and spread over the
runs' seeds.
"""

from __future__ import annotations

import csv
from collections import defaultdict
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from mademos.errors import MademosError
from mademos.run import evaluate, load_run
from mademos.training.run_dir import DECOUPLED, RunDir

MEASURES = ("episode_return", "forward_velocity", "survival_rate")


def policies_of(run_dirs: Sequence[str | Path]) -> list[tuple[str, Path, str]]:
    """(label, run, checkpoint) of every run's last checkpoint and, where it has one, its
    decoupled checkpoint; all runs must be of one env."""
    found, envs = [], {}
    for path in map(Path, run_dirs):
        files = RunDir(path)
        files.require("robustness")
        config = files.read_config()
        envs[path] = config.get("env_name")
        found.append((str(config.get("algo")), path, "last"))
        if files.checkpoint(DECOUPLED).is_file():
            found.append((f"{config.get('algo')}(removal)", path, DECOUPLED))
    if len(set(envs.values())) > 1:
        listed = ", ".join(f"{p.name}: {e}" for p, e in envs.items())
        raise MademosError(f"robustness compares runs of one env; these differ ({listed})")
    return found


def sweep(
    run_dirs: Sequence[str | Path],
    malfunction: dict[str, Any],
    levels: Sequence[float],
    out: str | Path,
    num_envs: int = 64,
    episodes: int = 1,
    seed: int = 1,
) -> list[dict[str, Any]]:
    """Evaluates every policy of `run_dirs` with `malfunction` (kind, motors or branch) at each
    level; writes OUT/robustness.csv and OUT/robustness.png and returns the rows."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    for label, path, checkpoint in policies_of(run_dirs):
        run = load_run(path, checkpoint)
        for level in levels:
            broken = {**malfunction, "level": float(level)}
            measured = evaluate(run, num_envs, seed=seed, episodes=episodes, malfunctions=[broken])
            rows.append(
                {
                    "label": label,
                    "run": path.name,
                    "seed": run.config.runner.seed,
                    "env_steps": run.checkpoint["env_steps"],
                    "level": float(level),
                    **measured,
                }
            )
    with open(out / "robustness.csv", "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    draw(rows, malfunction, out / "robustness.png")
    return rows


def by_label(rows: Sequence[dict[str, Any]], measure: str) -> dict[str, dict[float, list[float]]]:
    """label -> level -> the runs' values of `measure`."""
    table: dict[str, dict[float, list[float]]] = defaultdict(lambda: defaultdict(list))
    for row in rows:
        table[row["label"]][row["level"]].append(row[measure])
    return table


def draw(rows: Sequence[dict[str, Any]], malfunction: dict[str, Any], path: Path) -> None:
    """Each measure against the level: the mean over runs, shaded between their min and max."""
    from matplotlib.figure import Figure

    figure = Figure(figsize=(13, 3.8), layout="constrained")
    axes = figure.subplots(1, len(MEASURES))
    for axis, measure in zip(axes, MEASURES, strict=True):
        for label, levels in sorted(by_label(rows, measure).items()):
            x = sorted(levels)
            values = [np.asarray(levels[level]) for level in x]
            mean = [v.mean() for v in values]
            axis.plot(x, mean, marker="o", label=f"{label} ({len(values[0])} runs)")
            axis.fill_between(x, [v.min() for v in values], [v.max() for v in values], alpha=0.2)
        axis.set(xlabel=f"{malfunction['kind']} level", title=measure.replace("_", " "))
        axis.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    where = malfunction.get("branch") or ",".join(malfunction.get("motors", []))
    figure.suptitle(f"{malfunction['kind']} on {where}")
    figure.savefig(path, dpi=110)
