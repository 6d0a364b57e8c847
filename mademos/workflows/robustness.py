"""`mademos robustness`: the paper's robustness experiment. Runs of one env (several
algorithms and seeds) are evaluated with one broken motor at a range of levels; the result is
a CSV and a plot of return, forward velocity and the upright fraction against the level, one
line per algorithm (DEMOS's decoupled checkpoint as `demos(removal)`), mean and spread over the
runs' seeds.
"""

from __future__ import annotations

import csv
from collections import defaultdict
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from mademos.defaults import EVAL_ROBOTS, EVAL_SEED
from mademos.errors import MademosError
from mademos.loaded_run import load_run
from mademos.training.atomic import atomic_open
from mademos.training.run_dir import DECOUPLED, RunDir
from mademos.workflows import progress
from mademos.workflows.evaluation import evaluate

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
    num_envs: int = EVAL_ROBOTS,
    episodes: int = 1,
    seed: int = EVAL_SEED,
) -> list[dict[str, Any]]:
    """Evaluates every policy of `run_dirs` with `malfunction` (kind, motors or branch) at each
    level; writes OUT/robustness.csv and OUT/robustness.png and returns the rows.

    The CSV is rewritten (atomically) after each evaluation, and a sweep into an OUT that holds
    the same sweep's rows evaluates only the (policy, level) pairs it lacks, so a killed sweep
    goes on where it stopped and adding runs or levels reuses what is measured (a run trained
    further since is measured again)."""
    out = Path(out)
    setting = {
        "kind": malfunction["kind"],
        "broken": malfunction.get("branch") or ",".join(malfunction.get("motors", [])),
        "num_envs": num_envs,
        "episodes": episodes,
        "eval_seed": seed,
    }
    measured = previous_rows(out / "robustness.csv", setting)
    rows = []
    for label, path, checkpoint in policies_of(run_dirs):
        run = load_run(path, checkpoint)
        for level in map(float, levels):
            key = (label, path.name, int(run.checkpoint["env_steps"]), level)
            if key not in measured:
                broken = {**malfunction, "level": level}
                with progress.labelled(f"{label} {path.name} at level {level:g}"):
                    report = evaluate(
                        run, num_envs, seed=seed, episodes=episodes, malfunctions=[broken]
                    )
                measured[key] = {
                    "label": label,
                    "run": path.name,
                    "seed": run.config.runner.seed,
                    "env_steps": run.checkpoint["env_steps"],
                    "level": level,
                    **setting,
                    **report,
                }
                write_rows(out / "robustness.csv", measured.values())
            rows.append(measured[key])
    write_rows(out / "robustness.csv", rows)
    draw(rows, malfunction, out / "robustness.png")
    return rows


TEXT_COLUMNS = ("label", "run", "kind", "broken")
COUNT_COLUMNS = ("seed", "env_steps", "num_envs", "episodes", "eval_seed")


def typed(column: str, value: Any) -> Any:
    """A CSV cell (or a setting) as the type its column holds."""
    if column in TEXT_COLUMNS:
        return value
    return int(float(value)) if column in COUNT_COLUMNS else float(value)


def read_rows(path: Path) -> list[dict[str, Any]]:
    """The rows of a sweep's robustness.csv, typed."""
    with open(path, newline="") as handle:
        return [{k: typed(k, v) for k, v in row.items()} for row in csv.DictReader(handle)]


def previous_rows(path: Path, setting: dict[str, Any]) -> dict[tuple[str, str, int, float], dict]:
    """(label, run, env steps, level) -> row of the sweep already in `path`; refuses one of another
    malfunction or evaluation setting, whose rows this sweep would otherwise overwrite."""
    rows = read_rows(path) if path.is_file() else []
    for row in rows:
        if any(row.get(k) != typed(k, v) for k, v in setting.items()):
            raise MademosError(
                f"{path} holds another sweep ({row.get('kind')} on {row.get('broken')}, "
                f"{row.get('num_envs', 0)} robots x {row.get('episodes', 0)} episodes); "
                "choose another --out"
            )
    return {(row["label"], row["run"], row["env_steps"], row["level"]): row for row in rows}


def write_rows(path: Path, rows: Iterable[dict[str, Any]]) -> None:
    rows = list(rows)
    with atomic_open(path, newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)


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
