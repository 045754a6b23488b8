"""Rigid transforms used by the kinematics: elementary rotations, SO(3) exp/log, pose error.

Homogeneous transforms are (4, 4) float arrays, rotations (3, 3). Angles in radians, lengths in m.
The rotation logarithm is the axis-angle vector w with R = exp([w]x) (Rodrigues' formula).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

# Below this angle (rad) the log/exp use their Taylor series: sin(x)/x has relative error
# ~x^4/120 < 1e-18 there, so the series is exact to double precision.
_SMALL_ANGLE_RAD = 1e-4


def rotx(angle: float) -> NDArray[np.float64]:
    """Rotation about x by `angle` rad, as a (4, 4) homogeneous transform."""
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[1.0, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])


def roty(angle: float) -> NDArray[np.float64]:
    """Rotation about y by `angle` rad, as a (4, 4) homogeneous transform."""
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, 0, s, 0], [0, 1.0, 0, 0], [-s, 0, c, 0], [0, 0, 0, 1.0]])


def rotz(angle: float) -> NDArray[np.float64]:
    """Rotation about z by `angle` rad, as a (4, 4) homogeneous transform."""
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1.0, 0], [0, 0, 0, 1.0]])


def trans(x: float, y: float, z: float) -> NDArray[np.float64]:
    """Pure translation by (x, y, z) m, as a (4, 4) homogeneous transform."""
    T = np.eye(4)
    T[:3, 3] = (x, y, z)
    return T


def inv_transform(T: ArrayLike) -> NDArray[np.float64]:
    """Inverse of a rigid transform: [R^T, -R^T p]."""
    T = np.asarray(T, dtype=float)
    out = np.eye(4)
    out[:3, :3] = T[:3, :3].T
    out[:3, 3] = -T[:3, :3].T @ T[:3, 3]
    return out


def rotation_log(R: ArrayLike) -> NDArray[np.float64]:
    """Axis-angle vector w (rad) with exp([w]x) = R; |w| in [0, pi].

    Near pi the axis is taken from the symmetric part R + R^T (the antisymmetric part vanishes).
    """
    R = np.asarray(R, dtype=float)
    cos_angle = np.clip(0.5 * (R[0, 0] + R[1, 1] + R[2, 2] - 1.0), -1.0, 1.0)
    vee = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    sin_angle = 0.5 * float(np.linalg.norm(vee))
    angle = float(np.arctan2(sin_angle, cos_angle))
    if angle < _SMALL_ANGLE_RAD:
        return 0.5 * (1.0 + angle * angle / 6.0) * vee
    if cos_angle > -0.9:
        return (angle / (2.0 * sin_angle)) * vee
    # Close to pi: R = I + (1 - cos) (a a^T - I) + sin [a]x, so a a^T from the symmetric part.
    B = 0.5 * (R + R.T) - cos_angle * np.eye(3)
    k = int(np.argmax(np.diag(B)))
    axis = B[:, k] / np.sqrt(max(B[k, k], 1e-300))
    axis /= np.linalg.norm(axis)
    if np.dot(axis, vee) < 0.0:
        axis = -axis
    return angle * axis


def rotation_exp(w: ArrayLike) -> NDArray[np.float64]:
    """Rotation matrix exp([w]x) for an axis-angle vector w (rad), Rodrigues' formula."""
    w = np.asarray(w, dtype=float)
    angle = float(np.linalg.norm(w))
    K = np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])
    if angle < _SMALL_ANGLE_RAD:
        a, b = 1.0 - angle**2 / 6.0, 0.5 - angle**2 / 24.0
    else:
        a, b = np.sin(angle) / angle, (1.0 - np.cos(angle)) / angle**2
    return np.eye(3) + a * K + b * (K @ K)


def pose_error(T_target: ArrayLike, T: ArrayLike) -> NDArray[np.float64]:
    """6-vector [p_target - p; log(R_target R^T)] in the world frame (m, rad).

    Zero iff the poses are equal; its derivative along q is the geometric Jacobian to first order.
    """
    T_target = np.asarray(T_target, dtype=float)
    T = np.asarray(T, dtype=float)
    err = np.empty(6)
    err[:3] = T_target[:3, 3] - T[:3, 3]
    err[3:] = rotation_log(T_target[:3, :3] @ T[:3, :3].T)
    return err
