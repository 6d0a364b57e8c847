"""`mademos config`: the resolved training config as YAML, for `--config`."""

from __future__ import annotations

import argparse

from mademos.commands import arguments
from mademos.config import to_dict


def add(commands: argparse._SubParsersAction) -> None:
    config = commands.add_parser(
        "config",
        formatter_class=arguments.DefaultsShown,
        help="print the resolved training config as YAML (for --config)",
    )
    arguments.add_run_arguments(config)
    config.set_defaults(run=run)


def run(args: argparse.Namespace) -> None:
    """Prints the resolved training config as YAML: `--config` accepts it, and a run trained
    from it is the run these flags would train."""
    import yaml

    from mademos.commands.train import new_config
    from mademos.config import parse_assignment

    assignments = dict(parse_assignment(text) for text in args.set)
    config = new_config(args, arguments.run_flags(args), assignments)
    data = to_dict(config)
    data.pop("record")  # written by the run that starts from it
    print(yaml.safe_dump(data, sort_keys=False), end="")
