"""What several commands share: argument groups (what to train, `--set`, the checkpoint, a broken
motor), argparse types for lists, and the help formatter that shows every default."""

from __future__ import annotations

import argparse
import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

from mademos.algos.names import DEFAULT_ALGO, NAMES, SUMMARIES
from mademos.defaults import DEFAULT_ENV, TRAIN_ROBOTS, TRAIN_STEPS
from mademos.errors import MademosError


class DefaultsShown(argparse.HelpFormatter):
    """Help that ends with the default of every option that has one (and does not say it)."""

    def _get_help_string(self, action: argparse.Action) -> str:
        text = action.help or ""
        default = action.default
        if default in (None, False, [], "", argparse.SUPPRESS) or "default" in text:
            return text
        shown = ",".join(map(str, default)) if isinstance(default, list) else default
        return f"{text} (default: {shown})"


def add_json_argument(parser: argparse.ArgumentParser, instead_of: str = "a table") -> None:
    parser.add_argument("--json", action="store_true", help=f"print JSON instead of {instead_of}")


def print_result(args: argparse.Namespace, result: Any, as_text: Callable[[Any], str]) -> None:
    """Prints a command's `result`: indented JSON with `--json`, else `as_text(result)`."""
    print(json.dumps(result, indent=2) if args.json else as_text(result))


RUN_HELP = "a run directory (what mademos train wrote), or pretrained:NAME (a shipped policy)"


def run_path(text: str) -> str:
    """argparse type: a run directory, or `pretrained:NAME` as its copy in the cache."""
    from mademos import pretrained

    try:
        return str(pretrained.run_dir(text))
    except MademosError as err:
        raise argparse.ArgumentTypeError(str(err)) from None


def add_run_argument(parser: argparse.ArgumentParser, several: bool = False) -> None:
    """The positional run (`run_dir`), or with `several` the runs (`runs`)."""
    if several:
        parser.add_argument("runs", nargs="+", type=run_path, help=f"one or more: {RUN_HELP}")
    else:
        parser.add_argument("run_dir", type=run_path, help=RUN_HELP)


def add_set_argument(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="override one training config value, e.g. ppo.learning_rate=1e-3 (repeatable)",
    )


def add_checkpoint_argument(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--checkpoint",
        default="last",
        help="last, an iteration number, or decoupled (after mademos decouple)",
    )


def add_malfunction_arguments(parser: argparse.ArgumentParser, sweep: bool = False) -> None:
    """A broken motor during evaluation: `--malfunction KIND --motor A,B | --branch NAME`
    and `--level X` (or, for a sweep, `--levels X,Y,...`)."""
    parser.add_argument(
        "--malfunction",
        choices=["noise", "stuck"],
        required=sweep,
        help="noise: Gaussian noise of std LEVEL on the motors' observed position and velocity; "
        "stuck: the motors held at LEVEL rad from their standing pose",
    )
    parser.add_argument("--motor", metavar="JOINT[,JOINT...]", help="the broken motors")
    parser.add_argument("--branch", metavar="NAME", help="or every motor of this branch")
    if sweep:
        parser.add_argument(
            "--levels",
            type=number_list(float),
            required=True,
            metavar="X,Y,...",
            help="the levels swept: noise stds, or stuck offsets [rad]",
        )
    else:
        parser.add_argument(
            "--level", type=float, help="the noise's std, or the stuck offset [rad]"
        )


def add_run_arguments(parser: argparse.ArgumentParser) -> None:
    """What to train: the arguments `train` and `config` share."""
    parser.add_argument(
        "--algo",
        choices=NAMES,
        help="; ".join(SUMMARIES.values()) + f" (default: {DEFAULT_ALGO})",
    )
    parser.add_argument(
        "--env",
        help=f"a registered env (default: {DEFAULT_ENV}; with --urdf: terrain, the default "
        "terrain env)",
    )
    parser.add_argument(
        "--urdf",
        metavar="PATH",
        help="train this robot instead of the env's own (its gait, feet and contact links are "
        "dropped: they name the other robot's joints)",
    )
    parser.add_argument(
        "--num-envs",
        type=positive_int,
        help=f"robots simulated together (default: the config's, {TRAIN_ROBOTS})",
    )
    parser.add_argument(
        "--steps",
        type=positive_int,
        help="total environment steps, rounded up to whole iterations (default: the "
        f"config's, {TRAIN_STEPS:,} unless the env's file asks for more)",
    )
    parser.add_argument(
        "--seed", type=int, help="seeds the env, torch and minibatch order (default: 0)"
    )
    parser.add_argument(
        "--config", help="a YAML file of config values (what `mademos config` prints)"
    )
    add_set_argument(parser)


def run_flags(args: argparse.Namespace) -> dict:
    """The config values the flags give (None: not given)."""
    flags = {
        "runner.num_envs": args.num_envs,
        "runner.total_steps": args.steps,
        "runner.seed": args.seed,
        "runner.logger": getattr(args, "logger", None),
        "init.from_run": _absolute(getattr(args, "init_from", None)),
        "init.checkpoint": getattr(args, "init_checkpoint", None),
        "init.freeze": getattr(args, "freeze", None),
        "init.reinit": getattr(args, "reinit", None),
        "init.reinit_std": getattr(args, "reinit_std", None),
    }
    if args.urdf is not None:
        flags["env.robot"] = str(Path(args.urdf).resolve())
    return flags


def _absolute(path: str | None) -> str | None:
    """A path that still names the same file when a run is resumed from elsewhere."""
    return None if path is None else str(Path(path).resolve())


def malfunction_overrides(args: argparse.Namespace) -> dict[str, Any]:
    """The env override of `--malfunction KIND --motor A,B | --branch NAME --level X`."""
    if args.malfunction is None:
        if args.motor or args.branch or args.level is not None:
            raise MademosError("--motor, --branch and --level describe a --malfunction")
        return {}
    if args.level is None:
        raise MademosError(f"--malfunction {args.malfunction} needs --level")
    return {"malfunctions": [{**broken_motors(args), "level": args.level}]}


def broken_motors(args: argparse.Namespace) -> dict[str, Any]:
    """The kind and motors (or branch) of `--malfunction KIND --motor A,B | --branch NAME`."""
    if (args.motor is None) == (args.branch is None):
        raise MademosError(f"--malfunction {args.malfunction} needs --motor or --branch (one)")
    return {
        "kind": args.malfunction,
        "motors": args.motor.split(",") if args.motor else [],
        "branch": args.branch,
    }


def name_list(choices) -> Any:
    """An argparse type: names separated by commas, each one of `choices` (None: any)."""

    def parse(text: str) -> list[str]:
        names = [part.strip() for part in text.split(",") if part.strip()]
        if not names:
            raise argparse.ArgumentTypeError("empty list")
        unknown = [n for n in names if choices is not None and n not in choices]
        if unknown:
            raise argparse.ArgumentTypeError(
                f"unknown {', '.join(unknown)}; choose from {', '.join(choices)}"
            )
        return names

    return parse


def number_list(kind: type) -> Any:
    """An argparse type: numbers of `kind` (int, float) separated by commas."""

    def parse(text: str) -> list:
        try:
            return [kind(part) for part in text.split(",") if part.strip()]
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"expected {kind.__name__} values separated by commas, got {text}"
            ) from None

    return parse


def positive_int(text: str) -> int:
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {text}")
    return value
