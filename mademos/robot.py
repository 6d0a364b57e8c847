"""`Robot`: a URDF's kinematic tree, its motors and limits, standing pose and branches."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import cached_property
from importlib import resources
from pathlib import Path

import numpy as np
import yaml
import yourdfpy

from mademos import branches as division
from mademos import urdf as urdf_io
from mademos.errors import ConfigError, UrdfError

BUNDLED = ("quadruped", "humanoid", "quadruped_arm")


@dataclass(frozen=True)
class Motor:
    """One actuated joint.

    Attributes:
        name: the joint name in the URDF.
        type: `revolute`, `continuous` or `prismatic`.
        lower, upper: position limits [rad or m] (±inf for continuous joints).
        effort: torque or force limit [N m or N] (inf when the URDF gives none).
        velocity: speed limit [rad/s or m/s] (inf when the URDF gives none).
        default: the standing angle, inside the limits.
    """

    name: str
    type: str
    lower: float
    upper: float
    effort: float
    velocity: float
    default: float


class Robot:
    """A robot parsed from a URDF.

    Attributes:
        name: the robot's name (the URDF's, or the bundled name).
        path: the URDF file.
        urdf: the parsed yourdfpy model (elements only; meshes are not loaded).
        root: the root link.
        motors: actuated joint names in canonical order (depth first from the root, children in
            URDF order); every per-motor array in mademos uses this order.
        joints: motor name -> `Motor`.
        branches: branch name -> motor names, root to leaf.
        base_height: height [m] of the root link above flat ground in the standing pose, or None
            to let the model builder derive it (lowest collision point on the ground).
        feet: the links that are meant to touch the ground (contact sensors, gait rewards).
        mesh_paths: URDF mesh filename -> resolved file.
    """

    def __init__(
        self,
        path: str | Path,
        *,
        branches: Mapping[str, Sequence[str]] | None = None,
        default_angles: Mapping[str, float] | None = None,
        base_height: float | None = None,
        feet: Sequence[str] | None = None,
        name: str | None = None,
    ):
        self.path = Path(path)
        self.urdf: yourdfpy.URDF = urdf_io.load_urdf(self.path)
        self.name = name or self.urdf.robot.name or self.path.stem
        self.child_joints = self._child_joints()
        self.root = self._root_link()
        order = [
            j for _, js in division.root_to_leaf_paths(self.root, self.child_joints) for j in js
        ]
        joint_map = self.urdf.joint_map
        self.motors: tuple[str, ...] = tuple(
            dict.fromkeys(j for j in order if joint_map[j].type in urdf_io.ACTUATED_TYPES)
        )
        if not self.motors:
            raise UrdfError(self.path, "has no actuated joints (revolute, continuous or prismatic)")
        self.joints = {
            m: self._motor(joint_map[m], (default_angles or {}).get(m)) for m in self.motors
        }
        unknown = sorted(set(default_angles or {}) - set(self.motors))
        if unknown:
            raise ConfigError(
                f"default_angles names joints that are not motors of {self.path}: {unknown}"
            )
        self.branches = self._branches(branches)
        self.mesh_paths = self._mesh_paths()
        self.base_height = None if base_height is None else float(base_height)
        self.feet = self._feet(feet)

    @classmethod
    def from_urdf(cls, path: str | Path, **options) -> Robot:
        """Parses `path`; options: branches (name -> joints), default_angles, base_height, feet,
        name."""
        return cls(path, **options)

    @classmethod
    def bundled(cls, name: str, **options) -> Robot:
        """One of the robots shipped with mademos: quadruped, humanoid, quadruped_arm.

        Its standing pose (default angles, feet, optionally base height) comes from the YAML
        beside its URDF; options override it.
        """
        if name not in BUNDLED:
            raise ConfigError(f"unknown bundled robot '{name}'; choose one of {', '.join(BUNDLED)}")
        assets = resources.files("mademos.envs") / "assets"
        pose = yaml.safe_load((assets / f"{name}.yaml").read_text())
        settings = {k: pose[k] for k in ("default_angles", "base_height", "feet") if k in pose}
        given = {k: v for k, v in options.items() if v is not None}
        return cls(Path(str(assets / f"{name}.urdf")), name=name, **{**settings, **given})

    @classmethod
    def resolve(cls, name_or_path: str | Path, **options) -> Robot:
        """A bundled robot by name, else a URDF by path."""
        if str(name_or_path) in BUNDLED:
            return cls.bundled(str(name_or_path), **options)
        path = Path(name_or_path)
        if path.suffix.lower() != ".urdf" and not path.exists():
            raise ConfigError(
                f"unknown robot '{name_or_path}': not a bundled robot ({', '.join(BUNDLED)}) "
                "and not a URDF file"
            )
        return cls.from_urdf(path, **options)

    @property
    def num_motors(self) -> int:
        return len(self.motors)

    @cached_property
    def default_pose(self) -> np.ndarray:
        """Standing joint angles [num_motors] in motor order."""
        return np.array([self.joints[m].default for m in self.motors])

    def motor_indices(self, branch: str) -> np.ndarray:
        """Indices [len(branch)] into `motors` of a branch's motors."""
        return np.array([self.motors.index(m) for m in self.branches[branch]], dtype=np.int64)

    def branch_leaf(self, branch: str) -> str:
        """The leaf link whose root path holds the most of the branch's motors (its end)."""
        motors = set(self.branches[branch])
        paths = division.root_to_leaf_paths(self.root, self.child_joints)
        leaf, _ = max(paths, key=lambda path: len(motors.intersection(path[1])))
        return leaf

    def tree_lines(self) -> list[str]:
        """The kinematic tree as indented text lines, one link per line."""
        lines = []
        joint_map = self.urdf.joint_map

        def visit(link: str, depth: int, via: str | None) -> None:
            label = f"{link}" if via is None else f"{link}  <- {via} ({joint_map[via].type})"
            lines.append("  " * depth + label)
            for joint, child in self.child_joints.get(link, ()):
                visit(child, depth + 1, joint)

        visit(self.root, 0, None)
        return lines

    def _child_joints(self) -> dict[str, list[tuple[str, str]]]:
        children: dict[str, list[tuple[str, str]]] = {}
        for joint in self.urdf.robot.joints:
            children.setdefault(joint.parent, []).append((joint.name, joint.child))
        return children

    def _root_link(self) -> str:
        children = {j.child for j in self.urdf.robot.joints}
        return next(link.name for link in self.urdf.robot.links if link.name not in children)

    def _motor(self, joint: yourdfpy.Joint, default: float | None) -> Motor:
        limit = joint.limit
        lower, upper = -np.inf, np.inf
        effort = velocity = np.inf
        if limit is not None:
            if joint.type != "continuous" and limit.lower is not None and limit.upper is not None:
                lower, upper = float(limit.lower), float(limit.upper)
            effort = float(limit.effort) if limit.effort else np.inf
            velocity = float(limit.velocity) if limit.velocity else np.inf
        if lower > upper:
            raise UrdfError(
                self.path, f"joint '{joint.name}' has lower limit {lower} > upper {upper}"
            )
        if default is None:
            default = float(np.clip(0.0, lower, upper))
        elif not lower <= default <= upper:
            raise ConfigError(
                f"default angle {default} of joint '{joint.name}' is outside its limits "
                f"[{lower}, {upper}] in {self.path}"
            )
        return Motor(joint.name, joint.type, lower, upper, effort, velocity, float(default))

    def _branches(self, override: Mapping[str, Sequence[str]] | None) -> dict[str, tuple[str, ...]]:
        if override is None:
            paths = division.root_to_leaf_paths(self.root, self.child_joints)
            return division.name_branches(division.divide(paths, self.motors))
        if not override:
            raise ConfigError(f"the branch override for {self.path} is empty")
        result = {}
        for branch, joints in override.items():
            unknown = [j for j in joints if j not in self.motors]
            if unknown:
                raise ConfigError(
                    f"branch '{branch}' names joints that are not motors of {self.path}: {unknown}"
                )
            if not joints:
                raise ConfigError(
                    f"branch '{branch}' in the override for {self.path} has no joints"
                )
            result[str(branch)] = tuple(sorted(joints, key=self.motors.index))
        uncovered = [m for m in self.motors if not any(m in js for js in result.values())]
        if uncovered:
            raise ConfigError(
                f"the branch override for {self.path} leaves motors in no branch: {uncovered}"
            )
        return result

    def _mesh_paths(self) -> dict[str, Path]:
        paths = {}
        for link in self.urdf.robot.links:
            for element in [*link.collisions, *link.visuals]:
                mesh = element.geometry.mesh if element.geometry is not None else None
                if mesh is not None and mesh.filename not in paths:
                    paths[mesh.filename] = urdf_io.resolve_mesh_path(
                        self.path, mesh.filename, link.name
                    )
        return paths

    def _feet(self, feet: Sequence[str] | None) -> tuple[str, ...]:
        """Given feet, else the leaf links ending leg branches, else every branch's leaf."""
        links = {link.name for link in self.urdf.robot.links}
        if feet is not None:
            unknown = [f for f in feet if f not in links]
            if unknown:
                raise ConfigError(f"feet names links that are not in {self.path}: {unknown}")
            return tuple(feet)
        legs = [b for b in self.branches if "leg" in b] or list(self.branches)
        return tuple(dict.fromkeys(self.branch_leaf(b) for b in legs))
