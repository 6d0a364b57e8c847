"""`mademos robustness`: a broken motor's level swept over runs."""

from __future__ import annotations

import argparse
import re
from pathlib import Path

from mademos.commands import arguments
from mademos.defaults import EVAL_ROBOTS, EVAL_SEED


def add(commands: argparse._SubParsersAction) -> None:
    robustness = commands.add_parser(
        "robustness",
        formatter_class=arguments.DefaultsShown,
        help="sweep a broken motor's level over runs of one env (CSV and plot)",
    )
    arguments.add_run_argument(robustness, several=True)
    arguments.add_malfunction_arguments(robustness, sweep=True)
    # Python < 3.13 takes `--levels -0.4,0,0.4` for an option, as the list is no plain number
    robustness._negative_number_matcher = re.compile(r"^-\.?\d")
    robustness.add_argument(
        "--num-envs", type=arguments.positive_int, default=EVAL_ROBOTS, help="robots per evaluation"
    )
    robustness.add_argument(
        "--episodes",
        type=arguments.positive_int,
        default=1,
        help="episodes of all robots per level",
    )
    robustness.add_argument(
        "--seed", type=int, default=EVAL_SEED, help="episode k resets with SEED + k"
    )
    robustness.add_argument("--out", required=True, help="directory for robustness.csv/.png")
    robustness.set_defaults(run=run)


def run(args: argparse.Namespace) -> None:
    """Sweeps a malfunction's level over runs of one env; writes a CSV and a plot."""
    from mademos.workflows.robustness import sweep

    rows = sweep(
        args.runs,
        arguments.broken_motors(args),
        args.levels,
        args.out,
        num_envs=args.num_envs,
        episodes=args.episodes,
        seed=args.seed,
    )
    for row in rows:
        print(
            f"{row['label']:<16} {row['run']:<36} level {row['level']:<6g} "
            f"return {row['episode_return']:8.2f}  velocity {row['forward_velocity']:6.3f}  "
            f"upright {row['survival_rate']:.2f}"
        )
    print(f"written: {Path(args.out) / 'robustness.csv'}, {Path(args.out) / 'robustness.png'}")
