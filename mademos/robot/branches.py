"""Dividing a kinematic tree into branches (paper, Methods, "Division Rules").

A branch is the list of actuated joints on a path from the root link to a leaf link. Fixed
joints are walked through but contribute no motor. Paths with no motor, and paths whose motors
are a subset of another path's, are dropped; identical paths are merged. Branches may overlap.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping, Sequence

LEG_WORDS = ("hip", "thigh", "knee", "calf", "shin", "ankle", "foot", "toe", "leg")
ARM_WORDS = ("shoulder", "elbow", "wrist", "hand", "gripper", "finger", "arm", "forearm")
GENERIC_WORDS = ("joint", "link", "jnt", "motor", "pitch", "roll", "yaw")


def depth_first(
    root: str, child_joints: Mapping[str, Sequence[tuple[str, str]]]
) -> Iterator[tuple[str, int, str | None]]:
    """Walks the tree depth first, children in document order, without recursion (any depth).

    Args:
        root: the root link.
        child_joints: link -> [(joint name, child link), ...] in document order.

    Yields:
        (link, depth, joint into the link or None for the root), parents before children.
    """
    stack: list[tuple[str, int, str | None]] = [(root, 0, None)]
    while stack:
        link, depth, joint = stack.pop()
        yield link, depth, joint
        stack.extend((child, depth + 1, j) for j, child in reversed(child_joints.get(link, ())))


def root_to_leaf_paths(
    root: str, child_joints: Mapping[str, Sequence[tuple[str, str]]]
) -> list[tuple[str, list[str]]]:
    """Every leaf's path from the root, in depth-first order.

    One joint list is grown and cut back along the walk and copied only at leaves, so the cost
    is the total length of the returned paths (linear for a chain).

    Returns:
        [(leaf link, [joint names from root to leaf]), ...].
    """
    paths = []
    joints: list[str] = []
    for link, depth, joint in depth_first(root, child_joints):
        del joints[max(depth - 1, 0) :]
        if joint is not None:
            joints.append(joint)
        if not child_joints.get(link):
            paths.append((link, list(joints)))
    return paths


def divide(
    paths: Sequence[tuple[str, Sequence[str]]], actuated: Sequence[str]
) -> list[tuple[str, tuple[str, ...]]]:
    """Applies the division rules to root-to-leaf paths.

    Args:
        paths: [(leaf link, joint names root to leaf), ...].
        actuated: the names of actuated joints.

    Returns:
        [(leaf link of the first path kept, motor names root to leaf), ...], in path order.
    """
    motor_set = set(actuated)
    kept: dict[tuple[str, ...], str] = {}  # motors -> leaf of the first path with them
    for leaf, joints in paths:
        motors = tuple(j for j in joints if j in motor_set)
        if motors and motors not in kept:
            kept[motors] = leaf
    sets = [frozenset(motors) for motors in kept]
    return [
        (leaf, motors)
        for (motors, leaf), own in zip(kept.items(), sets, strict=True)
        if not any(own < other for other in sets)
    ]


def branch_name(motors: Sequence[str], others: Sequence[Sequence[str]], leaf: str) -> str:
    """A readable name from the joint names: side prefix plus limb kind (`left_arm`, `FL_leg`).

    The prefix is the words shared by the joints that belong to this branch alone; the kind is
    `leg` or `arm` from words like knee or elbow. Falls back to the leaf link's name.
    """
    shared = {m for other in others for m in other}
    own = [m for m in motors if m not in shared] or list(motors)
    words = [_words(m) for m in own]
    prefix = []
    for column in zip(*words, strict=False):
        if len(set(column)) != 1 or column[0] in LEG_WORDS + ARM_WORDS + GENERIC_WORDS:
            break
        prefix.append(column[0])
    vocabulary = {w for ws in words for w in ws}
    kind = "leg" if vocabulary & set(LEG_WORDS) else "arm" if vocabulary & set(ARM_WORDS) else None
    if kind is None:
        return "_".join(prefix) if prefix else leaf
    if kind in prefix:
        return "_".join(prefix)
    return "_".join([*prefix, kind])


def _words(joint: str) -> list[str]:
    return [w for w in joint.replace("-", "_").split("_") if w]


def name_branches(divided: Sequence[tuple[str, tuple[str, ...]]]) -> dict[str, tuple[str, ...]]:
    """Names each divided branch; duplicate names get `_2`, `_3`, ... in path order."""
    named: dict[str, tuple[str, ...]] = {}
    for leaf, motors in divided:
        others = [m for other_leaf, m in divided if (other_leaf, m) != (leaf, motors)]
        base = branch_name(motors, others, leaf)
        name, count = base, 1
        while name in named:
            count += 1
            name = f"{base}_{count}"
        named[name] = motors
    return named
