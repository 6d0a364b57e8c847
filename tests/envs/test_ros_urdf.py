"""A URDF as ROS packages write them (transmissions, frame-link feet, continuous joints)
becomes a working env."""

from __future__ import annotations

import warnings

import numpy as np

from mademos.envs import make
from tests.robot.test_robot import humanoid_legs_with_sole_frames
from tests.robot.test_urdf import TRANSMISSION


def test_a_ros_style_urdf_builds_and_steps_without_warnings(write_urdf):
    text = humanoid_legs_with_sole_frames(("head_spin", "continuous", "pelvis", "head"))
    path = write_urdf(text.replace('<robot name="test">', '<robot name="test">' + TRANSMISSION))
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)  # none from the continuous joint
        env = make("terrain", urdf=path, num_envs=2)
        assert env.robot.feet == ("l_foot", "r_foot")
        env.reset(seed=0)
        for _ in range(5):
            obs, reward, *_ = env.step(np.zeros((2, env.robot.num_motors)))
    assert np.isfinite(obs).all() and np.isfinite(reward).all()
