"""Stopping a training run cleanly on Ctrl-C or SIGTERM.

A signal that arrives mid-rollout or mid-update must not save that half-done iteration (a
resumed run would then differ from an uninterrupted one), so the first SIGINT or SIGTERM only
asks the loop to stop at the next iteration boundary, where the state is consistent. A second
one stops at once, keeping the last checkpoint.
"""

from __future__ import annotations

import signal
import threading
from types import FrameType

SIGNALS = (signal.SIGINT, signal.SIGTERM)


class StopRequest:
    """A context manager that turns SIGINT and SIGTERM into a request to stop.

    Outside the main thread (where Python cannot install signal handlers) it does nothing, and
    KeyboardInterrupt keeps its usual meaning.

    Attributes:
        requested: a stop was asked for; the loop checks it at each iteration boundary.
        signal_name: the name of the signal that asked (`SIGINT`, `SIGTERM`), or None.
    """

    def __init__(self) -> None:
        self.requested = False
        self.signal_name: str | None = None
        self._previous: dict[int, object] = {}

    def __enter__(self) -> StopRequest:
        if threading.current_thread() is threading.main_thread():
            for number in SIGNALS:
                self._previous[number] = signal.signal(number, self._handle)
        return self

    def __exit__(self, *exc_info: object) -> None:
        for number, handler in self._previous.items():
            signal.signal(number, handler)
        self._previous.clear()

    def _handle(self, number: int, frame: FrameType | None) -> None:
        if self.requested:  # asked twice: the user does not want to wait for the iteration
            raise KeyboardInterrupt
        self.requested = True
        self.signal_name = signal.Signals(number).name
