"""ISO 9283 pose accuracy and pose repeatability: the test cube, its five poses and the formulas.

ISO 9283 (Manipulating industrial robots - Performance criteria and related test methods):
- test cube (clause 6): edges parallel to the base axes; the poses lie on the diagonal plane
  C1-C2-C7-C8; P1 at the centre of the cube, P2..P5 on the plane's diagonals at 10 % of the
  diagonal's length from the corners C1, C2, C7, C8 (so P_k = P1 + 0.8 (C_k - P1));
- 30 cycles, each visiting P1, P5, P4, P3, P2 in that order (7.2);
- pose accuracy AP_P = sqrt((xbar - xc)^2 + (ybar - yc)^2 + (zbar - zc)^2), the distance of the
  barycentre of the attained positions from the commanded position; AP_a = abar - ac and the
  same for b and c (orientation, 7.2.1);
- pose repeatability RP_l = lbar + 3 S_l with l_j = |x_j - xbar| the distance of attained
  position j from the barycentre and S_l = sqrt(sum (l_j - lbar)^2 / (n - 1)); RP_a = +-3 S_a
  (7.2.2).
Here a, b, c are the rotations about the base x, y, z axes that take the commanded orientation
to the attained one (the rotation vector of R_attained R_commanded^T, the angle differences for
the small deviations of a test).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from cell.kinematics.transforms import rotation_log

CYCLES = 30               # ISO 9283, 7.2.1: cycles of the pose test
CORNER_FRACTION = 0.10    # ISO 9283, clause 6: P2..P5 at 10 % of the diagonal from the corners
POSE_NAMES = ("P1", "P2", "P3", "P4", "P5")
CYCLE_ORDER = (0, 4, 3, 2, 1)   # ISO 9283, 7.2.1: P1 -> P5 -> P4 -> P3 -> P2 in each cycle

# Corners C1, C2, C7, C8 of the diagonal plane, as signs of the half side from the centre: C1-C2
# an edge of the bottom face along x, C7-C8 the opposite edge of the top face.
_PLANE_CORNERS = np.array([[-1.0, -1.0, -1.0], [1.0, -1.0, -1.0], [1.0, 1.0, 1.0], [-1.0, 1.0, 1.0]])


@dataclass(frozen=True)
class PoseCharacteristics:
    """ISO 9283 figures of one test pose (m and rad)."""

    ap_m: float                      # AP_P
    ap_xyz_m: NDArray[np.float64]    # (AP_x, AP_y, AP_z) = barycentre - commanded
    rp_m: float                      # RP_l = lbar + 3 S_l
    l_mean_m: float                  # lbar
    s_l_m: float                     # S_l
    ap_abc_rad: NDArray[np.float64]  # (AP_a, AP_b, AP_c)
    rp_abc_rad: NDArray[np.float64]  # (RP_a, RP_b, RP_c) = 3 S_a, 3 S_b, 3 S_c
    barycentre_m: NDArray[np.float64]


def cube_corners(centre: ArrayLike, side: float) -> NDArray[np.float64]:
    """(4, 3) corners C1, C2, C7, C8 of the test plane of a cube (base frame, m)."""
    return np.asarray(centre, dtype=float) + 0.5 * side * _PLANE_CORNERS


def cube_positions(centre: ArrayLike, side: float) -> NDArray[np.float64]:
    """(5, 3) positions of P1..P5: the centre, then 10 % of the diagonal in from C1, C2, C7, C8."""
    c = np.asarray(centre, dtype=float)
    corners = cube_corners(c, side)
    # The plane's diagonals run C1-C7 and C2-C8 through the centre: 10 % of the diagonal from a
    # corner is 20 % of the way from the corner to the centre.
    return np.vstack([c, corners + 2.0 * CORNER_FRACTION * (c - corners)])


def cube_poses(centre: ArrayLike, side: float, rotation: ArrayLike = np.eye(3)) -> NDArray[np.float64]:
    """(5, 4, 4) commanded poses base_T_tcp at P1..P5, all with the same orientation `rotation`."""
    poses = np.tile(np.eye(4), (5, 1, 1))
    poses[:, :3, :3] = np.asarray(rotation, dtype=float)
    poses[:, :3, 3] = cube_positions(centre, side)
    return poses


def pose_accuracy_m(commanded: ArrayLike, attained: ArrayLike) -> tuple[float, NDArray[np.float64]]:
    """(AP_P, (AP_x, AP_y, AP_z)) of attained positions (n, 3) against the commanded one (3,)."""
    delta = np.mean(np.asarray(attained, dtype=float), axis=0) - np.asarray(commanded, dtype=float)
    return float(np.linalg.norm(delta)), delta


def pose_repeatability_m(attained: ArrayLike) -> tuple[float, float, float]:
    """(RP_l, lbar, S_l) of attained positions (n, 3), n >= 2."""
    x = np.asarray(attained, dtype=float)
    if x.ndim != 2 or x.shape[0] < 2 or x.shape[1] != 3:
        raise ValueError(f"repeatability needs at least 2 positions of 3 coordinates, got {x.shape}")
    lengths = np.linalg.norm(x - x.mean(axis=0), axis=1)
    l_mean = float(lengths.mean())
    s_l = float(np.sqrt(np.sum((lengths - l_mean) ** 2) / (len(lengths) - 1)))
    return l_mean + 3.0 * s_l, l_mean, s_l


def orientation_deviation_rad(commanded: ArrayLike, attained: ArrayLike) -> NDArray[np.float64]:
    """(n, 3) angles (a, b, c) about the base x, y, z of each attained rotation (n, 3, 3) from the
    commanded one (3, 3)."""
    Rc = np.asarray(commanded, dtype=float)
    return np.array([rotation_log(R @ Rc.T) for R in np.asarray(attained, dtype=float)])


def pose_characteristics(commanded: ArrayLike, attained: ArrayLike) -> PoseCharacteristics:
    """ISO 9283 AP and RP (position and orientation) of attained poses (n, 4, 4) at one commanded
    pose (4, 4)."""
    Tc = np.asarray(commanded, dtype=float)
    Ta = np.asarray(attained, dtype=float)
    ap, ap_xyz = pose_accuracy_m(Tc[:3, 3], Ta[:, :3, 3])
    rp, l_mean, s_l = pose_repeatability_m(Ta[:, :3, 3])
    abc = orientation_deviation_rad(Tc[:3, :3], Ta[:, :3, :3])
    return PoseCharacteristics(ap_m=ap, ap_xyz_m=ap_xyz, rp_m=rp, l_mean_m=l_mean, s_l_m=s_l,
                               ap_abc_rad=abc.mean(axis=0),
                               rp_abc_rad=3.0 * abc.std(axis=0, ddof=1),
                               barycentre_m=Ta[:, :3, 3].mean(axis=0))
