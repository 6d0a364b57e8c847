"""OpenMP's wait policy, chosen before torch loads its OpenMP runtime (which reads it once).

By default an OpenMP thread that finishes its share spins for a while before sleeping. On a
small CPU shared with other work that spinning takes the core another of torch's threads (or
another process) needs, and every parallel region then waits for a time slice: measured here,
a 16-robot training's update went from 0.3 s to 1-6 s beside one other busy process, with two
torch threads (docs/BENCHMARKS.md, "torch's threads beside other work"). Waiting passively
costs nothing measurable alone and keeps the speed under load.
"""

from __future__ import annotations

import os
from collections.abc import MutableMapping

POLICY = "PASSIVE"


def wait_passively(environ: MutableMapping[str, str] = os.environ) -> str:
    """OMP_WAIT_POLICY=PASSIVE in `environ` unless the user chose a policy; returns the
    policy in force. Effective only before torch is imported (`import mademos` first, as the
    command line does)."""
    return environ.setdefault("OMP_WAIT_POLICY", POLICY)
