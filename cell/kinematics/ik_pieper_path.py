"""Pieper's closed-form IK for a whole path at once: the branch nearest the previous point.

The same decoupled solution as cell.kinematics.ik_pieper (wrist centre, shoulder and elbow
branches, then the wrist from R36), computed with numpy over every path point and all eight
branches together; then, point after point, the solution nearest the previous point is picked
by that module's own placement (2 pi equivalents inside the joint limits) and de-duplication.
A straight-line move needs the nearest branch at each of its path points, so its IK costs one
vectorised pass instead of one Python solve per point (cell.trajectory.linear).

Where the per-point solver takes a special path (a wrist centre on axis 1, the wrist
singularity sin(theta5) = 0, a point out of reach or with every branch outside the joint
limits), this returns None for the caller to solve point by point, which gives that solver's
answer and its error message. Elsewhere the result equals the per-point solver's to rounding
(the same formulas in numpy instead of `math`; tests/test_kinematics_ik_pieper_path.py).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from cell.kinematics.dh import DHRobot
from cell.kinematics.ik_pieper import (_REACH_TOL_M, _SAME_SOLUTION_RAD, _TABLE_TOL, _TWO_PI,
                                       _WRIST_SINGULAR_SIN, _constants, _wrap)
from cell.kinematics.transforms import inv_transform


def _link_rotations(alpha: float, theta: NDArray[np.float64]) -> NDArray[np.float64]:
    """Rz(theta) Rx(alpha) of a DH link, (..., 3, 3), as DHLink.transform builds its rotation."""
    ct, st = np.cos(theta), np.sin(theta)
    ca, sa = math.cos(alpha), math.sin(alpha)
    R = np.empty(theta.shape + (3, 3))
    R[..., 0, 0], R[..., 0, 1], R[..., 0, 2] = ct, -st * ca, st * sa
    R[..., 1, 0], R[..., 1, 1], R[..., 1, 2] = st, ct * ca, -ct * sa
    R[..., 2, 0], R[..., 2, 1], R[..., 2, 2] = 0.0, sa, ca
    return R


def _rz(theta: NDArray[np.float64]) -> NDArray[np.float64]:
    c, s = np.cos(theta), np.sin(theta)
    R = np.zeros(theta.shape + (3, 3))
    R[..., 0, 0], R[..., 0, 1], R[..., 1, 0], R[..., 1, 1], R[..., 2, 2] = c, -s, s, c, 1.0
    return R


def _rx_quarter(sign: float) -> NDArray[np.float64]:
    return np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -sign], [0.0, sign, 0.0]])


def raw_branches(robot: DHRobot, poses: NDArray[np.float64]
                 ) -> tuple[NDArray[np.float64], NDArray[np.bool_]] | None:
    """Every closed-form branch at each pose: joints (m, 8, 6) wrapped into [-pi, pi) and which
    are real (m, 8), in the per-point solver's order (shoulder, elbow, wrist flip); None where
    that solver takes a special path at any pose (module docstring)."""
    k = _constants(robot)
    M = inv_transform(robot.base) @ poses @ inv_transform(robot.tool) @ k.c6_inv
    p = M[:, :3, 3]
    px, py, pz = p[:, 0], p[:, 1], p[:, 2]
    r = np.hypot(px, py)
    if np.any(r + _REACH_TOL_M < abs(k.e)) or np.any(r < _TABLE_TOL):
        return None
    phi = np.arctan2(py, px)
    g = np.arcsin(np.clip(-k.s1 * k.e / r, -1.0, 1.0))
    t1 = np.stack([phi - g, phi - math.pi + g], axis=1)                       # (m, 2)
    x1 = np.cos(t1) * px[:, None] + np.sin(t1) * py[:, None] - k.a1
    y1 = np.broadcast_to((k.s1 * (pz - k.d1))[:, None], x1.shape)
    rho = np.hypot(x1, y1)
    arm_ok = (rho <= k.a2 + k.l3 + _REACH_TOL_M) & (rho >= abs(k.a2 - k.l3) - _REACH_TOL_M)
    if not np.all(arm_ok.any(axis=1)):
        return None
    c_psi = np.clip((rho * rho - k.a2 ** 2 - k.l3 ** 2) / (2.0 * k.a2 * k.l3), -1.0, 1.0)
    psi0 = np.arccos(c_psi)
    psi = np.stack([psi0, -psi0], axis=2)                                      # (m, 2, 2)
    t2 = (np.arctan2(y1, x1)[..., None]
          - np.arctan2(k.l3 * np.sin(psi), k.a2 + k.l3 * np.cos(psi)))
    t3 = psi + k.beta
    t1b = np.broadcast_to(t1[..., None], t2.shape)
    L, off = k.links, k.offsets
    R03 = (_link_rotations(L[0].alpha, (t1b - off[0]) + off[0])
           @ _link_rotations(L[1].alpha, (t2 - off[1]) + off[1])
           @ _link_rotations(L[2].alpha, (t3 - off[2]) + off[2]))              # (m, 2, 2, 3, 3)
    R36 = np.swapaxes(R03, -1, -2) @ M[:, None, None, :3, :3]
    c5 = -k.s4 * k.s5 * R36[..., 2, 2]
    s5_abs = np.hypot(R36[..., 0, 2], R36[..., 1, 2])
    if np.any((s5_abs < _WRIST_SINGULAR_SIN) & arm_ok[..., None]):
        return None
    eps = np.array([1.0, -1.0])
    t4 = np.arctan2(k.s5 * eps * R36[..., 1, 2, None], k.s5 * eps * R36[..., 0, 2, None])
    t5 = np.arctan2(eps * s5_abs[..., None], c5[..., None])                    # (m, 2, 2, 2)
    front = _rz(t4) @ _rx_quarter(k.s4) @ _rz(t5) @ _rx_quarter(k.s5)
    rest = np.swapaxes(front, -1, -2) @ R36[..., None, :, :]
    t6 = np.arctan2(rest[..., 1, 0], rest[..., 0, 0])
    shape = t4.shape
    rows = np.stack([np.broadcast_to(t1b[..., None], shape), np.broadcast_to(t2[..., None], shape),
                     np.broadcast_to(t3[..., None], shape), t4, t5, t6], axis=-1)
    raw = _wrap(rows.reshape(len(poses), 8, 6) - off)
    real = np.broadcast_to(arm_ok[:, :, None, None], shape).reshape(len(poses), 8).copy()
    # psi0 = 0 gives one elbow branch, not two: its copy is dropped (as _distinct would).
    single = (psi0 == 0.0)[:, :, None, None] & (np.arange(2)[None, None, :, None] == 1)
    real &= ~np.broadcast_to(single, shape).reshape(len(poses), 8)
    return raw, real


def _nearest(raw: NDArray[np.float64], real: NDArray[np.bool_], ref: NDArray[np.float64],
             qlim: NDArray[np.float64] | None) -> NDArray[np.float64] | None:
    """Per point i, the solution of raw[i] nearest ref[i] as ik_pieper picks it (its _place,
    _distinct and nearest-first order, the same operations on every row); None where a point
    has none inside the limits."""
    if qlim is None:
        placed = raw + _TWO_PI * np.round((ref[:, None, :] - raw) / _TWO_PI)
        ok = real.copy()
    else:
        lo, hi = qlim[:, 0], qlim[:, 1]
        cand = raw[None] + _TWO_PI * np.arange(-2, 3)[:, None, None, None]   # (5, m, 8, 6)
        inside = (cand >= lo - 1e-12) & (cand <= hi + 1e-12)
        cost = np.where(inside, np.abs(cand - ref[None, :, None, :]), np.inf)
        best = np.argmin(cost, axis=0)[None]
        placed = np.clip(np.take_along_axis(cand, best, axis=0)[0], lo, hi)
        ok = real & np.all(np.isfinite(np.take_along_axis(cost, best, axis=0)[0]), axis=2)
    diff = np.max(np.abs(_wrap(placed[:, :, None, :] - placed[:, None, :, :])), axis=3)
    earlier_same = np.tril(np.ones((8, 8), dtype=bool), k=-1) & (diff < _SAME_SOLUTION_RAD)
    keep = ok & ~(earlier_same & ok[:, None, :]).any(axis=2)
    if not np.all(keep.any(axis=1)):
        return None
    dist = np.where(keep, np.linalg.norm(placed - ref[:, None, :], axis=2), np.inf)
    return np.take_along_axis(placed, np.argmin(dist, axis=1)[:, None, None], axis=1)[:, 0]


def ik_pieper_path(robot: DHRobot, poses: NDArray[np.float64],
                   q_start: NDArray[np.float64]) -> NDArray[np.float64] | None:
    """Joints (m, 6) at each pose (m, 4, 4) after the first, each the closed-form solution
    nearest the previous row (row 0 is q_start, its pose not solved); None where the per-point
    solver must decide (module docstring).

    The choice at a point depends on the one before, so the points are chosen all at once
    against a guess of their predecessors, and again against that answer until it repeats
    itself: a fixed point is the point-by-point answer (by induction from q_start), and each
    round fixes at least one more point, so it ends (in two or three rounds on a smooth line).
    """
    poses = np.asarray(poses, dtype=float)
    m = len(poses)
    q = np.empty((m, 6))
    q[:] = q_start
    if m == 1:
        return q
    branches = raw_branches(robot, poses[1:])
    if branches is None:
        return None
    raw, real = branches
    for _ in range(m):
        chosen = _nearest(raw, real, q[:-1], robot.qlim)
        if chosen is None:
            return None
        if np.array_equal(chosen, q[1:]):
            return q
        q[1:] = chosen
    return q
