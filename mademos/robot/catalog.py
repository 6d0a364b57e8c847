"""Real robots by name, from the URDFs of the `example-robot-data` package (BSD-3; the extra
`pip install 'mademos[robots]'`). Nothing of theirs is copied into mademos: the names below
point into the installed package."""

from __future__ import annotations

import importlib.metadata
from pathlib import Path

from mademos.errors import ConfigError

PACKAGE = "example-robot-data"
ROBOTS_DIR = "cmeel.prefix/share/example-robot-data/robots"
INSTALL_HINT = "pip install 'mademos[robots]'"

# name -> (URDF inside the package's robots folder, what it is)
REAL_ROBOTS: dict[str, tuple[str, str]] = {
    "go1": ("go1_description/urdf/go1.urdf", "Unitree Go1 quadruped, 12 motors"),
    "g1": ("g1_description/urdf/g1_29dof_rev_1_0.urdf", "Unitree G1 humanoid, 29 motors"),
    "b1_z1": ("b1_description/urdf/b1-z1.urdf", "Unitree B1 quadruped with a Z1 arm, 19 motors"),
    "a1": ("a1_description/urdf/a1.urdf", "Unitree A1 quadruped, 12 motors"),
    "go2": ("go2_description/urdf/go2.urdf", "Unitree Go2 quadruped, 12 motors"),
    "b1": ("b1_description/urdf/b1.urdf", "Unitree B1 quadruped, 12 motors"),
    "anymal_c": ("anymal_c_simple_description/urdf/anymal.urdf", "ANYbotics ANYmal C, 12 motors"),
    "solo12": ("solo_description/robots/solo12.urdf", "ODRI Solo12 quadruped, 12 motors"),
}


def robots_dir() -> Path:
    """The installed package's robots folder; a ConfigError that says how to install it."""
    try:
        distribution = importlib.metadata.distribution(PACKAGE)
    except importlib.metadata.PackageNotFoundError:
        raise ConfigError(
            f"the real robots ({', '.join(REAL_ROBOTS)}) come from the {PACKAGE} package, "
            f"which is not installed: {INSTALL_HINT}"
        ) from None
    folder = Path(str(distribution.locate_file(ROBOTS_DIR)))
    if not folder.is_dir():
        raise ConfigError(f"{PACKAGE} is installed but has no {ROBOTS_DIR}: reinstall it")
    return folder


def real_robot_urdf(name: str) -> Path:
    """The URDF file of real robot `name`."""
    if name not in REAL_ROBOTS:
        raise ConfigError(f"unknown real robot '{name}'; choose one of {', '.join(REAL_ROBOTS)}")
    return robots_dir() / REAL_ROBOTS[name][0]
