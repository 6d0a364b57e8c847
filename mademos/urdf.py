"""Reading a URDF safely: hardened XML parsing, structural validation, mesh paths, repairs.

yourdfpy parses the elements; before it sees the file we parse it ourselves with a parser that
never resolves entities or touches the network, and check the structure (links, joints, one
tree), so that a broken file gives one message naming the element instead of a traceback.
"""

from __future__ import annotations

import io
import os
import warnings
from pathlib import Path

import numpy as np
import yourdfpy
from lxml import etree

from mademos.errors import UrdfError

JOINT_TYPES = ("revolute", "continuous", "prismatic", "fixed", "floating", "planar")
ACTUATED_TYPES = ("revolute", "continuous", "prismatic")
MIN_MASS = 1e-3  # kg; what a massless moving link is repaired to
MIN_INERTIA = 1e-6  # kg m^2; smallest principal inertia after repair


class UrdfWarning(UserWarning):
    """A URDF problem that was repaired (invalid inertia, unreadable mesh format)."""


def parse_xml(path: Path) -> etree._Element:
    """Parses a URDF file into its `<robot>` element without expanding any entity."""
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


def check_structure(path: Path, root: etree._Element) -> None:
    """Checks names, joint types, parent/child links and that links form one tree."""
    links = []
    for link in root.findall("link"):
        name = link.get("name")
        if not name:
            raise UrdfError(path, f"<link> on line {link.sourceline} has no name")
        if name in links:
            raise UrdfError(path, f"link '{name}' is defined twice")
        links.append(name)
    if not links:
        raise UrdfError(path, "defines no <link>")
    parent_of: dict[str, str] = {}
    joint_names: set[str] = set()
    for joint in root.findall("joint"):
        name = joint.get("name")
        if not name:
            raise UrdfError(path, f"<joint> on line {joint.sourceline} has no name")
        if name in joint_names:
            raise UrdfError(path, f"joint '{name}' is defined twice")
        joint_names.add(name)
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
                f"('{parent_of[ends['child']]}' and '{name}')",
            )
        parent_of[ends["child"]] = name
    _check_tree(path, root, links)


def _check_tree(path: Path, root: etree._Element, links: list[str]) -> None:
    parent = {j.find("child").get("link"): j.find("parent").get("link") for j in root.iter("joint")}
    roots = [link for link in links if link not in parent]
    for start in links:
        seen = [start]
        link = start
        while link in parent:
            link = parent[link]
            if link in seen:
                cycle = " -> ".join([*seen[seen.index(link) :], link])
                raise UrdfError(path, f"the kinematic tree has a cycle: {cycle}")
            seen.append(link)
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
    if filename.startswith("package://"):
        package, _, rest = filename[len("package://") :].partition("/")
        search = [path.parent, *path.parent.parents]
        search += [Path(p) for p in os.environ.get("ROS_PACKAGE_PATH", "").split(os.pathsep) if p]
        for folder in search:
            if folder.name == package or _package_name(folder) == package:
                candidates.append(folder / rest)
            candidates.append(folder / package / rest)
    else:
        name = filename[len("file://") :] if filename.startswith("file://") else filename
        candidates.append(path.parent / name)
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

    A missing or non-positive mass becomes MIN_MASS; an inertia that is not symmetric positive
    definite or breaks the triangle inequality gets its principal moments repaired. Each repair
    warns with the link's name.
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
            UrdfWarning(f"{path}: link '{link.name}' has mass {mass}; using {MIN_MASS} kg"),
            stacklevel=3,
        )
        mass = MIN_MASS
    inertia = np.nan_to_num(0.5 * (inertia + inertia.T))
    moments, axes = np.linalg.eigh(inertia)  # ascending
    fixed = np.maximum(moments, MIN_INERTIA)
    excess = fixed[2] - fixed[0] - fixed[1]
    if excess > 0:  # a physical body's largest moment is at most the sum of the other two
        fixed[:2] += 0.5 * excess + MIN_INERTIA
    if not np.allclose(fixed, moments, rtol=1e-9, atol=1e-12):
        warnings.warn(
            UrdfWarning(
                f"{path}: link '{link.name}' has invalid inertia (principal moments "
                f"{np.round(moments, 9).tolist()}); repaired to {np.round(fixed, 9).tolist()}"
            ),
            stacklevel=3,
        )
    return mass, axes @ np.diag(fixed) @ axes.T
