"""SO(3) exp/log and the elementary rotations against the lecture notes' Rot(x|y|z, theta)."""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest

from cell.kinematics import inv_transform, pose_error, rotation_exp, rotation_log
from cell.kinematics.transforms import rotx, roty, rotz, trans

ANGLES = [-3.0, -1.2, -1e-6, 0.0, 1e-9, 0.4, 2.5, math.pi - 1e-7]


def _notes_rot(axis: str, t: float) -> np.ndarray:
    """Rot(x|y|z, theta) as printed in the notes (HOMOGENEOUS TRANSFORMATIONS, Rotational Matrix)."""
    c, s = math.cos(t), math.sin(t)
    return {
        "x": np.array([[1, 0, 0], [0, c, -s], [0, s, c]]),
        "y": np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]]),
        "z": np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]]),
    }[axis]


@pytest.mark.parametrize("axis", ["x", "y", "z"])
@pytest.mark.parametrize("angle", ANGLES)
def test_exp_of_axis_vector_is_notes_rotation(axis: str, angle: float) -> None:
    w = np.zeros(3)
    w["xyz".index(axis)] = angle
    R = _notes_rot(axis, angle)
    np.testing.assert_allclose(rotation_exp(w), R, atol=1e-15)
    np.testing.assert_allclose({"x": rotx, "y": roty, "z": rotz}[axis](angle)[:3, :3], R, atol=1e-15)
    np.testing.assert_allclose(rotation_log(R), w, atol=1e-9 if abs(angle) > 3.1 else 1e-14)


@pytest.mark.parametrize("seed", range(20))
@pytest.mark.parametrize("angle", [1e-8, 1e-3, 1.0, 3.0, math.pi - 1e-9])
def test_log_inverts_exp_for_random_axes(seed: int, angle: float) -> None:
    axis = np.random.default_rng(seed).normal(size=3)
    w = angle * axis / np.linalg.norm(axis)
    R = rotation_exp(w)
    np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-15)
    np.testing.assert_allclose(rotation_exp(rotation_log(R)), R, atol=1e-12)


def test_pose_error_and_inverse() -> None:
    T = trans(0.1, -0.2, 0.3) @ rotz(0.4) @ rotx(-0.7)
    np.testing.assert_allclose(inv_transform(T) @ T, np.eye(4), atol=1e-15)
    T2 = trans(0.05, 0.0, 0.0) @ T @ rotz(0.0)
    err = pose_error(T2, T)
    np.testing.assert_allclose(err, [0.05, 0, 0, 0, 0, 0], atol=1e-15)
    small = rotation_exp([0.0, 0.0, 1e-3]) @ T[:3, :3]
    T3 = T.copy()
    T3[:3, :3] = small
    np.testing.assert_allclose(pose_error(T3, T)[3:], [0, 0, 1e-3], atol=1e-15)


def test_kinematics_imports_neither_controllers_nor_mujoco() -> None:
    code = (
        "import sys, cell.kinematics; "
        "print(sorted(m for m in sys.modules if m.split('.')[0] in ('controllers', 'mujoco')))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"
