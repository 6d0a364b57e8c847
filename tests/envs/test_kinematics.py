"""Base and joint readout: quaternions to rotation matrices, as MuJoCo computes them."""

from __future__ import annotations

import mujoco
import numpy as np

from mademos.envs.kinematics import projected_gravity, quat_to_matrix


def test_quat_to_matrix_matches_mujoco():
    quats = np.random.default_rng(0).normal(size=(64, 4))
    quats /= np.linalg.norm(quats, axis=1, keepdims=True)
    expected = np.empty((64, 9))
    for quat, matrix in zip(quats, expected, strict=True):
        mujoco.mju_quat2Mat(matrix, quat)
    np.testing.assert_allclose(quat_to_matrix(quats), expected.reshape(64, 3, 3), atol=1e-12)


def test_projected_gravity_of_an_upright_and_a_tipped_base():
    upright = quat_to_matrix(np.array([[1.0, 0.0, 0.0, 0.0]]))
    np.testing.assert_allclose(projected_gravity(upright), [[0.0, 0.0, -1.0]])
    half = np.sqrt(0.5)
    rolled = quat_to_matrix(np.array([[half, half, 0.0, 0.0]]))  # 90 degrees about x
    np.testing.assert_allclose(projected_gravity(rolled), [[0.0, -1.0, 0.0]], atol=1e-12)
