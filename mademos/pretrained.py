"""Policies that ship with mademos: `pretrained:NAME` wherever a command takes a run, and
`mademos.load_run("pretrained:NAME")`.

Each is a small run directory in the package, `mademos/pretrained_policies/NAME/`: its
`config.yaml`, `checkpoints/last.pt` with the policy's networks and normalizers (float16 where
that keeps the actions within `ACTION_TOLERANCE`; no optimizer, no rollout state) and
`made.json`, how it was made (the run it comes from, the command that trained it and what that
cost). A command that writes into its run (`decouple`, `transfer`) works on a copy in the user's
cache folder (`MADEMOS_CACHE`, else `~/.cache/mademos`), made on first use.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
from pathlib import Path
from typing import Any

from mademos.errors import MademosError

PREFIX = "pretrained:"
FOLDER = Path(__file__).resolve().parent / "pretrained_policies"
MADE = "made.json"
ACTION_TOLERANCE = 1e-3


def names() -> list[str]:
    """The shipped policies, by name."""
    if not FOLDER.is_dir():
        return []
    return sorted(p.name for p in FOLDER.iterdir() if (p / MADE).is_file())


def is_pretrained(target: str | Path) -> bool:
    return str(target).startswith(PREFIX)


def run_dir(target: str | Path) -> Path:
    """A run directory for `target`: the path itself, or for `pretrained:NAME` the shipped
    policy's copy in the cache (made, or renewed when the package's differs)."""
    if not is_pretrained(target):
        return Path(target)
    shipped = shipped_folder(target)
    name = shipped.name
    version = hashlib.sha256((shipped / "checkpoints" / "last.pt").read_bytes()).hexdigest()[:12]
    copy = cache_folder() / "pretrained" / f"{name}-{version}"
    if not (copy / MADE).is_file():  # made.json last: a copy cut short is made again
        partial = copy.with_name(copy.name + ".partial")
        shutil.rmtree(partial, ignore_errors=True)
        shutil.copytree(shipped, partial, ignore=shutil.ignore_patterns(MADE))
        shutil.rmtree(copy, ignore_errors=True)
        os.replace(partial, copy)
        shutil.copy2(shipped / MADE, copy / MADE)
    return copy


def shipped_folder(target: str) -> Path:
    """The package's folder of `pretrained:NAME`; an unknown NAME is an error listing the
    shipped ones."""
    shipped = FOLDER / str(target)[len(PREFIX) :]
    if not (shipped / MADE).is_file():
        have = ", ".join(PREFIX + n for n in names()) or "none"
        raise MademosError(f"{target}: no such pretrained policy; shipped: {have}")
    return shipped


def cache_folder() -> Path:
    return Path(os.environ.get("MADEMOS_CACHE") or Path.home() / ".cache" / "mademos")


def made(target: str) -> dict[str, Any]:
    """How a shipped policy was made (its `made.json`, the package's: the cached copy is keyed
    by the weights alone)."""
    return json.loads((shipped_folder(target) / MADE).read_text())
