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


class SafeLogger:
    """A logger that warns once and switches itself off when its backend fails; subclasses
    implement `_open`, `_log` and `_close` and never raise out of these methods."""

    name = "logger"

    def __init__(self) -> None:
        self.backend: Any = None

    def _guarded(self, action, *args: Any) -> None:
        if self.backend is None:
            return
        try:
            action(*args)
        except Exception as err:  # a logger must never stop training
            self._fail(err)

    def log(self, row: dict[str, float], step: int) -> None:
        self._guarded(self._log, row, step)

    def close(self) -> None:
        self._guarded(self._close)
        self.backend = None

    def _fail(self, err: Exception) -> None:
        warnings.warn(f"{self.name} logging switched off: {err}", stacklevel=4)
        self.backend = None

    def _log(self, row: dict[str, float], step: int) -> None:
        raise NotImplementedError

    def _close(self) -> None:
        raise NotImplementedError


class WandbLogger(SafeLogger):
    """Weights & Biases: online when an account is configured (WANDB_API_KEY or a login),
    offline otherwise. The project is `project` when given, else WANDB_PROJECT, else
    `mademos`; WANDB_MODE, WANDB_ENTITY and WANDB_DIR (default: the run directory), when set,
    win over our choices."""

    name = "wandb"

    def __init__(
        self,
        run_dir: Path,
        name: str,
        config: dict[str, Any],
        resume_id: str | None,
        project: str | None = None,
    ):
        super().__init__()
        try:
            import wandb

            settings = wandb_settings(os.environ, run_dir)
            if project is not None:
                settings["project"] = project
            self.backend = wandb.init(
                **settings,
                name=name,
                config=config,
                id=resume_id,
                resume="allow" if resume_id else None,
            )
        except Exception as err:
            self.backend = True  # so that _fail reports it
            self._fail(err)

    @property
    def run_id(self) -> str | None:
        return None if self.backend is None else self.backend.id

    def _log(self, row: dict[str, float], step: int) -> None:
        self.backend.log(row, step=step)

    def _close(self) -> None:
        self.backend.finish()


class TensorBoardLogger(SafeLogger):
    """TensorBoard event files in RUN/tensorboard (`tensorboard --logdir RUN`): every metric
    as a scalar against env steps. Needs the tensorboard package."""

    name = "tensorboard"

    def __init__(self, run_dir: Path):
        super().__init__()
        try:
            from torch.utils.tensorboard import SummaryWriter

            self.backend = SummaryWriter(log_dir=str(run_dir / "tensorboard"))
        except Exception as err:
            self.backend = True
            self._fail(err)

    def _log(self, row: dict[str, float], step: int) -> None:
        for key, value in row.items():
            if isinstance(value, float) and math.isfinite(value):
                self.backend.add_scalar(key, value, global_step=step)
        self.backend.flush()

    def _close(self) -> None:
        self.backend.close()


def wandb_settings(environ: Mapping[str, str], run_dir: Path) -> dict[str, str]:
    """The project, mode and directory to pass to wandb.init: ours (the directory: the run's)
    only where wandb's environment variables do not say (passing them would override
    WANDB_PROJECT, WANDB_MODE and WANDB_DIR)."""
    settings = {} if "WANDB_DIR" in environ else {"dir": str(run_dir)}
    if "WANDB_PROJECT" not in environ:
        settings["project"] = "mademos"
    if "WANDB_MODE" not in environ:
        settings["mode"] = "online" if environ.get("WANDB_API_KEY") or _logged_in() else "offline"
    return settings


def _logged_in() -> bool:
    netrc = Path.home() / ".netrc"
    return netrc.exists() and "api.wandb.ai" in netrc.read_text(errors="ignore")
