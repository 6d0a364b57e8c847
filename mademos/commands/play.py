"""`mademos play`: watch a policy walk, live or as a video."""

from __future__ import annotations

import argparse

from mademos.commands import arguments
from mademos.defaults import EVAL_SEED


def add(commands: argparse._SubParsersAction) -> None:
    playing = commands.add_parser(
        "play",
        formatter_class=arguments.DefaultsShown,
        help="watch a policy walk: a live viewer where a display exists, else a video file",
    )
    playing.add_argument(
        "target",
        help="a run directory, pretrained:NAME or the NAME of a shipped policy "
        "(e.g. humanoid_terrain)",
    )
    arguments.add_checkpoint_argument(playing)
    playing.add_argument(
        "--out", help="write a video (FILE.gif or FILE.mp4) instead of opening a viewer"
    )
    playing.add_argument(
        "--seconds",
        type=float,
        help="how long (default: until the viewer closes; a video 10 s)",
    )
    playing.add_argument("--seed", type=int, default=EVAL_SEED, help="the episode's seed")
    playing.set_defaults(run=run)


def run(args: argparse.Namespace) -> None:
    """Opens a viewer, or writes a video and says where."""
    from mademos.workflows.play import play

    written = play(args.target, args.checkpoint, args.out, args.seconds, args.seed)
    if written is not None:
        print(f"wrote {written.resolve()}")
