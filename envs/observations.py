"""Observation layout (paper, observation table): what each branch sees, where it sits in the
global observation, and the privileged state for centralized critics."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

SHARED = ("gravity", "clock")  # every branch sees these
PER_MOTOR = ("joint_pos", "joint_vel", "last_action")


class ObservationLayout:
    """The global observation is [gravity (3), clock (2), joint_pos (n), joint_vel (n),
    last_action (n)] plus [command (3)] when velocity commands are on: 5 + 3n (+3) dims
    (without `last_action`: 5 + 2n). A branch with k motors sees gravity, clock, its own k
    entries of each per-motor group (in motor order) and the command: 5 + 3k (+3) dims.

    Attributes:
        global_dim: D, the global observation size.
        slices: group name -> slice into the global observation.
        branch_index: branch name -> [5 + 3k (+3)] indices into the global observation.
    """

    def __init__(
        self,
        motors: Sequence[str],
        branches: Mapping[str, Sequence[str]],
        command: bool,
        last_action: bool = True,
    ):
        n = len(motors)
        per_motor = PER_MOTOR if last_action else PER_MOTOR[:2]
        sizes = {"gravity": 3, "clock": 2, **dict.fromkeys(per_motor, n)}
        if command:
            sizes["command"] = 3
        self.slices, start = {}, 0
        for name, size in sizes.items():
            self.slices[name] = slice(start, start + size)
            start += size
        self.global_dim = start
        self.branch_index = {}
        for branch, joints in branches.items():
            motor_ids = np.array([motors.index(j) for j in joints])
            parts = [np.arange(self.slices[g].start, self.slices[g].stop) for g in SHARED]
            parts += [self.slices[g].start + motor_ids for g in per_motor]
            if command:
                parts.append(np.arange(self.slices["command"].start, self.slices["command"].stop))
            self.branch_index[branch] = np.concatenate(parts)

    def assemble(self, groups: Mapping[str, np.ndarray]) -> np.ndarray:
        """Global observation [N, D] float32 from group arrays [N, size]."""
        first = next(iter(groups.values()))
        out = np.empty((len(first), self.global_dim), dtype=np.float32)
        for name, part in self.slices.items():
            out[:, part] = groups[name]
        return out


def privileged_dim(global_dim: int, num_feet: int) -> int:
    """Privileged state size: global obs + lin vel (3) + ang vel (3) + height (1) + feet
    contacts (F) + command (3) + terrain level (1)."""
    return global_dim + 3 + 3 + 1 + num_feet + 3 + 1
