"""`mademos compare`: algorithms x seeds trained on one env; curves and a table."""

from __future__ import annotations

import argparse
from pathlib import Path

from mademos.algos.names import NAMES
from mademos.commands import arguments
from mademos.defaults import EVAL_ROBOTS
from mademos.errors import MademosError


def add(commands: argparse._SubParsersAction) -> None:
    comparison = commands.add_parser(
        "compare",
        formatter_class=arguments.DefaultsShown,
        help="train algorithms x seeds on one env (reusing runs); curves and a table",
    )
    comparison.add_argument("--env", required=True, help="a registered env")
    comparison.add_argument(
        "--algos",
        type=arguments.name_list(NAMES),
        default=list(NAMES),
        metavar="A,B,...",
        help="algorithms compared",
    )
    comparison.add_argument(
        "--seeds",
        type=arguments.number_list(int),
        default=[0, 1, 2],
        metavar="0,1,2",
        help="seeds of each",
    )
    comparison.add_argument(
        "--steps", type=arguments.positive_int, help="env steps per run (default: the config's)"
    )
    comparison.add_argument(
        "--num-envs",
        type=arguments.positive_int,
        help="robots per training run (default: the config's)",
    )
    comparison.add_argument(
        "--eval-envs",
        type=arguments.positive_int,
        default=EVAL_ROBOTS,
        help="robots per evaluation",
    )
    comparison.add_argument(
        "--episodes",
        type=arguments.positive_int,
        default=1,
        help="evaluation episodes of all robots",
    )
    comparison.add_argument("--out", required=True, help="the runs' directory (reused)")
    comparison.add_argument(
        "--launcher",
        choices=["serial", "ray"],
        default="serial",
        help="serial: the runs one after another here; ray: each run a Ray task, on a local "
        "Ray instance or the cluster at --address (pip install 'mademos[ray]')",
    )
    comparison.add_argument(
        "--address",
        help="the Ray cluster to join, e.g. auto or ray://HEAD:10001 (default: start a local "
        "instance); --out must be on a path every node sees",
    )
    arguments.add_set_argument(comparison)
    comparison.set_defaults(run=run)


def run(args: argparse.Namespace) -> None:
    """Trains the missing runs of algorithms x seeds on one env; curves and a table."""
    from mademos.config import parse_assignment

    if args.address is not None and args.launcher != "ray":
        raise MademosError("--address is the Ray cluster's: it needs --launcher ray")
    from mademos.workflows.compare import compare, output_path

    assignments = dict(parse_assignment(text) for text in args.set)
    flags = {"runner.total_steps": args.steps, "runner.num_envs": args.num_envs}
    markdown = compare(
        args.env,
        args.algos,
        args.seeds,
        args.out,
        flags={k: v for k, v in flags.items() if v is not None},
        assignments=assignments,
        num_envs=args.eval_envs,
        episodes=args.episodes,
        launcher=args.launcher,
        address=args.address,
    )
    print(markdown, end="")
    table, curves = (
        output_path(Path(args.out), args.env, n) for n in ("comparison.md", "learning_curves.png")
    )
    print(f"written: {table}, {curves}")
