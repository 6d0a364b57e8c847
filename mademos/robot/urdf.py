"""Reading a URDF safely: hardened XML parsing, structural validation, mesh paths, repairs.

yourdfpy parses the elements; before it sees the file we parse it ourselves with a parser that
never resolves entities or touches the network, and check the structure (links, joints, one
tree), so that a broken file gives one message naming the element instead of a traceback.
"""

from __future__ import annotations

import contextlib
import io
import os
import warnings
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import yourdfpy
from lxml import etree

from mademos.errors import UrdfError

JOINT_TYPES = ("revolute", "continuous", "prismatic", "fixed", "floating", "planar")
ACTUATED_TYPES = ("revolute", "continuous", "prismatic")
SIMULATED_TYPES = (*ACTUATED_TYPES, "fixed")
MIN_MASS = 1e-3  # kg; what a massless moving link is repaired to
MIN_INERTIA = 1e-6  # kg m^2; smallest principal moment of a repaired inertia


class UrdfWarning(UserWarning):
    """A URDF problem that was repaired (invalid inertia, unreadable mesh format).

    Attributes:
        repair: what kind of repair, as a short phrase ("mass 0 -> 1 g"); grouped by it in
            `summarized_repairs`.
        subject: the link, joint or mesh repaired.
    """

    def __init__(self, message: str, repair: str = "", subject: str = ""):
        super().__init__(message)
        self.repair, self.subject = repair or message, subject


SHOWN_ONE_BY_ONE = 3  # this many repairs or fewer are told in full; more, grouped by kind
NAMES_SHOWN = 4
_TOLD: set[tuple[str, str]] = set()  # (URDF, summary) already warned of in this process


