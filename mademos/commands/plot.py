"""`mademos plot`: learning curves of several runs on the same axes."""

from __future__ import annotations

import argparse
from pathlib import Path

from mademos.commands import arguments
from mademos.errors import MademosError


def add(commands: argparse._SubParsersAction) -> None:
    plot = commands.add_parser(
        "plot",
        formatter_class=arguments.DefaultsShown,
        help="learning curves of several runs on the same axes",
    )
    plot.add_argument("runs", nargs="+", help="run directories")
    plot.add_argument("--out", default="learning_curves.png", help="image file to write")
    plot.add_argument("--title", default="", help="figure title")
    plot.set_defaults(run=run)


def run(args: argparse.Namespace) -> None:
    """Learning curves of several runs on the same axes."""
    from mademos.training.plots import learning_curve, read_metrics
    from mademos.training.run_dir import RunDir

    runs = {}
    for run_dir in map(RunDir, args.runs):
        run_dir.require("plot")
        if not run_dir.metrics_path.is_file():
            raise MademosError(f"plot {run_dir.path}: no metrics.csv yet")
        label = f"{run_dir.read_config().get('algo')} ({run_dir.path.name})"
        runs[label] = read_metrics(run_dir.metrics_path)
    learning_curve(runs, Path(args.out), title=args.title)
    print(args.out)
