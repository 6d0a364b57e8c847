"""`mademos transfer`: a run's branches walking while a task's controller holds an object."""

from __future__ import annotations

import argparse

from mademos.commands import arguments
from mademos.defaults import EVAL_ROBOTS, EVAL_SEED


def add(commands: argparse._SubParsersAction) -> None:
    transferring = commands.add_parser(
        "transfer",
        formatter_class=arguments.DefaultsShown,
        help="a run's branches walk while a task's controller holds an object (move box, ...)",
    )
    arguments.add_run_argument(transferring)
    transferring.add_argument(
        "--task",
        required=True,
        help="a task env: humanoid_move_box, humanoid_move_stick, humanoid_hold_cup (or _flat)",
    )
    arguments.add_checkpoint_argument(transferring)
    transferring.add_argument(
        "--num-envs",
        type=arguments.positive_int,
        default=EVAL_ROBOTS,
        help="robots evaluated together",
    )
    transferring.add_argument(
        "--episodes", type=arguments.positive_int, default=1, help="episodes of all robots"
    )
    transferring.add_argument(
        "--seed", type=int, default=EVAL_SEED, help="episode k resets with SEED + k"
    )
    arguments.add_json_argument(transferring, "a summary")
    transferring.set_defaults(run=run)


def run(args: argparse.Namespace) -> None:
    """Evaluates a run's branches on a task, the task's controller driving the holding arms."""
    from mademos.training.run_dir import RunDir
    from mademos.workflows.transfer import summary_rows, transfer

    result = transfer(
        args.run_dir, args.task, args.checkpoint, args.episodes, args.num_envs, args.seed
    )
    written = RunDir(args.run_dir).transfer_path(args.task, args.checkpoint)
    arguments.print_result(args, result, lambda _: _summary(summary_rows(result), written))


def _summary(rows: list[tuple[str, str]], written) -> str:
    width = max(len(label) for label, _ in rows)
    return "\n".join(
        [f"{label:<{width}}  {value}" for label, value in rows] + [f"written: {written}"]
    )
