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
from mademos.errors import MademosError
from mademos.run import evaluate, load_run
from mademos.training import train_config
from mademos.training.plots import read_metrics, seed_spread_curves
from mademos.training.run_dir import DECOUPLED, RunDir
from mademos.training.trainer import Trainer

MEASURES = ("forward_velocity", "survival_rate", "episode_return")


class Stopped(MademosError):
    """A stop request (Ctrl-C, SIGTERM) ended a run of the comparison early."""


def run_path(out: Path, env: str, algo: str, seed: int) -> Path:
    return out / f"{Path(env).stem}-{algo}-s{seed}"


def output_path(out: Path, env: str, name: str) -> Path:
    """OUT/<env>-NAME: the comparison's files, named by env so that the comparisons of several
    envs share one run directory."""
    return out / f"{Path(env).stem}-{name}"


def train_missing(
    env: str,
    algos: Sequence[str],
    seeds: Sequence[int],
    out: Path,
    flags: dict[str, Any] | None = None,
    assignments: dict[str, Any] | None = None,
) -> list[Path]:
    """Trains every (algo, seed) run of `env` that has not finished: a stopped one is resumed,
    a missing one started with the resolved config (`flags` and `assignments` as for `mademos
    train`). Returns the run directories."""
    paths = []
    for algo in algos:
        for seed in seeds:
            path = run_path(out, env, algo, seed)
            paths.append(path)
            files = RunDir(path)
            if files.plot_path("learning_curve.png").is_file():
                continue  # finished
            if files.has_checkpoint():
                config = train_config.from_record(files.read_config(), str(files.config_path))
                trainer = Trainer(config, path, resume=True)
            else:
                run_flags = {**(flags or {}), "runner.seed": seed}
                config = train_config.resolve(algo, env, flags=run_flags, assignments=assignments)
                trainer = Trainer(config, path)
            try:
                trainer.train()
            finally:
                trainer.close()
            if trainer.stopped:
                raise Stopped(f"stopped during {path}; run the same compare again to go on")
    return paths


def evaluations(paths: Sequence[Path], num_envs: int, episodes: int) -> list[dict[str, Any]]:
    """The deterministic evaluation of every run's last (and decoupled) checkpoint."""
    rows = []
    for path in paths:
        for checkpoint in ("last", DECOUPLED):
            if checkpoint == DECOUPLED and not RunDir(path).checkpoint(DECOUPLED).is_file():
                continue
            run = load_run(path, checkpoint)
            label = run.config.algo + ("(removal)" if checkpoint == DECOUPLED else "")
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


def table(rows: Sequence[dict[str, Any]]) -> str:
    """Markdown: per label, the mean and standard deviation over seeds of each measure."""
    grouped = by_label(rows)
    lines = [
        "| policy | seeds | env steps | forward velocity [m/s] | upright | return |",
        "|---|---|---|---|---|---|",
    ]
    for label, group in grouped.items():
        cells = []
        for measure in MEASURES:
            values = np.array([r[measure] for r in group])
            cells.append(f"{values.mean():.3f} ± {values.std():.3f}")
        seeds = ",".join(str(r["seed"]) for r in group)
        steps = f"{min(r['env_steps'] for r in group) / 1e6:.1f}M"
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


def compare(
    env: str,
    algos: Sequence[str],
    seeds: Sequence[int],
    out: str | Path,
    flags: dict[str, Any] | None = None,
    assignments: dict[str, Any] | None = None,
    num_envs: int = EVAL_ROBOTS,
    episodes: int = 1,
) -> str:
    """Trains what is missing, then writes OUT/<env>-learning_curves.png,
    OUT/<env>-comparison.md and OUT/<env>-comparison.json; returns the markdown table."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    paths = train_missing(env, algos, seeds, out, flags, assignments)
    curves: dict[str, list[dict[str, list[float]]]] = defaultdict(list)
    for path in paths:
        curves[RunDir(path).read_config()["algo"]].append(read_metrics(RunDir(path).metrics_path))
    title = f"{env}, seeds {list(seeds)}"
    seed_spread_curves(curves, output_path(out, env, "learning_curves.png"), title=title)
    rows = evaluations(paths, num_envs, episodes)
    markdown = table(rows) + "\nReturn by reward term (mean over seeds):\n\n" + term_table(rows)
    output_path(out, env, "comparison.md").write_text(markdown)
    output_path(out, env, "comparison.json").write_text(json.dumps(rows, indent=2))
    return markdown
