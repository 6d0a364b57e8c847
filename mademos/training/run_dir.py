"""A run directory: its layout, and the one place that reads and writes its files.

```
RUN/
  config.yaml              the whole resolved training config and what trained it
  metrics.csv              one row per iteration
  checkpoints/
    iter_000050.pt ...     the last `keep` iteration checkpoints
    last.pt                a copy of the newest
    decoupled.pt           `mademos decouple`: last.pt with weak connections cut
  decoupling.json          what `mademos decouple` measured, removed and found
  plots/
    learning_curve.png, connection_strength.png (demos), decoupling.png
```

Every file a killed run must not leave half written goes through `atomic_open`.
"""

from __future__ import annotations

import shutil
from pathlib import Path
from typing import Any

import yaml

from mademos.config import load_yaml
from mademos.errors import MademosError
from mademos.training import checkpoint
from mademos.training.atomic import atomic_open

CONFIG, METRICS, CHECKPOINTS, PLOTS, LAST = (
    "config.yaml",
    "metrics.csv",
    "checkpoints",
    "plots",
    "last.pt",
)
DECOUPLED = "decoupled"  # the checkpoint name `load_run` and `eval --checkpoint` take


class RunDir:
    """The run directory at `path` (it need not exist yet).

    Attributes:
        path: the directory.
        config_path, metrics_path: its config.yaml and metrics.csv.
        checkpoints: its checkpoints folder.
        decoupling_path: its decoupling.json.
        transfers: its folder of transfer results (`mademos transfer`).
    """

    def __init__(self, path: str | Path):
        self.path = Path(path)
        self.config_path = self.path / CONFIG
        self.metrics_path = self.path / METRICS
        self.checkpoints = self.path / CHECKPOINTS
        self.decoupling_path = self.path / "decoupling.json"
        self.transfers = self.path / "transfer"

    def __repr__(self) -> str:
        return f"RunDir({str(self.path)!r})"

    # -- the directory -------------------------------------------------------------------------

    def create(self) -> None:
        """Makes the directory (and its parents); a MademosError when it cannot."""
        if self.path.exists() and not self.path.is_dir():
            raise MademosError(f"run directory {self.path} is a file")
        try:
            self.path.mkdir(parents=True, exist_ok=True)
        except OSError as err:
            raise MademosError(f"cannot create run directory {self.path}: {err.strerror}") from None

    def is_empty(self) -> bool:
        """True when nothing is there yet (or the directory does not exist)."""
        return not self.path.is_dir() or not any(self.path.iterdir())

    def require(self, action: str) -> None:
        """A MademosError saying `action` needs a run directory, unless this is one."""
        if not self.config_path.is_file():
            raise MademosError(f"{action} {self.path}: not a mademos run directory (no {CONFIG})")

    def forget_unsaved_start(self) -> None:
        """Removes what a run that stopped before its first checkpoint wrote, so that it starts
        again from nothing."""
        for path in (self.metrics_path, self.config_path):
            path.unlink(missing_ok=True)

    # -- config.yaml ---------------------------------------------------------------------------

    def read_config(self) -> dict[str, Any]:
        """config.yaml as a dict."""
        return load_yaml(self.config_path)

    def write_config(self, data: dict[str, Any]) -> None:
        """Writes config.yaml atomically."""
        with atomic_open(self.config_path) as handle:
            handle.write(yaml.safe_dump(data, sort_keys=False))

    # -- checkpoints ---------------------------------------------------------------------------

    def checkpoint(self, name: str = "last") -> Path:
        """The checkpoint `name`: `last`, an iteration number or a file name (with or without
        `.pt`). The path may not exist."""
        candidate = self.checkpoints / (name if name.endswith(".pt") else f"{name}.pt")
        if not candidate.exists() and name.isdigit():
            candidate = self.checkpoints / f"iter_{int(name):06d}.pt"
        return candidate

    def has_checkpoint(self) -> bool:
        return (self.checkpoints / LAST).is_file()

    def save_checkpoint(self, payload: dict[str, Any], iteration: int, keep: int) -> Path:
        """Writes checkpoints/iter_XXXXXX.pt and last.pt atomically and removes all but the
        newest `keep` iteration checkpoints; returns the iteration checkpoint's path."""
        path = self.checkpoints / f"iter_{iteration:06d}.pt"
        checkpoint.save_atomic(payload, path)
        tmp = self.checkpoints / f".{LAST}.copy"
        shutil.copyfile(path, tmp)
        tmp.replace(self.checkpoints / LAST)
        for old in sorted(self.checkpoints.glob("iter_*.pt"))[:-keep]:
            old.unlink()
        return path

    # -- plots ---------------------------------------------------------------------------------

    def transfer_path(self, task: str, checkpoint: str) -> Path:
        """Where the result of transferring checkpoint `checkpoint` to `task` goes."""
        return self.transfers / f"{task}-{checkpoint}.json"

    def plot(self, name: str) -> Path:
        """plots/<name>, its folder made (for writing)."""
        self.plot_path(name).parent.mkdir(exist_ok=True)
        return self.plot_path(name)

    def plot_path(self, name: str) -> Path:
        """plots/<name> (for reading: the end of a run draws learning_curve.png)."""
        return self.path / PLOTS / name
