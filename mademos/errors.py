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


class UnknownAgentError(MademosError, KeyError):
    """An agent name that is not one of the env's agents (a KeyError, as for a dict lookup).

    Args:
        agent: the name asked for.
        agents: the env's agents.
    """

    def __init__(self, agent: object, agents: list[str]):
        self.agent, self.agents = agent, list(agents)
        super().__init__(f"unknown agent {agent!r}; agents: {', '.join(self.agents)}")

    def __str__(self) -> str:  # KeyError would print the message's repr
        return str(self.args[0])
