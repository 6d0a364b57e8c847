"""Summarizes the runs of benchmarks/decoupling_runs.sh as the tables of docs/results/claim-2.md
and claim-3.md ("The paper's rule on three seeds of each robot"), and draws the mean
C_ij / C_jj of each env over its seeds.

    python benchmarks/decoupling_report.py RUNS_DIR [--figures docs/figures]

For each env with finished runs: the seeds and step budgets, the relative connection strength
C_ij / C_jj (mean and standard deviation over seeds) from `mademos decouple`'s fresh
deterministic rollouts, what eta removes in each seed, the independent subsets, and the
deterministic evaluation of the last and the decoupled checkpoint (64 robots, one episode,
95% confidence half-widths over robots).
"""

from __future__ import annotations

import argparse
import csv
import json
from collections import defaultdict
from pathlib import Path

import numpy as np

from mademos.training.plots import branch_matrix


def read_runs(runs: Path) -> dict[str, list[dict]]:
    """env -> the finished, decoupled and evaluated runs, by seed."""
    found: dict[str, list[dict]] = defaultdict(list)
    for run in sorted(runs.glob("*-demos-s*")):
        paths = [
            run / name for name in ("decoupling.json", "eval_last.json", "eval_decoupled.json")
        ]
        if not all(p.is_file() for p in paths):
            continue
        decoupling, last, decoupled = (json.loads(p.read_text()) for p in paths)
        env, seed = run.name.rsplit("-demos-s", 1)
        found[env].append(
            {"seed": int(seed), "decoupling": decoupling, "last": last, "decoupled": decoupled}
        )
    return found


def cost_minutes(runs: Path) -> dict[str, float]:
    """run name -> training minutes: collecting and updating summed over its iterations
    (metrics.csv), so that resumes count once and start-up and checkpoints do not. Runs that
    shared the cores with other work read longer than they would alone."""
    costs: dict[str, float] = {}
    for metrics in runs.glob("*-demos-s*/metrics.csv"):
        with metrics.open() as f:
            rows = list(csv.DictReader(f))
        costs[metrics.parent.name] = (
            sum(float(r["collect_s"]) + float(r["update_s"]) for r in rows) / 60
        )
    return costs


def evaluation_row(report: dict) -> str:
    return (
        f"{report['forward_velocity']:.3f} ± {report['forward_velocity_ci95']:.3f} | "
        f"{report['survival_rate']:.2f} ± {report['survival_rate_ci95']:.2f} | "
        f"{report['episode_return']:.2f} ± {report['episode_return_ci95']:.2f}"
    )


def report_env(env: str, runs: list[dict], costs: dict[str, float], figures: Path | None) -> str:
    branches = runs[0]["decoupling"]["branches"]
    relative = np.array([r["decoupling"]["relative_strength"] for r in runs])  # [seeds, b, b]
    mean, spread = relative.mean(axis=0), relative.std(axis=0)
    eta = runs[0]["decoupling"]["eta"]
    lines = [f"### `{env}`", ""]
    seeds = [
        f"{r['seed']} ({r['last']['env_steps'] / 1e6:.1f}M steps, "
        f"{costs.get(env + '-demos-s' + str(r['seed']), float('nan')):.1f} min)"
        for r in runs
    ]
    lines.append("Seeds " + ", ".join(seeds) + ".")
    lines += [
        "",
        f"C_ij / C_jj, mean ± std over {len(runs)} seeds (row i = from, column j = to):",
        "",
    ]
    lines.append("| from \\ to | " + " | ".join(branches) + " |")
    lines.append("|---" * (len(branches) + 1) + "|")
    for i, source in enumerate(branches):
        cells = [
            "1" if i == j else f"{mean[i, j]:.3f} ± {spread[i, j]:.3f}"
            for j in range(len(branches))
        ]
        lines.append(f"| {source} | " + " | ".join(cells) + " |")
    lines += ["", f"At eta = {eta}:", ""]
    lines.append("| seed | removed (i -> j) | subsets |")
    lines.append("|---|---|---|")
    for r in runs:
        removed = ", ".join(f"{a}->{b}" for a, b in r["decoupling"]["removed"]) or "none"
        subsets = " ".join("{" + ", ".join(s) + "}" for s in r["decoupling"]["subsets"])
        lines.append(f"| {r['seed']} | {removed} | {subsets} |")
    lines += ["", "Deterministic evaluation, 64 robots, one 20 s episode:", ""]
    lines.append("| seed | checkpoint | velocity [m/s] | upright | return |")
    lines.append("|---|---|---|---|---|")
    for r in runs:
        for name in ("last", "decoupled"):
            lines.append(f"| {r['seed']} | {name} | {evaluation_row(r[name])} |")
    if figures is not None:
        path = figures / f"{env}_decoupling.png"
        draw_mean(mean, spread, branches, eta, f"{env}: C_ij / C_jj over {len(runs)} seeds", path)
        lines += ["", f"![{env} connection strengths](figures/{path.name})"]
    return "\n".join(lines) + "\n"


def draw_mean(
    mean: np.ndarray, spread: np.ndarray, branches: list[str], eta: float, title: str, path: Path
) -> None:
    from matplotlib.figure import Figure

    b = len(branches)
    figure = Figure(figsize=(0.9 * b + 2.5, 0.8 * b + 1.6), layout="constrained")
    axis = figure.subplots()
    texts = [[f"{mean[i, j]:.2f}\n±{spread[i, j]:.2f}" for j in range(b)] for i in range(b)]
    image = branch_matrix(axis, mean, texts, mean, eta, branches, title)
    figure.colorbar(image, ax=axis, shrink=0.8)
    figure.savefig(path, dpi=110)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", type=Path)
    parser.add_argument("--figures", type=Path, help="write one heatmap per env here")
    args = parser.parse_args()
    costs = cost_minutes(args.runs)
    for env, runs in sorted(read_runs(args.runs).items()):
        print(report_env(env, sorted(runs, key=lambda r: r["seed"]), costs, args.figures))


if __name__ == "__main__":
    main()
