"""`Robot`: a URDF's kinematic tree, its motors and limits, standing pose and branches."""

from __future__ import annotations

import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import cached_property
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
import yaml
import yourdfpy

from mademos.errors import ConfigError, UrdfError
from mademos.robot import branches as division
from mademos.robot import catalog
from mademos.robot import urdf as urdf_io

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


@dataclass(frozen=True)
class Mimic:
    """A joint that follows another (URDF `<mimic>`): position = multiplier * leader + offset.

    It is simulated as a joint held to its leader by an equality constraint; it has no
    actuator and belongs to no branch.

    Attributes:
        name: the mimic joint.
        leader: the motor it follows.
        multiplier, offset: [-] and [rad or m].
    """

    name: str
    leader: str
    multiplier: float
    offset: float


class Robot:
    """A robot parsed from a URDF.

    Attributes:
        name: the robot's name (the URDF's, or the bundled name).
        path: the URDF file.
        urdf: the parsed yourdfpy model (elements only; meshes are not loaded).
        root: the root link.
        motors: actuated joint names in canonical order (depth first from the root, children in
            URDF order); every per-motor array in mademos uses this order. Mimic joints are
            not motors.
        joints: motor name -> `Motor`.
        mimics: mimic joint name -> `Mimic`, in the same depth-first order.
        branches: branch name -> motor names, root to leaf.
        base_height: height [m] of the root link above flat ground in the standing pose, or None
            to let the model builder derive it (lowest collision point on the ground).
        feet: the links that are meant to touch the ground (contact sensors, gait rewards); each
            has collision geometry. Derived feet are found on first use, so that a URDF without
            collision geometry still shows its tree and branches.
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
        with urdf_io.summarized_repairs(self.path):
            self._read(branches, default_angles, base_height, feet, name)

    def _read(self, branches, default_angles, base_height, feet, name) -> None:
        self.urdf: yourdfpy.URDF = urdf_io.load_urdf(self.path)
        self.name = name or self.urdf.robot.name or self.path.stem
        self.child_joints = self._child_joints()
        self._parent_joint = {j.child: j.name for j in self.urdf.robot.joints}
        self.root = self._root_link()
        joint_map = self.urdf.joint_map
        order = [
            joint_map[j]
            for _, _, j in division.depth_first(self.root, self.child_joints)
            if j is not None
        ]
        for joint in order:
            if joint.type not in urdf_io.SIMULATED_TYPES:
                raise UrdfError(
                    self.path,
                    f"joint '{joint.name}' has type '{joint.type}'; mademos simulates revolute, "
                    "continuous, prismatic and fixed joints (the free base is added by itself)",
                )
        actuated = [j for j in order if j.type in urdf_io.ACTUATED_TYPES]
        self.motors: tuple[str, ...] = tuple(j.name for j in actuated if j.mimic is None)
        self._motor_order = {m: i for i, m in enumerate(self.motors)}
        self.mimics = {j.name: self._mimic(j) for j in actuated if j.mimic is not None}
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
        self._given_feet = None if feet is None else self._checked_feet(feet)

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
        settings = cls.bundled_pose(name)
        given = {k: v for k, v in options.items() if v is not None}
        assets = resources.files("mademos.robot") / "assets"
        return cls(Path(str(assets / f"{name}.urdf")), name=name, **{**settings, **given})

    @staticmethod
    def bundled_pose(name: str) -> dict[str, Any]:
        """A bundled robot's standing pose from its pose file: `default_angles`, `feet` and,
        where given, `base_height`."""
        if name not in BUNDLED:
            raise ConfigError(f"unknown bundled robot '{name}'; choose one of {', '.join(BUNDLED)}")
        assets = resources.files("mademos.robot") / "assets"
        pose = yaml.safe_load((assets / f"{name}.yaml").read_text())
        return {k: pose[k] for k in ("default_angles", "base_height", "feet") if k in pose}

    @classmethod
    def resolve(cls, name_or_path: str | Path, **options) -> Robot:
        """A bundled robot by name, else a real robot by name (`catalog.REAL_ROBOTS`, from the
        `robots` extra), else a URDF by path."""
        if str(name_or_path) in BUNDLED:
            return cls.bundled(str(name_or_path), **options)
        if str(name_or_path) in catalog.REAL_ROBOTS:
            name = str(name_or_path)
            return cls.from_urdf(catalog.real_robot_urdf(name), **{"name": name, **options})
        path = Path(name_or_path)
        if path.suffix.lower() != ".urdf" and not path.exists():
            raise ConfigError(
                f"unknown robot '{name_or_path}': not a bundled robot ({', '.join(BUNDLED)}), "
                f"not a real one ({', '.join(catalog.REAL_ROBOTS)}) and not a URDF file"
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
        return np.array([self._motor_order[m] for m in self.branches[branch]], dtype=np.int64)

    def shared_motors(self) -> list[str]:
        """Motors on more than one branch, in motor order."""
        counts = {m: sum(m in joints for joints in self.branches.values()) for m in self.motors}
        return [m for m in self.motors if counts[m] > 1]

    def branch_leaf(self, branch: str) -> str:
        """The leaf link whose root path holds the most of the branch's motors (its end)."""
        motors = set(self.branches[branch])
        leaf, _ = max(self._paths, key=lambda path: len(motors.intersection(path[1])))
        return leaf

    def parent_link(self, link: str) -> str | None:
        """The link above `link` in the tree (None for the root)."""
        joint = None if link == self.root else self._parent_joint.get(link)
        return None if joint is None else self.urdf.joint_map[joint].parent

    def motors_above(self, link: str) -> list[str]:
        """The motors on the way from the root down to `link`, root first."""
        motors = []
        while (joint := None if link == self.root else self._parent_joint.get(link)) is not None:
            if joint in self.joints:
                motors.append(joint)
            link = self.urdf.joint_map[joint].parent
        return motors[::-1]

    def tree_lines(self) -> list[str]:
        """The kinematic tree as indented text lines, one link per line."""
        joint_map = self.urdf.joint_map
        return [
            "  " * depth + (link if via is None else f"{link}  <- {via} ({joint_map[via].type})")
            for link, depth, via in division.depth_first(self.root, self.child_joints)
        ]

    @cached_property
    def _paths(self) -> list[tuple[str, list[str]]]:
        return division.root_to_leaf_paths(self.root, self.child_joints)

    def _child_joints(self) -> dict[str, list[tuple[str, str]]]:
        children: dict[str, list[tuple[str, str]]] = {}
        for joint in self.urdf.robot.joints:
            children.setdefault(joint.parent, []).append((joint.name, joint.child))
        return children

    def _root_link(self) -> str:
        """The URDF's root link, or the base below placeholder roots.

        A placeholder is an empty root link (`world`, `base_footprint`: no inertial, collision
        or visual) whose only joint is fixed or floating: mademos gives every robot a free base
        anyway, so the placeholder and that joint are left out (with the joint's pose).
        """
        root = next(
            link.name for link in self.urdf.robot.links if link.name not in self._parent_joint
        )
        while True:
            link, out = self.urdf.link_map[root], self.child_joints.get(root, [])
            empty = link.inertial is None and not link.collisions and not link.visuals
            if not (empty and len(out) == 1):
                break
            if self.urdf.joint_map[out[0][0]].type not in ("fixed", "floating"):
                break
            root = out[0][1]
        if root == "world":
            raise UrdfError(
                self.path,
                "the root link is named 'world', which MuJoCo reserves for its world body; "
                "rename the link",
            )
        return root

    def _mimic(self, joint: yourdfpy.Joint) -> Mimic:
        leader = self.urdf.joint_map.get(joint.mimic.joint)
        if leader is None or leader.type not in urdf_io.ACTUATED_TYPES or leader.mimic is not None:
            what = "does not exist" if leader is None else "is not a motor"
            raise UrdfError(
                self.path,
                f"joint '{joint.name}' mimics joint '{joint.mimic.joint}', which {what} "
                "(a mimic joint must follow a revolute, continuous or prismatic joint that "
                "mimics no other)",
            )
        multiplier = 1.0 if joint.mimic.multiplier is None else float(joint.mimic.multiplier)
        offset = 0.0 if joint.mimic.offset is None else float(joint.mimic.offset)
        return Mimic(joint.name, leader.name, multiplier, offset)

    def _motor(self, joint: yourdfpy.Joint, default: float | None) -> Motor:
        limit = joint.limit
        lower, upper = -np.inf, np.inf
        effort = velocity = np.inf
        if limit is not None:
            if joint.type != "continuous" and limit.lower is not None and limit.upper is not None:
                lower, upper = float(limit.lower), float(limit.upper)
            if lower == upper:  # CAD exporters write lower="0" upper="0" for "no limits"
                warnings.warn(
                    urdf_io.UrdfWarning(
                        f"{self.path}: joint '{joint.name}' has lower limit = upper limit "
                        f"({lower}); taken as unlimited",
                        "joints with lower = upper limit, taken as unlimited",
                        joint.name,
                    ),
                    stacklevel=4,
                )
                lower, upper = -np.inf, np.inf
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
            return division.name_branches(division.divide(self._paths, self.motors))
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
            result[str(branch)] = tuple(sorted(joints, key=self._motor_order.__getitem__))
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

    def _checked_feet(self, feet: Sequence[str]) -> tuple[str, ...]:
        link_map = self.urdf.link_map
        unknown = [f for f in feet if f not in link_map]
        if unknown:
            raise ConfigError(f"feet names links that are not in {self.path}: {unknown}")
        for foot in feet:
            if not link_map[foot].collisions:
                nearest = self._collision_link_above(foot)
                hint = f" (the nearest link above it that has is '{nearest}')" if nearest else ""
                raise ConfigError(
                    f"foot link '{foot}' of {self.path} has no collision geometry, so it can "
                    f"never touch the ground{hint}; choose feet with collision geometry "
                    "(Robot(..., feet=[...]) or `feet:` in the env config)"
                )
        return tuple(feet)

    @cached_property
    def feet(self) -> tuple[str, ...]:
        """Given feet, else the links ending leg branches, else those ending every branch.

        A derived foot is the branch's leaf link, or, where the leaf has no collision geometry
        (a humanoid's `l_sole` frame), the nearest link above it that has.
        """
        if self._given_feet is not None:
            return self._given_feet
        legs = [b for b in self.branches if "leg" in b] or list(self.branches)
        derived = []
        for branch in legs:
            leaf = self.branch_leaf(branch)
            foot = leaf if self.urdf.link_map[leaf].collisions else self._collision_link_above(leaf)
            if foot is None:
                raise UrdfError(
                    self.path,
                    f"branch '{branch}' ends at link '{leaf}', and neither it nor a link above it "
                    "has collision geometry to stand on",
                )
            derived.append(foot)
        return tuple(dict.fromkeys(derived))

    def _collision_link_above(self, link: str) -> str | None:
        """The nearest link above `link` (towards the root) with collision geometry, or None."""
        above = self.parent_link(link)
        while above is not None and not self.urdf.link_map[above].collisions:
            above = self.parent_link(above)
        return above
