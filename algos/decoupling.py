"""Cutting DEMOS's weak connections (paper, Algorithm 1's last loop and "Decentralized Policy").

Shapes: b branches, n motors. `relative` is C_ij / C_jj [b, b] (`demos.relative_strength`);
`motor` is S_im [b, n] (`demos.motor_strength`); `membership` [b, n] is 1 where motor m
belongs to branch i; a mask [b, n] multiplies each branch's outputs (`DemosActor.mask`).

- Branch level: branch i's outputs on the motors of branch j (those that are not also i's own)
  are removed when C_ij / C_jj < eta.
- Motor level, for motors on several branches: branch i's output on such a motor m is removed
  when S_im / S_m < eta', S_m = sum of S_km over the branches k that own m (the paper's
  "connection strength from the motor's own branches"). The owners' shares of S_m add up to
  1, so with eta' <= 1 / (its owners) some owner always keeps the motor; a larger eta' that
  would leave a motor without any policy is refused.
- By hand (`cut_connections`): any list of connections i -> j, for masks that no threshold
  gives (the paper's subsets, an ablation of one connection).

What remains falls apart into independent subsets: the connected components of the branches,
two branches being connected when both keep an output on one motor (they drive it together).
A subset then drives its motors alone, from its own branches' observations.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import torch


@dataclass
class Decoupling:
    """The outcome of cutting weak connections.

    Attributes:
        mask: [b, n] the new output mask (1 kept, 0 removed).
        removed: (i, j) branch pairs whose connection i -> j the branch rule removed.
        removed_motors: (i, m) branch and shared motor whose output the motor rule removed.
        subsets: the independent subsets, as lists of branch indices in order.
    """

    mask: torch.Tensor
    removed: list[tuple[int, int]]
    removed_motors: list[tuple[int, int]]
    subsets: list[list[int]]


def decouple(
    relative: torch.Tensor,
    membership: torch.Tensor,
    eta: float,
    motor: torch.Tensor | None = None,
    eta_motor: float | None = None,
    mask: torch.Tensor | None = None,
) -> Decoupling:
    """Removes every connection weaker than `eta` (and, with `motor` and `eta_motor`, every
    branch output on a shared motor weaker than `eta_motor`), on top of `mask` (default: all
    kept).

    Args:
        relative: C_ij / C_jj [b, b].
        membership: [b, n] 0/1.
        eta: the branch-level threshold (paper: 0.04); 0 removes nothing.
        motor: S_im [b, n], for the motor-level rule.
        eta_motor: the motor-level threshold eta'.
        mask: [b, n] the mask before (a decoupled run's).
    """
    if eta < 0 or (eta_motor is not None and eta_motor < 0):
        raise ValueError(f"thresholds must be >= 0, got eta {eta}, eta_motor {eta_motor}")
    owned = membership > 0
    branches = membership.shape[0]
    weak = [(i, j) for i, j in connections(membership) if float(relative[i, j]) < eta]
    mask = cut_connections(membership, weak, mask)
    removed_motors = []
    if motor is not None and eta_motor is not None:
        for m in torch.nonzero(owned.sum(dim=0) > 1).flatten().tolist():
            own_total = float(motor[owned[:, m], m].sum())
            for i in range(branches):
                if own_total > 0 and float(motor[i, m]) / own_total < eta_motor and mask[i, m] > 0:
                    mask[i, m] = 0.0
                    removed_motors.append((i, m))
            if not (mask[owned[:, m], m] > 0).any():
                raise ValueError(
                    f"eta_motor {eta_motor} removes every owner's output on motor {m}; with "
                    f"{int(owned[:, m].sum())} owners it must be at most "
                    f"{1 / int(owned[:, m].sum()):.3g}"
                )
    return Decoupling(mask, weak, removed_motors, independent_subsets(mask))


def connections(
    membership: torch.Tensor, mask: torch.Tensor | None = None
) -> list[tuple[int, int]]:
    """Every connection i -> j there is to cut: branch i has outputs on motors of branch j that
    are not also its own (and, with `mask`, keeps at least one of them)."""
    owned = membership > 0
    branches = membership.shape[0]
    found = []
    for i in range(branches):
        for j in range(branches):
            off_branch = owned[j] & ~owned[i]
            if i != j and off_branch.any() and (mask is None or (mask[i, off_branch] > 0).any()):
                found.append((i, j))
    return found


def decoupling_by_cutting(
    membership: torch.Tensor, removed: Sequence[tuple[int, int]], mask: torch.Tensor | None = None
) -> Decoupling:
    """The decoupling that cuts exactly the connections `removed`, on top of `mask`."""
    new_mask = cut_connections(membership, removed, mask)
    return Decoupling(new_mask, list(removed), [], independent_subsets(new_mask))


def cut_connections(
    membership: torch.Tensor,
    connections: Sequence[tuple[int, int]],
    mask: torch.Tensor | None = None,
) -> torch.Tensor:
    """The mask [b, n] with every connection i -> j in `connections` removed: branch i's
    outputs on branch j's motors that are not also i's own are zeroed, on top of `mask`
    (default: all kept).

    Raises ValueError for a branch's connection to itself (its own outputs are never cut)."""
    owned = membership > 0
    mask = torch.ones_like(membership) if mask is None else mask.clone()
    for i, j in connections:
        if i == j:
            raise ValueError(f"branch {i}'s outputs on its own motors cannot be cut")
        mask[i, owned[j] & ~owned[i]] = 0.0
    return mask


def independent_subsets(mask: torch.Tensor) -> list[list[int]]:
    """The connected components of the branches under `mask` [b, n]: branches i and j are
    connected when both keep an output on some motor."""
    acts = (mask > 0).float()
    linked = (acts @ acts.T) > 0  # [i, j]: a motor both drive
    branches = mask.shape[0]
    component = list(range(branches))

    def root(i: int) -> int:
        while component[i] != i:
            i = component[i]
        return i

    for i in range(branches):
        for j in range(i + 1, branches):
            if linked[i, j]:
                component[root(j)] = root(i)
    groups: dict[int, list[int]] = {}
    for i in range(branches):
        groups.setdefault(root(i), []).append(i)
    return sorted(groups.values())


def subset_names(subsets: Sequence[Sequence[int]], agents: Sequence[str]) -> list[list[str]]:
    """Subsets of branch indices as lists of branch names."""
    return [[agents[i] for i in subset] for subset in subsets]
