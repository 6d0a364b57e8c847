"""Progress bars for the long workflows (evaluations, decoupling, robustness sweeps,
transfers, comparisons): the commands switch them on with `shown()`, each workflow says what
is running with `labelled(...)`, and `bar(...)` draws one under that label. Library calls
draw none unless a caller asks, so scripts and tests stay quiet."""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from contextvars import ContextVar

from tqdm import tqdm

_shown: ContextVar[bool] = ContextVar("progress_shown", default=False)
_labels: ContextVar[tuple[str, ...]] = ContextVar("progress_labels", default=())


@contextmanager
def shown(enabled: bool = True) -> Iterator[None]:
    """Bars drawn (on stderr) inside this block."""
    token = _shown.set(enabled)
    try:
        yield
    finally:
        _shown.reset(token)


@contextmanager
def labelled(label: str) -> Iterator[None]:
    """What runs inside this block, for its bars; nested labels are joined with ': '."""
    token = _labels.set((*_labels.get(), label))
    try:
        yield
    finally:
        _labels.reset(token)


def label() -> str:
    """The current label ('' outside every `labelled` block)."""
    return ": ".join(_labels.get())


def bar(total: int, unit: str = "step") -> tqdm:
    """A bar of `total` units under the current label; disabled unless `shown`."""
    return tqdm(
        total=total,
        desc=label() or None,
        unit=unit,
        unit_scale=True,
        dynamic_ncols=True,
        leave=False,
        disable=not _shown.get(),
    )
