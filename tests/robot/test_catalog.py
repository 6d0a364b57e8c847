"""Real robots by name from example-robot-data, and one clear line where it is missing."""

from __future__ import annotations

import pytest

from mademos.errors import ConfigError
from mademos.robot import Robot, catalog
from tests.real_robots import needs_real_robots


def test_every_real_robot_names_a_urdf_of_the_package():
    needs_real_robots()
    for name in catalog.REAL_ROBOTS:
        assert catalog.real_robot_urdf(name).is_file(), name


def test_a_real_robot_resolves_by_name():
    needs_real_robots()
    robot = Robot.resolve("g1")
    assert robot.name == "g1" and robot.num_motors == 29


def test_without_the_package_naming_one_says_how_to_install_it(monkeypatch):
    monkeypatch.setattr(catalog, "PACKAGE", "example-robot-data-not-installed")
    with pytest.raises(ConfigError, match=r"pip install 'mademos\[robots\]'"):
        Robot.resolve("go1")


def test_an_unknown_name_lists_the_robots():
    with pytest.raises(ConfigError, match="not a real one \\(go1, g1, b1_z1"):
        Robot.resolve("hexapod")
