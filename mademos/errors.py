"""Errors that users see: one clear message naming what is wrong and where."""

from __future__ import annotations


class MademosError(Exception):
    """Base of every error a user-facing entry point reports (the CLI exits with status 2)."""


class UrdfError(MademosError):
    """A URDF that cannot be turned into a robot.

    Args:
        path: the URDF file.
        message: what is wrong, naming the offending element (link, joint, mesh).
    """

    def __init__(self, path: str, message: str):
        self.path = str(path)
        super().__init__(f"{self.path}: {message}")


class ConfigError(MademosError):
    """A config value that is missing, unknown or out of range; the message names the key."""
