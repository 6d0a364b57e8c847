"""`mademos eval`: a run's deterministic policy evaluated."""

from __future__ import annotations

import argparse
from pathlib import Path

from mademos.commands import arguments
from mademos.defaults import EVAL_ROBOTS, EVAL_SEED


def add(commands: argparse._SubParsersAction) -> None:
    evaluation = commands.add_parser(
        "eval",
        formatter_class=arguments.DefaultsShown,
        help="evaluate a run's deterministic policy (velocity, upright, return)",
    )
    arguments.add_run_argument(evaluation)
    arguments.add_checkpoint_argument(evaluation)
    evaluation.add_argument(
        "--num-envs",
        type=arguments.positive_int,
        default=EVAL_ROBOTS,
        help="robots evaluated together",
    )
    evaluation.add_argument(
        "--seed", type=int, default=EVAL_SEED, help="episode k resets with SEED + k"
    )
    evaluation.add_argument(
        "--terrain-level",
        type=int,
        metavar="ROW",
        help="start every robot on this terrain row (default: the curriculum's starting rows)",
    )
    evaluation.add_argument(
        "--episodes", type=arguments.positive_int, default=1, help="episodes of all robots"
    )
    arguments.add_malfunction_arguments(evaluation)
    evaluation.add_argument(
        "--by-term", action="store_true", help="also the return of each reward term"
    )
    arguments.add_json_argument(evaluation, "one line")
    evaluation.set_defaults(run=run)


def run(args: argparse.Namespace) -> None:
    """Evaluates a run's deterministic policy for --episodes episodes of all robots."""
    from mademos.loaded_run import load_run
    from mademos.workflows import progress
    from mademos.workflows.evaluation import evaluate

    run = load_run(args.run_dir, args.checkpoint)
    broken = arguments.malfunction_overrides(args)
    with progress.labelled(f"eval {Path(args.run_dir).name} ({args.checkpoint})"):
        measured = evaluate(
            run,
            num_envs=args.num_envs,
            seed=args.seed,
            terrain_level=args.terrain_level,
            episodes=args.episodes,
            by_term=args.by_term,
            **broken,
        )
    result = {
        "env": run.config.env_name,
        "algo": run.config.algo,
        "checkpoint": args.checkpoint,
        "num_envs": args.num_envs,
        "episodes": args.episodes,
        "seed": args.seed,
        "terrain_level": args.terrain_level,
        "malfunction": broken["malfunctions"][0] if broken else None,
        **measured,
        **run.checkpoint,
    }
    arguments.print_result(args, result, _one_line)


def _one_line(result: dict) -> str:
    return "  ".join(
        f"{k}={v:.4g}" if isinstance(v, float) else f"{k}={v}" for k, v in result.items()
    )
