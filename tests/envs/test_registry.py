"""The env registry: registered configs, and another robot put into a registered env."""

from __future__ import annotations

from mademos.envs.config import GaitConfig, RewardConfig, TerminationConfig
from mademos.envs.registry import env_config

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


def test_another_robot_drops_the_env_robot_specific_sections(write_urdf):
    path = str(write_urdf(TWO_LEGS))
    config = env_config("humanoid_terrain", {"robot": path, "commands": {"forward_velocity": 0.3}})
    assert config.robot == path
    assert config.gait == GaitConfig() and config.termination == TerminationConfig()
    assert config.feet is None and config.branches is None
    assert config.rewards.scales == {**RewardConfig().scales, "gait_contact": 0.0}
    # what is not about the robot stays: the terrain, randomization and the given command
    assert config.terrain.max_step == 0.08 and config.domain_rand.variants == 8
    assert config.commands.forward_velocity == 0.3
    assert env_config("terrain", {"urdf": path}) == env_config("_terrain", {"robot": path})