@contextlib.contextmanager
def summarized_repairs(path: Path) -> Iterator[None]:
    """Gathers the `UrdfWarning`s raised inside into one warning, told once a process for each
    URDF: each repair in full when there are few, else one line per kind of repair with the
    links it touched (a real robot's URDF has dozens: massless camera frames, flat inertias,
    DAE meshes). The warning is placed at the URDF file itself, not at a line of mademos."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        yield
    repairs = []
    for record in caught:
        if isinstance(record.message, UrdfWarning):
            repairs.append(record.message)
        else:
            warnings.warn_explicit(record.message, record.category, record.filename, record.lineno)
    if not repairs:
        return
    if len(repairs) <= SHOWN_ONE_BY_ONE:
        lines = [str(r).removeprefix(f"{path}: ") for r in repairs]
    else:
        groups: dict[str, list[str]] = {}
        for repair in repairs:
            groups.setdefault(repair.repair, []).append(repair.subject)
        lines = []
        for kind, subjects in groups.items():
            names = ", ".join(subjects[:NAMES_SHOWN])
            more = f" and {len(subjects) - NAMES_SHOWN} more" if len(subjects) > NAMES_SHOWN else ""
            lines.append(f"{kind}: {len(subjects)} ({names}{more})")
    heading = f"{len(repairs)} repair{'s' if len(repairs) > 1 else ''} of the URDF"
    text = "\n  ".join([heading, *lines])
    if (str(path), text) in _TOLD:
        return
    _TOLD.add((str(path), text))
    # line 0: no source line to print under the message
    warnings.warn_explicit(UrdfWarning(text), UrdfWarning, str(path), 0)


def parse_xml(path: Path) -> etree._Element:
    """Parses a URDF file into its `<robot>` element without expanding any entity."""
    if path.is_dir():
        found = sorted(
            str(p.relative_to(path)) for p in [*path.glob("*.urdf"), *path.glob("*/*.urdf")]
        )
        hint = f"; it holds {', '.join(found)}" if found else "; it holds no .urdf file"
        raise UrdfError(path, f"is a directory, not a URDF file{hint}")
    if not path.is_file():
        raise UrdfError(path, "no such file")
    parser = etree.XMLParser(
        resolve_entities=False, no_network=True, load_dtd=False, huge_tree=False
    )
    try:
        tree = etree.parse(str(path), parser)
    except etree.XMLSyntaxError as err:
        raise UrdfError(path, f"malformed XML: {err}") from None
    dtd = tree.docinfo.internalDTD
    if dtd is not None and any(True for _ in dtd.iterentities()):
        raise UrdfError(path, "declares XML entities (<!ENTITY>); mademos does not expand them")
    root = tree.getroot()
    if root.tag != "robot":
        raise UrdfError(path, f"root element is <{root.tag}>, expected <robot>")
    return root


def _unique_names(path: Path, elements: list[etree._Element], tag: str) -> dict[str, None]:
    """The elements' names in document order (an ordered set); a missing or repeated name is
    a UrdfError."""
    names: dict[str, None] = {}
    for element in elements:
        name = element.get("name")
        if not name:
            raise UrdfError(path, f"<{tag}> on line {element.sourceline} has no name")
        if name in names:
            raise UrdfError(path, f"{tag} '{name}' is defined twice")
        names[name] = None
    return names


def check_structure(path: Path, root: etree._Element) -> None:
    """Checks names, joint types, parent/child links and that links form one tree.

    Only the robot's own `<joint>` children are joints (a `<transmission>` names joints too).
    Linear in the number of links.
    """
    links = _unique_names(path, root.findall("link"), "link")
    if not links:
        raise UrdfError(path, "defines no <link>")
    parent_of: dict[str, tuple[str, str]] = {}  # child link -> (joint, parent link)
    joints = root.findall("joint")
    for name, joint in zip(_unique_names(path, joints, "joint"), joints, strict=True):
        if joint.get("type") not in JOINT_TYPES:
            raise UrdfError(path, f"joint '{name}' has unknown type '{joint.get('type')}'")
        ends = {}
        for end in ("parent", "child"):
            element = joint.find(end)
            link = None if element is None else element.get("link")
            if link is None:
                raise UrdfError(path, f"joint '{name}' has no <{end} link=...>")
            if link not in links:
                raise UrdfError(
                    path, f"joint '{name}' names {end} link '{link}', which does not exist"
                )
            ends[end] = link
        if ends["child"] in parent_of:
            raise UrdfError(
                path,
                f"link '{ends['child']}' is the child of two joints "
                f"('{parent_of[ends['child']][0]}' and '{name}')",
            )
        parent_of[ends["child"]] = (name, ends["parent"])
    _check_tree(path, list(links), {child: parent for child, (_, parent) in parent_of.items()})


def _check_tree(path: Path, links: list[str], parent: dict[str, str]) -> None:
    """Every link reaches a root by its parents without a cycle, and there is one root.

    Each link has at most one parent, so walking up from each link once and remembering the
    links already known to reach a root visits every link a bounded number of times.
    """
    reaches_root: set[str] = set()
    for start in links:
        walk: dict[str, None] = {}  # this walk's links in order, to print the cycle
        link = start
        while link not in reaches_root and link in parent:
            if link in walk:
                chain = list(walk)
                cycle = chain[chain.index(link) :]
                shown = [*cycle, link]
                if len(cycle) > 8:
                    shown = [*cycle[:4], f"... ({len(cycle)} links in all)", *cycle[-3:], link]
                raise UrdfError(path, f"the kinematic tree has a cycle: {' -> '.join(shown)}")
            walk[link] = None
            link = parent[link]
        reaches_root.update(walk)
        reaches_root.add(link)
    roots = [link for link in links if link not in parent]
    if len(roots) != 1:
        raise UrdfError(path, f"expected one root link, found {len(roots)}: {', '.join(roots)}")


def load_urdf(path: Path) -> yourdfpy.URDF:
    """Parses and validates a URDF; returns the yourdfpy model without loading meshes."""
    root = parse_xml(path)
    check_structure(path, root)
    clean = io.BytesIO(etree.tostring(root))
    try:
        return yourdfpy.URDF.load(
            clean, build_scene_graph=False, load_meshes=False, mesh_dir=str(path.parent)
        )
    except Exception as err:  # yourdfpy raises bare ValueError/TypeError on bad attributes
        raise UrdfError(path, f"cannot read element values: {err}") from None


def resolve_mesh_path(path: Path, filename: str, link: str) -> Path:
    """Finds a mesh file named in a URDF.

    `package://pkg/rest` is looked up in the folders above the URDF (a folder named `pkg`, a
    folder holding `pkg/`, or one whose package.xml names `pkg`) and in ROS_PACKAGE_PATH;
    `file://` and relative names are taken relative to the URDF's folder.
    """
    candidates: list[Path] = []
    folder = path.resolve().parent  # a relative URDF path has no parents to search otherwise
    if filename.startswith("package://"):
        package, _, rest = filename[len("package://") :].partition("/")
        search = [folder, *folder.parents]
        search += [Path(p) for p in os.environ.get("ROS_PACKAGE_PATH", "").split(os.pathsep) if p]
        for place in search:
            if place.name == package or _package_name(place) == package:
                candidates.append(place / rest)
            candidates.append(place / package / rest)
    else:
        name = filename[len("file://") :] if filename.startswith("file://") else filename
        candidates.append(folder / name)
    for candidate in candidates:
        if candidate.is_file():
            return candidate.resolve()
    raise UrdfError(path, f"link '{link}' uses mesh '{filename}', which was not found")


def _package_name(folder: Path) -> str | None:
    manifest = folder / "package.xml"
    if not manifest.is_file():
        return None
    try:
        name = etree.parse(str(manifest), etree.XMLParser(resolve_entities=False)).find("name")
    except etree.XMLSyntaxError:
        return None
    return None if name is None else (name.text or "").strip()


def repaired_inertial(path: Path, link: yourdfpy.Link) -> tuple[float, np.ndarray]:
    """Returns the link's (mass [kg], inertia [3, 3]) made valid for simulation.

    A missing or non-positive mass becomes MIN_MASS. An inertia is valid, however small, when it
    is finite, symmetric positive definite and its principal moments satisfy the triangle
    inequality (the largest is at most the sum of the other two); a valid one is returned
    unchanged, an invalid one gets its principal moments repaired. Each repair warns with the
    link's name.
    """
    inertial = link.inertial
    mass = float(inertial.mass) if inertial is not None and inertial.mass is not None else 0.0
    inertia = (
        np.array(inertial.inertia, dtype=float)
        if inertial is not None and inertial.inertia is not None
        else np.zeros((3, 3))
    )
    if not np.isfinite(mass) or mass <= 0.0:
        warnings.warn(
            UrdfWarning(
                f"{path}: link '{link.name}' has mass {mass}; using {MIN_MASS} kg",
                f"links with no mass, given {MIN_MASS} kg",
                link.name,
            ),
            stacklevel=3,
        )
        mass = MIN_MASS
    if not np.isfinite(inertia).all():
        inertia = np.zeros((3, 3))
    inertia = 0.5 * (inertia + inertia.T)
    moments, axes = np.linalg.eigh(inertia)  # ascending
    if moments[0] > 0 and moments[2] <= moments[0] + moments[1]:
        return mass, inertia
    fixed = np.maximum(moments, MIN_INERTIA)
    excess = fixed[2] - fixed[0] - fixed[1]
    if excess > 0:  # a physical body's largest moment is at most the sum of the other two
        fixed[:2] += 0.5 * excess + MIN_INERTIA
    warnings.warn(
        UrdfWarning(
            f"{path}: link '{link.name}' has invalid inertia (principal moments "
            f"{np.round(moments, 9).tolist()}); repaired to {np.round(fixed, 9).tolist()}",
            "links with invalid inertia, repaired",
            link.name,
        ),
        stacklevel=3,
    )
    return mass, axes @ np.diag(fixed) @ axes.T
