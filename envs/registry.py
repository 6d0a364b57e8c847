"""Registered environments: one YAML file per env in `configs/envs/`, built by `make`."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

from mademos.config import build, load_yaml, merge, to_dict
from mademos.env_names import env_config_dir, registered
from mademos.envs.config import EnvConfig, SimConfig
from mademos.envs.locomotion import LocomotionEnv
from mademos.envs.robot_description import describe
from mademos.errors import ConfigError
from mademos.robot import BUNDLED, Robot

CUSTOM = "terrain"  # make("terrain", urdf=PATH): any URDF on the default terrain env
BASE_OF_CUSTOM = "_terrain"
# env config sections that describe one robot: dropped when an env is given another robot
ROBOT_SPECIFIC = ("branches", "feet", "default_angles", "base_height", "gait", "termination")
# an env file's section of training settings, as a training config file writes them (e.g.
# `runner: {total_steps: ...}`): what this env needs to learn, under whatever the user gives
TRAINING_SECTION = "train"
NOT_TRAINING_SETTINGS = ("algo", "env", "env_name")


def load_env_dict(name_or_path: str | Path) -> dict[str, Any]:
    """The raw config dict of a registered env or an env YAML file, `extends:` resolved."""
    path = Path(name_or_path)
    if path.suffix not in (".yaml", ".yml"):
        if str(name_or_path) not in [*registered(), BASE_OF_CUSTOM]:
            raise ConfigError(
                f"unknown env '{name_or_path}'; registered: {', '.join(registered())}"
            )
        path = env_config_dir() / f"{name_or_path}.yaml"
    if not path.is_file():
        raise ConfigError(f"env config file {path} does not exist")
    data = load_yaml(path)
    parent = data.pop("extends", None)
    if parent is not None:
        parent_path = path.parent / f"{parent}.yaml"
        data = merge(load_env_dict(parent_path if parent_path.exists() else parent), data)
    return data


def training_defaults(name: str) -> dict[str, Any]:
    """The training settings env `name`'s file gives (its `train:` section, `extends:`
    resolved; empty where it gives none), nested as in a training config file."""
    data = load_env_dict(BASE_OF_CUSTOM if name == CUSTOM else name)
    section = data.get(TRAINING_SECTION) or {}
    if not isinstance(section, Mapping):
        raise ConfigError(
            f"env '{name}': `{TRAINING_SECTION}:` must be a mapping of training settings "
            f"(e.g. runner: {{total_steps: 30000000}}), got {section!r}"
        )
    named = [key for key in NOT_TRAINING_SETTINGS if key in section]
    if named:
        raise ConfigError(
            f"env '{name}': `{TRAINING_SECTION}:` sets how to train on the env; it cannot name "
            f"{', '.join(named)}"
        )
    return dict(section)


def env_config(name: str, overrides: dict[str, Any] | None = None) -> EnvConfig:
    """The typed config of env `name` with nested `overrides` merged in.

    An override `robot` (or `urdf`) naming another robot than the env's drops the env's
    robot-specific sections first (`ROBOT_SPECIFIC`: they name the other robot's joints and
    links). A bundled robot's pose file fills in the pose settings left unset, so that the
    config holds the pose it builds. Any other robot (a real one by name, or a URDF) gets
    everything robot-specific derived from its URDF (`robot_description.describe`: pose,
    gains, feet, gait, terminations, size-scaled settings), under whatever the env file and
    the overrides say: any part given there wins.
    """
    overrides = dict(overrides or {})
    urdf = overrides.pop("urdf", None)
    if urdf is not None:
        overrides["robot"] = str(urdf)
    data = load_env_dict(BASE_OF_CUSTOM if name == CUSTOM else name)
    data.pop(TRAINING_SECTION, None)
    robot = overrides.get("robot")
    if robot is not None and robot != data.get("robot", EnvConfig.robot):
        data = {key: value for key, value in data.items() if key not in ROBOT_SPECIFIC}
    given = merge(data, overrides)
    robot = given.get("robot", EnvConfig.robot)
    if robot not in BUNDLED:
        given = merge(_derived(robot, given), given)
    # on top of the dataclass defaults, so that an override of one entry of a mapping (one
    # reward scale) keeps the others
    data = merge(to_dict(EnvConfig()), given)
    if data["robot"] in BUNDLED:
        pose = Robot.bundled_pose(data["robot"])
        # an override of some angles keeps the pose file's others
        angles = {**pose.pop("default_angles", {}), **(data.get("default_angles") or {})}
        data.update({key: value for key, value in pose.items() if data.get(key) is None})
        data["default_angles"] = angles
    return build(EnvConfig, data, where=f"env '{name}'")


def _derived(robot: str, given: dict[str, Any]) -> dict[str, Any]:
    """The derived sections for `robot`, from what the env and overrides `given` fix."""
    sim = {**to_dict(SimConfig()), **(given.get("sim") or {})}
    return describe(
        robot,
        timestep=sim["timestep"],
        control_period=sim["timestep"] * sim["substeps"],
        drop_height=sim["drop_height"],
        feet=given.get("feet"),
        branches=given.get("branches"),
        terrain=given.get("terrain") is not None,
        mesh_collisions=(given.get("sim") or {}).get("mesh_collisions"),
    )


def make(
    name: str,
    num_envs: int = 1,
    seed: int | None = None,
    render_mode: str | None = None,
    autoreset_mode: str = "SameStep",
    **overrides: Any,
) -> LocomotionEnv:
    """A batched env of `num_envs` robots (a `gymnasium.vector.VectorEnv`).

    Args:
        name: a registered env, `terrain` (with `urdf=PATH`) or a path to an env YAML file.
        render_mode: None or `rgb_array`.
        autoreset_mode: Gymnasium's `SameStep` or `NextStep` (`gymnasium.vector.AutoresetMode`).
        overrides: nested config values, e.g. `sim={"nthread": 1}`, `terrain=None`.
    """
    config = env_config(name, overrides)
    return LocomotionEnv(
        config,
        num_envs=num_envs,
        seed=seed,
        name=Path(str(name)).stem,
        render_mode=render_mode,
        autoreset_mode=autoreset_mode,
    )
