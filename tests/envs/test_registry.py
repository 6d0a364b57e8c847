"""The env registry: registered configs, another robot put into a registered env, and env
YAML files that restate no default."""

from __future__ import annotations

import pytest

from mademos.config import load_yaml, merge, to_dict
from mademos.envs.config import EnvConfig, RewardConfig
from mademos.envs.registry import env_config, env_config_dir, load_env_dict
from mademos.envs.robot_description import describe

TWO_LEGS = [
    ("l_hip", "revolute", "base", "l_thigh"),
    ("l_knee", "revolute", "l_thigh", "l_shin"),
    ("r_hip", "revolute", "base", "r_thigh"),
    ("r_knee", "revolute", "r_thigh", "r_shin"),
]


def test_a_registered_env_keeps_its_own_robot_settings():
    config = env_config("humanoid_terrain", {"robot": "humanoid"})
    assert "left_knee" in config.gait.joints
    assert config.termination.contact_links == ["pelvis", "torso"]
    assert config.rewards.scales["gait_contact"] > 0


def test_another_robot_gets_its_own_derived_sections_instead_of_the_envs(write_urdf):
    path = str(write_urdf(TWO_LEGS))
    config = env_config("humanoid_terrain", {"robot": path, "commands": {"forward_velocity": 0.3}})
    derived = describe(path)
    assert config.robot == path
    # the humanoid's feet, gait and terminations are gone, the URDF's derived ones in their place
    assert config.feet == derived["feet"] == ["l_shin", "r_shin"]
    assert set(config.gait.feet) == set(derived["feet"]) and "left_knee" not in config.gait.joints
    assert config.termination.contact_links == derived["termination"]["contact_links"]
    assert config.default_angles == derived["default_angles"]
    assert config.rewards.scales["gait_contact"] == RewardConfig().scales["gait_contact"]
    # what is not about the robot stays: the terrain, randomization and the given command
    assert config.terrain.max_step == 0.08 and config.domain_rand.variants == 8
    assert config.commands.forward_velocity == 0.3
    assert env_config("terrain", {"urdf": path}) == env_config("_terrain", {"robot": path})


def restated(data, under, path=""):
    """The dotted keys of `data` whose value is already the one in `under`."""
    found = []
    for key, value in data.items():
        below = under.get(key) if isinstance(under, dict) else None
        if isinstance(value, dict) and value and isinstance(below, dict):
            found += restated(value, below, f"{path}{key}.")
        elif key in under and below == value:
            found.append(f"{path}{key}")
    return found


def test_restated_finds_a_value_equal_to_the_one_beneath_and_only_that():
    under = {"robot": "quadruped", "gait": {"period": 0.5, "duty": 0.5}, "terrain": None}
    data = {"robot": "quadruped", "gait": {"period": 0.8, "duty": 0.5}, "terrain": {}}
    assert restated(data, under) == ["robot", "gait.duty"]


@pytest.mark.parametrize("path", sorted(env_config_dir().glob("*.yaml")), ids=lambda p: p.stem)
def test_env_yaml_holds_only_differences_from_what_it_extends(path):
    """Defaults live in the dataclasses; a file says only what its env changes in them or in
    the env it extends."""
    data = load_yaml(path)
    parent = data.pop("extends", None)
    under = to_dict(EnvConfig())
    if parent is not None:
        under = merge(under, load_env_dict(parent))
    assert restated(data, under) == []
