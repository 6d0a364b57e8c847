"""`mademos compare`: the algorithms on one env over seeds. Trains the runs that are missing
into one directory (reusing finished ones, resuming stopped ones), then draws the learning
curves with their mean and spread over seeds and tabulates each policy's deterministic
evaluation (DEMOS's decoupled checkpoint, where there is one, as `demos(removal)`).

Runs are named `OUT/<env>-<algo>-s<seed>`, as benchmarks/decoupling_runs.sh names them, so a
later `compare`, `decouple` or `robustness` reads the same runs.
"""

from __future__ import annotations

import json
from collections import defaultdict
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from mademos.defaults import EVAL_ROBOTS
from mademos.loaded_run import load_run
from mademos.training import train_config
from mademos.training.plots import read_metrics, seed_spread_curves
from mademos.training.run_dir import DECOUPLED, RunDir
from mademos.workflows import progress
from mademos.workflows.evaluation import evaluate
from mademos.workflows.launchers import PlannedRun, launch

MEASURES = ("forward_velocity", "survival_rate", "episode_return")


def run_path(out: Path, env: str, algo: str, seed: int) -> Path:
    return out / f"{Path(env).stem}-{algo}-s{seed}"


def output_path(out: Path, env: str, name: str) -> Path:
    """OUT/<env>-NAME: the comparison's files, named by env so that the comparisons of several
    envs share one run directory."""
    return out / f"{Path(env).stem}-{name}"


def planned_runs(
    env: str,
    algos: Sequence[str],
    seeds: Sequence[int],
    out: Path,
    flags: dict[str, Any] | None = None,
    assignments: dict[str, Any] | None = None,
) -> list[PlannedRun]:
    """Every (algo, seed) run of `env` in `out`, each with its config resolved (`flags` and
    `assignments` as for `mademos train`) and so checked before any training starts."""
    return [
        PlannedRun(
            run_path(out, env, algo, seed),
            train_config.resolve(
                algo, env, flags={**(flags or {}), "runner.seed": seed}, assignments=assignments
            ),
        )
        for algo in algos
        for seed in seeds
    ]


def evaluations(paths: Sequence[Path], num_envs: int, episodes: int) -> list[dict[str, Any]]:
    """The deterministic evaluation of every run's last (and decoupled) checkpoint."""
    rows = []
    for path in paths:
        for checkpoint in ("last", DECOUPLED):
            if checkpoint == DECOUPLED and not RunDir(path).checkpoint(DECOUPLED).is_file():
                continue
            run = load_run(path, checkpoint)
            label = run.config.algo + ("(removal)" if checkpoint == DECOUPLED else "")
            with progress.labelled(f"evaluating {path.name} ({checkpoint})"):
                measured = evaluate(run, num_envs, episodes=episodes, by_term=True)
            rows.append(
                {
                    "label": label,
                    "run": path.name,
                    "seed": run.config.runner.seed,
                    "env_steps": run.checkpoint["env_steps"],
                    **measured,
                }
            )
    return rows


def by_label(rows: Sequence[dict[str, Any]]) -> dict[str, list[dict[str, Any]]]:
    """The evaluation rows grouped by policy label, in their order."""
    grouped: dict[str, list[dict[str, Any]]] = defaultdict(list)
    for row in rows:
        grouped[row["label"]].append(row)
    return grouped


# Student's t at 0.975 for 1..30 degrees of freedom (then the normal's 1.96)
T_975 = (12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179,
         2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064,
         2.060, 2.056, 2.052, 2.048, 2.045, 2.042)  # fmt: skip


def seeds_ci95(values: np.ndarray) -> float:
    """Half-width of the 95% confidence interval of the mean of per-seed values [S] (Student's
    t with S - 1 degrees of freedom; NaN for one seed)."""
    count = len(values)
    if count < 2:
        return float("nan")
    t = T_975[count - 2] if count - 1 <= len(T_975) else 1.96
    return float(t * np.std(values, ddof=1) / np.sqrt(count))


def table(rows: Sequence[dict[str, Any]]) -> str:
    """Markdown: per label, the mean over seeds of each measure and the 95% confidence
    half-width of that mean (Student's t over the seeds; none for one seed)."""
    grouped = by_label(rows)
    lines = [
        "| policy | seeds | env steps | forward velocity [m/s] | upright | return |",
        "|---|---|---|---|---|---|",
    ]
    for label, group in grouped.items():
        cells = []
        for measure in MEASURES:
            values = np.array([r[measure] for r in group])
            spread = seeds_ci95(values)
            cells.append(f"{values.mean():.3f}" + ("" if np.isnan(spread) else f" ± {spread:.3f}"))
        seeds = ",".join(str(r["seed"]) for r in group)
        steps = steps_said(min(r["env_steps"] for r in group))
        lines.append(f"| {label} | {seeds} | {steps} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def term_table(rows: Sequence[dict[str, Any]]) -> str:
    """Markdown: per label (columns) the mean over seeds of each reward term's return (rows),
    to see where the returns differ."""
    grouped = by_label(rows)
    terms = [key for key in rows[0] if key.startswith("return_")]
    lines = [
        "| reward term | " + " | ".join(grouped) + " |",
        "|---|" + "---|" * len(grouped),
    ]
    for key in terms:
        means = [np.mean([r[key] for r in group]) for group in grouped.values()]
        lines.append(
            f"| {key.removeprefix('return_')} | " + " | ".join(f"{m:.3f}" for m in means) + " |"
        )
    return "\n".join(lines) + "\n"


def steps_said(steps: int) -> str:
    """Env steps for a table: 20.0M, 350k, or the number itself below a thousand."""
    if steps >= 1_000_000:
        return f"{steps / 1e6:.1f}M"
    return f"{steps / 1e3:.0f}k" if steps >= 1000 else str(steps)


def compare(
    env: str,
    algos: Sequence[str],
    seeds: Sequence[int],
    out: str | Path,
    flags: dict[str, Any] | None = None,
    assignments: dict[str, Any] | None = None,
    num_envs: int = EVAL_ROBOTS,
    episodes: int = 1,
    launcher: str = "serial",
    address: str | None = None,
) -> str:
    """Trains what is missing (a stopped run resumes; `launcher`: `serial` or `ray`, with
    `address` a Ray cluster's), then writes OUT/<env>-learning_curves.png,
    OUT/<env>-comparison.md and OUT/<env>-comparison.json; returns the markdown table."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    runs = planned_runs(env, algos, seeds, out, flags, assignments)
    launch(runs, launcher, address)
    paths = [run.path for run in runs]
    curves: dict[str, list[dict[str, list[float]]]] = defaultdict(list)
    for path in paths:
        curves[RunDir(path).read_config()["algo"]].append(read_metrics(RunDir(path).metrics_path))
    title = f"{env}, seeds {list(seeds)}"
    seed_spread_curves(curves, output_path(out, env, "learning_curves.png"), title=title)
    rows = evaluations(paths, num_envs, episodes)
    markdown = (
        "Mean over seeds ± the 95% confidence half-width of that mean (Student's t).\n\n"
        + table(rows)
        + "\nReturn by reward term (mean over seeds):\n\n"
        + term_table(rows)
    )
    output_path(out, env, "comparison.md").write_text(markdown)
    output_path(out, env, "comparison.json").write_text(json.dumps(rows, indent=2))
    return markdown
