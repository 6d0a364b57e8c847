"""Dividing a kinematic tree into branches (paper, Methods, "Division Rules").

A branch is the list of actuated joints on a path from the root link to a leaf link. Fixed
joints are walked through but contribute no motor. Paths with no motor, and paths whose motors
are a subset of another path's, are dropped; identical paths are merged. Branches may overlap.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

LEG_WORDS = ("hip", "thigh", "knee", "calf", "shin", "ankle", "foot", "toe", "leg")
ARM_WORDS = ("shoulder", "elbow", "wrist", "hand", "gripper", "finger", "arm", "forearm")
GENERIC_WORDS = ("joint", "link", "jnt", "motor", "pitch", "roll", "yaw")


def root_to_leaf_paths(
    root: str, child_joints: Mapping[str, Sequence[tuple[str, str]]]
) -> list[tuple[str, list[str]]]:
    """Walks the tree depth first.

    Args:
        root: the root link.
        child_joints: link -> [(joint name, child link), ...] in document order.

    Returns:
        [(leaf link, [joint names from root to leaf]), ...] in depth-first order.
    """
    paths = []
    stack: list[tuple[str, list[str]]] = [(root, [])]
    while stack:
        link, joints = stack.pop()
        children = child_joints.get(link, ())
        if not children:
            paths.append((link, joints))
        for joint, child in reversed(children):
            stack.append((child, [*joints, joint]))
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
    kept: list[tuple[str, tuple[str, ...]]] = []
    for leaf, joints in paths:
        motors = tuple(j for j in joints if j in motor_set)
        if motors and all(motors != other for _, other in kept):
            kept.append((leaf, motors))
    return [
        (leaf, motors)
        for leaf, motors in kept
        if not any(set(motors) < set(other) for _, other in kept)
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
