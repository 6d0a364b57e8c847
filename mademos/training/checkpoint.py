"""Checkpoints: written atomically (a killed run never leaves a broken `last.pt`), loaded with
`weights_only=True` (no arbitrary code from a checkpoint file)."""

from __future__ import annotations

import contextlib
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import torch

from mademos.errors import MademosError
from mademos.training.atomic import atomic_open

NUMPY_TAG = "__numpy__"


def to_saveable(obj: Any) -> Any:
    """Numpy arrays become tagged tensors, recursively, so weights_only loading accepts them."""
    if isinstance(obj, np.ndarray):
        return {NUMPY_TAG: torch.from_numpy(np.ascontiguousarray(obj)), "dtype": str(obj.dtype)}
    if isinstance(obj, dict):
        return {k: to_saveable(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return type(obj)(to_saveable(v) for v in obj)
    if isinstance(obj, np.generic):
        return obj.item()
    return obj


def from_saveable(obj: Any) -> Any:
    """Inverse of `to_saveable`."""
    if isinstance(obj, dict):
        if NUMPY_TAG in obj:
            return obj[NUMPY_TAG].numpy().astype(obj["dtype"], copy=True)
        return {k: from_saveable(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return type(obj)(from_saveable(v) for v in obj)
    return obj


def save_atomic(payload: dict[str, Any], path: Path) -> None:
    """Writes `payload` to `path` through a temporary file in the same folder and a rename."""
    with atomic_open(path, "wb") as handle:
        torch.save(to_saveable(payload), handle)


def load(path: Path) -> dict[str, Any]:
    """Reads a checkpoint; a missing or unreadable file is a MademosError naming it."""
    if not path.is_file():
        saved = sorted(path.parent.glob("*.pt")) if path.parent.is_dir() else []
        names = [  # as --checkpoint takes them: iteration numbers, last, decoupled
            str(int(p.stem[5:])) if p.stem.startswith("iter_") else p.stem for p in saved
        ]
        there = f"; the run has {', '.join(names)}" if names else ""
        raise MademosError(f"{path}: no such checkpoint{there}")
    try:
        payload = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as err:
        raise MademosError(f"{path}: not a readable mademos checkpoint ({err})") from None
    if not isinstance(payload, dict) or "iteration" not in payload:
        raise MademosError(f"{path}: not a mademos checkpoint (no iteration)")
    return from_saveable(payload)


@contextlib.contextmanager
def reading(path: Path) -> Iterator[None]:
    """Turns a missing or mis-shaped entry met while restoring from the checkpoint at `path`
    into one MademosError naming the file and the entry."""
    try:
        yield
    except KeyError as err:
        raise MademosError(f"{path}: the checkpoint has no entry {err}") from None
    except (RuntimeError, ValueError, TypeError) as err:
        detail = " ".join(str(err).split())  # load_state_dict's message spans lines
        raise MademosError(f"{path}: the checkpoint does not fit this run: {detail}") from None
