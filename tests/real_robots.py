"""Shared by the tests of the real robots: the three named ones, and a primitive-shape legged
URDF to break on purpose."""

from __future__ import annotations

import importlib.metadata
import os

import pytest

NAMED = ("go1", "g1", "b1_z1")
ENVS = {"go1": "go1_flat", "g1": "g1_flat", "b1_z1": "b1_z1_flat"}


def needs_real_robots() -> None:
    """Skips where example-robot-data is missing, except in CI, which installs it (the
    `robots` extra): there a missing package fails the test."""
    try:
        importlib.metadata.distribution("example-robot-data")
    except importlib.metadata.PackageNotFoundError:
        if os.environ.get("CI"):
            raise
        pytest.skip("example-robot-data is not installed (pip install 'mademos[robots]')")


INERTIA = (
    '<inertial><mass value="{m}"/>'
    '<inertia ixx="{i}" ixy="0" ixz="0" iyy="{i}" iyz="0" izz="{i}"/></inertial>'
)
BOX = '<collision><geometry><box size="{x} {y} {z}"/></geometry></collision>'
CAPSULE = (  # ends short of the next joint, so that the sphere foot is the lowest point
    '<collision><origin xyz="0 0 -0.065"/><geometry><cylinder radius="0.015" length="0.1"/>'
    "</geometry></collision>"
)


def quadruped_urdf(keel: float | None = None, legs: bool = True) -> str:
    """A 4 kg box body on four two-joint legs (hip and knee pitch, 0.15 m segments, sphere
    feet); `keel`: a fixed plate hanging this far [m] below the body's centre; `legs=False`:
    one arm pointing up instead of the legs."""
    body = INERTIA.format(m=4.0, i=0.05) + BOX.format(x=0.4, y=0.2, z=0.08)
    parts = [f'<link name="body">{body}</link>']
    if keel is not None:
        parts.append(
            f'<link name="keel">{INERTIA.format(m=0.1, i=0.001)}'
            f'<collision><origin xyz="0 0 {-keel + 0.01}"/><geometry><box size="0.1 0.1 0.02"/>'
            "</geometry></collision></link>"
            '<joint name="keel_mount" type="fixed"><parent link="body"/><child link="keel"/>'
            "</joint>"
        )
    corners = {"FL": (0.18, 0.12), "FR": (0.18, -0.12), "RL": (-0.18, 0.12), "RR": (-0.18, -0.12)}
    if not legs:
        corners = {"arm": (0.0, 0.0)}
    for name, (x, y) in corners.items():
        z, up = (-0.04, "") if legs else (0.04, ' rpy="3.14159 0 0"')
        parts += [
            f'<link name="{name}_thigh">{INERTIA.format(m=0.3, i=0.001)}{CAPSULE}</link>',
            f'<link name="{name}_shin">{INERTIA.format(m=0.2, i=0.001)}{CAPSULE}</link>',
            f'<link name="{name}_foot">{INERTIA.format(m=0.05, i=0.0001)}'
            '<collision><geometry><sphere radius="0.02"/></geometry></collision></link>',
            f'<joint name="{name}_hip" type="revolute"><parent link="body"/>'
            f'<child link="{name}_thigh"/><origin xyz="{x} {y} {z}"{up}/><axis xyz="0 1 0"/>'
            '<limit lower="-1.5" upper="1.5" effort="20" velocity="20"/></joint>',
            f'<joint name="{name}_knee" type="revolute"><parent link="{name}_thigh"/>'
            f'<child link="{name}_shin"/><origin xyz="0 0 -0.15"/><axis xyz="0 1 0"/>'
            '<limit lower="-2.5" upper="0" effort="20" velocity="20"/></joint>',
            f'<joint name="{name}_ankle" type="fixed"><parent link="{name}_shin"/>'
            f'<child link="{name}_foot"/><origin xyz="0 0 -0.15"/></joint>',
        ]
    return f'<?xml version="1.0"?>\n<robot name="boxdog">{"".join(parts)}</robot>\n'
