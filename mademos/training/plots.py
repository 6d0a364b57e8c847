"""Plots made at the end of a run, from its metrics.csv: the learning curve and, for DEMOS, the
connection-strength grid over training (paper's figure: subplot (i, j) is the influence of
branch i on branch j, C_ij / C_jj)."""

from __future__ import annotations

import csv
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from mademos.algos.demos import connection_column

# Figures are drawn with matplotlib's object API (Figure, savefig) and no pyplot: importing
# this module neither imports matplotlib nor switches a backend, and no window ever opens.


def read_metrics(path: Path) -> dict[str, list[float]]:
    """metrics.csv as columns."""
    with open(path, newline="") as handle:
        rows = list(csv.DictReader(handle))
    return {
        key: [float(r[key]) if r[key] not in ("", "nan") else float("nan") for r in rows]
        for key in (rows[0] if rows else {})
    }


def learning_curve(runs: dict[str, dict[str, list[float]]], path: Path, title: str = "") -> None:
    """Mean episode return and forward velocity against env steps, one line per run."""
    from matplotlib.figure import Figure

    figure = Figure(figsize=(11, 4), layout="constrained")
    ret, vel = figure.subplots(1, 2)
    for label, metrics in runs.items():
        # iterations in which no episode ended have no return: join the others, marked, so
        # that a short run's curve is not a few isolated dots
        steps, returns = np.asarray(metrics["env_steps"]), np.asarray(metrics["episode_return"])
        ended = np.isfinite(returns)
        ret.plot(steps[ended], returns[ended], marker=".", markersize=3, label=label)
        vel.plot(metrics["env_steps"], metrics["forward_velocity"], label=label)
    if runs:
        target = next(iter(runs.values()))["target_velocity"]
        vel.plot(next(iter(runs.values()))["env_steps"], target, "k--", lw=1, label="target")
    ret.set(xlabel="env steps", ylabel="mean episode return", title=title or "learning curve")
    vel.set(xlabel="env steps", ylabel="forward velocity [m/s]", title="forward velocity")
    for axis in (ret, vel):
        axis.grid(alpha=0.3)
        axis.legend()
    figure.savefig(path, dpi=110)


def seed_spread_curves(
    groups: dict[str, list[dict[str, list[float]]]], path: Path, title: str = ""
) -> None:
    """Mean episode return and forward velocity against env steps per group (algorithm) of
    runs (seeds), shaded between their min and max; runs are cut to the shortest."""
    from matplotlib.figure import Figure

    figure = Figure(figsize=(11, 4), layout="constrained")
    axes = figure.subplots(1, 2)
    for label, runs in groups.items():
        length = min(len(m["env_steps"]) for m in runs)
        steps = np.asarray(runs[0]["env_steps"][:length])
        for axis, column in zip(axes, ("episode_return", "forward_velocity"), strict=True):
            values = np.array([m[column][:length] for m in runs])
            # an iteration in which no seed finished an episode has no return: drawn as a gap
            seen = ~np.isnan(values).all(axis=0)
            mean, low, high = (np.full(length, np.nan) for _ in range(3))
            mean[seen] = np.nanmean(values[:, seen], axis=0)
            low[seen], high[seen] = np.nanmin(values[:, seen], 0), np.nanmax(values[:, seen], 0)
            axis.plot(steps, mean, label=f"{label} ({len(runs)} seeds)")
            axis.fill_between(steps, low, high, alpha=0.2)
    for axis, name in zip(axes, ("mean episode return", "forward velocity [m/s]"), strict=True):
        axis.set(xlabel="env steps", title=name)
        axis.grid(alpha=0.3)
        axis.legend(fontsize=8)
    figure.suptitle(title)
    figure.savefig(path, dpi=110)


def connection_grid(
    metrics: dict[str, list[float]], branches: Sequence[str], path: Path, threshold: float
) -> None:
    """Grid of C_ij / C_jj over env steps; diagonal panels are 1 by definition and left empty."""
    n = len(branches)
    from matplotlib.figure import Figure

    figure = Figure(figsize=(2.6 * n, 2.2 * n), layout="constrained")
    axes = figure.subplots(n, n, sharex=True, squeeze=False)
    steps = metrics["env_steps"]
    marker = "o" if len(steps) == 1 else None
    for i, source in enumerate(branches):
        for j, target in enumerate(branches):
            axis = axes[i][j]
            if i == j:
                axis.axis("off")
                axis.text(0.5, 0.5, source, ha="center", va="center", fontsize=10)
                continue
            # a run of one iteration is one point: marked, on an axis that starts at 0 steps
            axis.plot(steps, metrics[connection_column(source, target)], lw=1.2, marker=marker)
            axis.axhline(threshold, color="r", ls="--", lw=0.8)
            axis.set_ylim(bottom=0)
            axis.set_title(f"{source} -> {target}", fontsize=8)
            axis.tick_params(labelsize=7)
    axes[0][-1].set_xlim(0, 1.05 * max(steps))
    figure.suptitle(f"relative connection strength C_ij / C_jj (threshold {threshold})")
    figure.savefig(path, dpi=110)


def branch_matrix(
    axis,
    shown: np.ndarray,
    texts: Sequence[Sequence[str]],
    relative: np.ndarray,
    threshold: float,
    branches: Sequence[str],
    title: str,
    vmax: float = 1.0,
):
    """Draws a branch x branch matrix [b, b] (row i = from, column j = to) with a text per
    cell, red where the connection i -> j (i != j) is under `threshold`; returns the image."""
    image = axis.imshow(shown, cmap="viridis", vmin=0.0, vmax=vmax)
    b = len(branches)
    for i in range(b):
        for j in range(b):
            weak = i != j and relative[i, j] < threshold
            axis.text(j, i, texts[i][j], ha="center", va="center", fontsize=8,
                      color="red" if weak else "white")  # fmt: skip
    axis.set_xticks(range(b), branches, rotation=45, ha="right", fontsize=8)
    axis.set_yticks(range(b), branches, fontsize=8)
    axis.set(xlabel="to branch j", ylabel="from branch i", title=title)
    return image


def decoupling_heatmap(
    relative: np.ndarray,
    mask: np.ndarray,
    membership: np.ndarray,
    branches: Sequence[str],
    threshold: float,
    path: Path,
) -> None:
    """C_ij / C_jj [b, b] before decoupling, and the connections the mask [b, n] keeps after
    (removed ones crossed out: branch i keeps no output on a motor of branch j); `membership`
    [b, n] says which motors are each branch's."""
    from matplotlib.figure import Figure

    kept = ((mask > 0).astype(float) @ (membership > 0).astype(float).T) > 0  # [i, j]
    b = len(branches)
    figure = Figure(figsize=(4.2 * 2 + 1.0, 0.6 * b + 2.6), layout="constrained")
    before, after = figure.subplots(1, 2)
    for axis, title, shown in (
        (before, "before", relative),
        (after, "after", np.where(kept, relative, np.nan)),
    ):
        texts = [
            ["x" if axis is after and not kept[i, j] else f"{relative[i, j]:.2f}" for j in range(b)]
            for i in range(b)
        ]
        vmax = max(1.0, float(relative.max()))
        image = branch_matrix(axis, shown, texts, relative, threshold, branches, title, vmax)
    figure.colorbar(image, ax=[before, after], shrink=0.8, label="C_ij / C_jj")
    figure.suptitle(f"connections below {threshold} (red) are removed")
    figure.savefig(path, dpi=110)
