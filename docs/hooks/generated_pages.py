"""mkdocs hook: the pages that list envs and CLI commands are drawn from the code at build
time, so an env added to the registry or an option added to a command appears without an
edit. A page asks for a part with a marker line: `<!-- mademos:envs -->`, `<!-- mademos:cli -->`.
"""

from __future__ import annotations

import re

MARKER = re.compile(r"^<!-- mademos:(\w+) -->$", flags=re.MULTILINE)


def envs_table() -> str:
    """A markdown table of every registered env (`mademos envs`'s rows)."""
    from mademos.commands.envs import env_rows

    lines = [
        "| env | robot | ground | motors | global obs | target [m/s] | object "
        "| branches (obs / motors) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for row in env_rows():
        if "needs" in row:
            raise RuntimeError(f"the envs page lists every env: {row['needs']} first")
        branches = ", ".join(
            f"`{name}` {size['obs']} / {size['motors']}" for name, size in row["branches"].items()
        )
        ground = "terrain" if row["terrain"] else "plane"
        lines.append(
            f"| `{row['env']}` | `{row['robot']}` | {ground} | {row['motors']} | "
            f"{row['global_obs']} | {row['target_velocity']:g} | {row['held_object'] or ''} | "
            f"{branches} |"
        )
    return "\n".join(lines)


def cli_reference() -> str:
    """Every subcommand's help, from the parser the `mademos` command uses."""
    import os

    from mademos.cli import build_parser

    os.environ["COLUMNS"] = "100"  # argparse wraps to the terminal: the same page everywhere
    parser = build_parser()
    commands = next(a for a in parser._actions if a.dest == "command")
    parts = []
    for name, sub in commands.choices.items():
        sub.prog = f"mademos {name}"
        help_line = next(a.help for a in commands._choices_actions if a.dest == name)
        parts += [f"## `mademos {name}`", "", help_line[0].upper() + help_line[1:] + ".", ""]
        parts += ["```text", sub.format_help().rstrip(), "```", ""]
    return "\n".join(parts)


PARTS = {"envs": envs_table, "cli": cli_reference}


def on_page_markdown(markdown: str, page, config, files) -> str:
    """Replaces each marker line with its generated part."""

    def generated(match: re.Match) -> str:
        name = match.group(1)
        if name not in PARTS:
            raise ValueError(f"{page.file.src_path}: no generated part '{name}'")
        return PARTS[name]()

    return MARKER.sub(generated, markdown)
