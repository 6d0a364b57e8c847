"""Summarizes `mademos robustness` sweeps as docs/results/claim-4.md's tables and one figure
(the paper's robustness figure: one panel per broken motor and malfunction).

    python benchmarks/robustness_report.py SWEEP_DIR [SWEEP_DIR ...] [--figure FILE]

Each SWEEP_DIR holds a robustness.csv. A policy's return at each level is given relative to
its own unbroken return: the level-0 row of the noise sweep of the same motor (noise of std 0
is no malfunction), found in a SWEEP_DIR whose name differs only in `noise` for `stuck`. The
tables give the mean over the runs' seeds ± the half-width of its 95% confidence interval
(Student's t with runs - 1 degrees of freedom; the mean alone for one run), then the mean
forward velocity relative to the unbroken policy's and the survival rate (robots upright at the
episode's end).
"""

from __future__ import annotations

import argparse
from collections import defaultdict
from pathlib import Path

import numpy as np

from mademos.workflows.compare import seeds_ci95
from mademos.workflows.robustness import read_rows


def read_sweep(path: Path) -> list[dict]:
    return read_rows(path / "robustness.csv")


def unbroken(path: Path) -> dict[tuple[str, str], dict]:
    """(label, run) -> the row without malfunction: the noise sweep's level 0."""
    noise = path.with_name(path.name.replace("-stuck-", "-noise-"))
    if not (noise / "robustness.csv").is_file():
        return {}
    return {(r["label"], r["run"]): r for r in read_sweep(noise) if r["level"] == 0.0}


def relative_table(path: Path) -> tuple[list[float], dict[str, dict[float, dict[str, list]]]]:
    """The sweep's levels and label -> level -> {relative return and velocity, survival} over
    its runs."""
    rows, bases = read_sweep(path), unbroken(path)
    table: dict[str, dict[float, dict[str, list]]] = defaultdict(
        lambda: defaultdict(lambda: defaultdict(list))
    )
    for row in rows:
        cell = table[row["label"]][row["level"]]
        if base := bases.get((row["label"], row["run"])):
            cell["relative"].append(row["episode_return"] / base["episode_return"])
            cell["velocity"].append(row["forward_velocity"] / base["forward_velocity"])
        cell["survival"].append(row["survival_rate"])
    return sorted({r["level"] for r in rows}), table


def spread(values: list[float]) -> str:
    """Mean ± the 95% confidence half-width over runs, in percent; the mean alone for one run."""
    if not values:
        return "-"
    v = np.asarray(values) * 100
    return f"{v.mean():.0f} ± {seeds_ci95(v):.0f}" if len(v) > 1 else f"{v[0]:.0f}"


def mean(values: list[float]) -> str:
    return f"{100 * np.mean(values):.0f}" if values else "-"


def markdown(path: Path) -> str:
    levels, table = relative_table(path)
    seeds = {label: len(table[label][levels[0]]["survival"]) for label in table}
    lines = [
        f"`{path.name}`: return relative to the unbroken policy's, % (mean ± 95% confidence"
        " half-width over runs, Student's t); forward velocity relative to the unbroken"
        " policy's, %; upright at the end, %",
        "",
        "| policy (runs) | " + " | ".join(f"{level:g}" for level in levels) + " |",
        "|---|" + "---|" * len(levels),
    ]
    for label in sorted(table):
        cells = [
            f"{spread(cell['relative'])} · v {mean(cell['velocity'])} · up {mean(cell['survival'])}"
            for cell in (table[label][level] for level in levels)
        ]
        lines.append(f"| {label} ({seeds[label]}) | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def draw(paths: list[Path], figure_path: Path) -> None:
    """One panel per sweep: relative return against level, mean over runs, min-max shaded; one
    y axis for all, so that a broken arm and a broken leg compare at a glance."""
    from matplotlib.figure import Figure

    columns = min(len(paths), 4)
    rows = -(-len(paths) // columns)
    figure = Figure(figsize=(4 * columns, 3.3 * rows), layout="constrained")
    axes = figure.subplots(rows, columns, squeeze=False, sharey=True).ravel()
    sweeps = [(path, *relative_table(path)) for path in paths]
    # one colour per policy in every panel, whichever policies a sweep has
    labels = sorted({label for _, _, table in sweeps for label in table})
    colors = {label: f"C{i}" for i, label in enumerate(labels)}
    for axis, (path, levels, table) in zip(axes, sweeps, strict=False):
        for label in sorted(table):
            values = [np.asarray(table[label][level]["relative"]) for level in levels]
            if any(len(v) == 0 for v in values):
                continue
            color = colors[label]
            axis.plot(levels, [v.mean() for v in values], marker="o", label=label, color=color)
            axis.fill_between(
                levels,
                [v.min() for v in values],
                [v.max() for v in values],
                alpha=0.15,
                color=color,
            )
        axis.set(title=path.name, xlabel="level", ylabel="return / unbroken return")
        axis.grid(alpha=0.3)
        axis.legend(fontsize=7)
    for axis in axes[len(paths) :]:
        axis.set_visible(False)
    figure.savefig(figure_path, dpi=110)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("sweeps", nargs="+", type=Path, help="directories with robustness.csv")
    parser.add_argument("--figure", type=Path, help="the figure to write")
    args = parser.parse_args()
    for path in args.sweeps:
        print(markdown(path), end="\n\n")
    if args.figure:
        draw(args.sweeps, args.figure)
        print(f"written: {args.figure}")


if __name__ == "__main__":
    main()
