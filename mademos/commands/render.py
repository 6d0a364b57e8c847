"""`mademos render`: a video of a run's policy."""

from __future__ import annotations

import argparse

from mademos.commands import arguments
from mademos.defaults import EVAL_SEED


def add(commands: argparse._SubParsersAction) -> None:
    rendering = commands.add_parser(
        "render",
        formatter_class=arguments.DefaultsShown,
        help="a video of a run's policy, one camera per robot (GIF or mp4)",
    )
    arguments.add_run_argument(rendering)
    rendering.add_argument("--out", required=True, help="FILE.gif or FILE.mp4")
    arguments.add_checkpoint_argument(rendering)
    rendering.add_argument("--seconds", type=float, default=10.0, help="length of the video")
    rendering.add_argument(
        "--fps", type=arguments.positive_int, default=25, help="frames per second"
    )
    rendering.add_argument("--seed", type=int, default=EVAL_SEED, help="the first episode's seed")
    rendering.add_argument(
        "--task", help="carry a task's object (humanoid_move_box, ...), as `transfer` does"
    )
    rendering.add_argument(
        "--robots",
        type=arguments.positive_int,
        default=1,
        help="robots shown, each its own camera, tiled",
    )
    rendering.add_argument(
        "--no-overlay", action="store_true", help="leave out the velocity and command text"
    )
    arguments.add_malfunction_arguments(rendering)
    rendering.set_defaults(run=run)


def run(args: argparse.Namespace) -> None:
    """Writes a video of a run's policy on one robot."""
    from mademos.workflows.video import render_run

    frames = render_run(
        args.run_dir,
        args.out,
        args.checkpoint,
        args.seconds,
        args.fps,
        args.seed,
        args.task,
        args.robots,
        not args.no_overlay,
        **arguments.malfunction_overrides(args),
    )
    print(f"{args.out}: {frames} frames")
