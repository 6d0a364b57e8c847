"""Where metrics go: a CSV file in the run directory (always), and optionally wandb.

A logger that fails warns once and is switched off; it never stops training.
"""

from __future__ import annotations

import csv
import math
import os
import warnings
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from mademos.training.atomic import atomic_open


class CsvLogger:
    """metrics.csv: one row per iteration, columns fixed by the first row (resumes append)."""

    def __init__(self, path: Path):
        self.path = path
        self.columns: list[str] | None = None
        if path.exists() and path.stat().st_size > 0:
            with open(path, newline="") as handle:
                self.columns = next(csv.reader(handle), None)

    def log(self, row: dict[str, float]) -> None:
        if self.columns is None:
            self.columns = list(row)
            with open(self.path, "w", newline="") as handle:
                csv.writer(handle).writerow(self.columns)
        with open(self.path, "a", newline="") as handle:
            csv.writer(handle).writerow([_format(row.get(c, math.nan)) for c in self.columns])

    def truncate_after(self, iteration: int) -> None:
        """Drops rows past `iteration` (written after the checkpoint a run resumes from)."""
        if self.columns is None:
            return
        with open(self.path, newline="") as handle:
            rows = list(csv.DictReader(handle))
        kept = [r for r in rows if int(float(r["iteration"])) <= iteration]
        with atomic_open(self.path, newline="") as handle:
            writer = csv.DictWriter(handle, fieldnames=self.columns)
            writer.writeheader()
            writer.writerows(kept)


def _format(value: Any) -> str:
    return f"{value:.6g}" if isinstance(value, float) else str(value)


class WandbLogger:
    """Weights & Biases: project `mademos` and online when an account is configured
    (WANDB_API_KEY or a login), offline otherwise; wandb's own WANDB_MODE, WANDB_PROJECT and
    WANDB_ENTITY, when set, win."""

    def __init__(self, run_dir: Path, name: str, config: dict[str, Any], resume_id: str | None):
        self.run = None
        try:
            import wandb

            self.run = wandb.init(
                **wandb_settings(os.environ),
                name=name,
                dir=str(run_dir),
                config=config,
                id=resume_id,
                resume="allow" if resume_id else None,
            )
        except Exception as err:  # a logger must never stop training
            self._fail(err)

    @property
    def run_id(self) -> str | None:
        return None if self.run is None else self.run.id

    def log(self, row: dict[str, float], step: int) -> None:
        if self.run is None:
            return
        try:
            self.run.log(row, step=step)
        except Exception as err:
            self._fail(err)

    def close(self) -> None:
        if self.run is None:
            return
        try:
            self.run.finish()
        except Exception as err:
            self._fail(err)

    def _fail(self, err: Exception) -> None:
        warnings.warn(f"wandb logging switched off: {err}", stacklevel=3)
        self.run = None


def wandb_settings(environ: Mapping[str, str]) -> dict[str, str]:
    """The project and mode to pass to wandb.init: ours only where wandb's environment
    variables do not say (passing them would override WANDB_PROJECT and WANDB_MODE)."""
    settings = {}
    if "WANDB_PROJECT" not in environ:
        settings["project"] = "mademos"
    if "WANDB_MODE" not in environ:
        settings["mode"] = "online" if environ.get("WANDB_API_KEY") or _logged_in() else "offline"
    return settings


def _logged_in() -> bool:
    netrc = Path.home() / ".netrc"
    return netrc.exists() and "api.wandb.ai" in netrc.read_text(errors="ignore")
