"""OpenMP's wait policy, chosen before torch loads its OpenMP runtime (which reads it once).

By default an OpenMP thread that finishes its share spins for a while before sleeping. On a
small CPU shared with other work that spinning takes the core another of torch's threads (or
another process) needs, and every parallel region then waits for a time slice: measured here,
the main job's update took 10.2 s against 0.7 s alone beside two busy processes, and 2.3 s
waiting passively (docs/BENCHMARKS.md, "torch's threads beside other work"). Passive waiting
costs 6-22% of an iteration alone; the collapse it prevents is 3x.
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
