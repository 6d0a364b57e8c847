"""The `mademos` command. Every bad input ends with one message on stderr and exit status 2.

Each subcommand is a module of `mademos.commands` that declares its arguments and does its
work; this module only gathers them. The commands import the heavy layers (MuJoCo, torch)
when they run, so `mademos --help` and every `mademos X --help` stay fast.
"""

from __future__ import annotations

import argparse
import sys
import warnings
from collections.abc import Sequence
from importlib import import_module
from importlib.metadata import version

from mademos.commands import COMMANDS
from mademos.commands.arguments import DefaultsShown
from mademos.errors import MademosError
from mademos.workflows import progress

EXIT_BAD_INPUT = 2


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="mademos", description=__doc__.split("\n")[0], formatter_class=DefaultsShown
    )
    parser.add_argument("--version", action="version", version=f"mademos {version('mademos')}")
    commands = parser.add_subparsers(dest="command", required=True)
    for name in COMMANDS:
        import_module(f"mademos.commands.{name}").add(commands)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("default")
            # another library's use of its own deprecated parts is for it to fix, not for the
            # user to read before every training
            warnings.filterwarnings("ignore", category=DeprecationWarning)
            warnings.filterwarnings("default", category=DeprecationWarning, module="mademos")
            with progress.shown():
                args.run(args)
    except MademosError as err:
        print(f"mademos: error: {err}", file=sys.stderr)
        return EXIT_BAD_INPUT
    return 0


if __name__ == "__main__":
    sys.exit(main())
