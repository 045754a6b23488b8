"""Inverse dynamics of a DHRobot by recursive Newton-Euler (standard DH), vectorised over samples.

Luh, Walker & Paul's recursion (Fu, Gonzalez & Lee, Robotics, sec. 3.3), with every vector in
the base frame (the frame DHRobot.base is given in). Forward, i = 1..n, from w_0 = wd_0 = 0 and
vd_0 = -g (the base accelerating upwards stands for gravity):
    revolute:  w_i = w_{i-1} + z_{i-1} qd_i,  wd_i = wd_{i-1} + z_{i-1} qdd_i + w_{i-1} x z_{i-1} qd_i
               vd_i = vd_{i-1} + wd_i x p_i + w_i x (w_i x p_i)
    prismatic: w_i = w_{i-1},  wd_i = wd_{i-1}
               vd_i = vd_{i-1} + wd_i x p_i + w_i x (w_i x p_i) + 2 w_i x z_{i-1} qd_i + z_{i-1} qdd_i
    a_ci = vd_i + wd_i x s_i + w_i x (w_i x s_i);  F_i = m_i a_ci;  N_i = I_i wd_i + w_i x (I_i w_i)
with p_i = o_i - o_{i-1}, s_i the centre of mass from o_i and I_i the inertia about it, both
turned into the base frame. Backward, i = n..1, from the payload's wrench on link n:
    f_i = f_{i+1} + F_i,  n_i = n_{i+1} + p_i x f_{i+1} + (p_i + s_i) x F_i + N_i
    tau_i = n_i . z_{i-1} (revolute) or f_i . z_{i-1} (prismatic).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from cell.kinematics.payload import Payload

if TYPE_CHECKING:
    from cell.kinematics.dh import DHRobot


def _rows(x: ArrayLike, n: int, what: str) -> NDArray[np.float64]:
    arr = np.asarray(x, dtype=float)
    if arr.shape[-1:] != (n,) or arr.ndim > 2:
        raise ValueError(f"{what} must have shape ({n},) or (m, {n}), got {arr.shape}")
    return np.atleast_2d(arr)


def _cross(a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64]:
    """Row-wise a x b of (m, 3) arrays (a third of np.cross's time on short rows)."""
    a0, a1, a2 = a[:, 0], a[:, 1], a[:, 2]
    b0, b1, b2 = b[:, 0], b[:, 1], b[:, 2]
    out = np.empty(np.broadcast_shapes(a.shape, b.shape))
    np.subtract(a1 * b2, a2 * b1, out=out[:, 0])
    np.subtract(a2 * b0, a0 * b2, out=out[:, 1])
    np.subtract(a0 * b1, a1 * b0, out=out[:, 2])
    return out


def _matvec(M: NDArray[np.float64], v: NDArray[np.float64]) -> NDArray[np.float64]:
    """(m, 3, 3) @ (m, 3) row by row."""
    return np.einsum("mij,mj->mi", M, v)


def rne(
    robot: DHRobot,
    q: ArrayLike,
    qd: ArrayLike,
    qdd: ArrayLike,
    gravity: ArrayLike = (0.0, 0.0, -9.81),
    payload: Payload | None = None,
) -> NDArray[np.float64]:
    """Joint torques (N m, or N for prismatic joints) for q, qd, qdd of shape (n,) or (m, n)."""
    n = robot.n
    Q, QD, QDD = _rows(q, n, "q"), _rows(qd, n, "qd"), _rows(qdd, n, "qdd")
    m = max(len(Q), len(QD), len(QDD))
    Q, QD, QDD = (np.broadcast_to(a, (m, n)) for a in (Q, QD, QDD))
    g = np.asarray(gravity, dtype=float)
    if g.shape != (3,):
        raise ValueError(f"gravity must be a 3-vector (m/s^2, base frame), got {g.shape}")
    frames = robot.fk_all_many(Q)  # (m, n+1, 4, 4)
    R = frames[:, :, :3, :3]
    o = frames[:, :, :3, 3]
    z = frames[:, :, :3, 2]
    w = np.zeros((m, 3))
    wd = np.zeros((m, 3))
    vd = np.broadcast_to(-g, (m, 3)).copy()
    forces, moments, arms, coms = [], [], [], []
    for i, link in enumerate(robot.links):
        zi = z[:, i]
        p = o[:, i + 1] - o[:, i]
        qdi, qddi = QD[:, i : i + 1], QDD[:, i : i + 1]
        if link.prismatic:
            vd = vd + _cross(wd, p) + _cross(w, _cross(w, p)) + 2.0 * _cross(w, zi) * qdi + zi * qddi
        else:
            wd = wd + zi * qddi + _cross(w, zi) * qdi
            w = w + zi * qdi
            vd = vd + _cross(wd, p) + _cross(w, _cross(w, p))
        Ri = R[:, i + 1]
        s = Ri @ link.r_vec
        Ic = Ri @ link.I_mat @ np.swapaxes(Ri, 1, 2)
        ac = vd + _cross(wd, s) + _cross(w, _cross(w, s))
        forces.append(link.m * ac)
        moments.append(_matvec(Ic, wd) + _cross(w, _matvec(Ic, w)))
        arms.append(p)
        coms.append(s)
    f, nm = _payload_wrench(robot, frames[:, -1], w, wd, vd, payload)
    tau = np.empty((m, n))
    for i in range(n - 1, -1, -1):
        p = arms[i]
        nm = nm + _cross(p, f) + _cross(p + coms[i], forces[i]) + moments[i]
        f = f + forces[i]
        axis_load = f if robot.links[i].prismatic else nm
        tau[:, i] = np.einsum("mi,mi->m", axis_load, z[:, i])
    return tau[0] if np.ndim(q) == np.ndim(qd) == np.ndim(qdd) == 1 else tau


def _payload_wrench(
    robot: DHRobot,
    frame_n: NDArray[np.float64],
    w: NDArray[np.float64],
    wd: NDArray[np.float64],
    vd: NDArray[np.float64],
    payload: Payload | None,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Force and moment (about o_n) the payload exerts on link n: (f_{n+1}, n_{n+1})."""
    m = len(frame_n)
    if payload is None or payload.mass_kg == 0.0 and not np.any(payload.inertia_mat):
        return np.zeros((m, 3)), np.zeros((m, 3))
    T = frame_n @ robot.tool  # world_T_tool
    R = T[:, :3, :3]
    s = R @ payload.com + T[:, :3, 3] - frame_n[:, :3, 3]
    Ic = R @ payload.inertia_mat @ np.swapaxes(R, 1, 2)
    F = payload.mass_kg * (vd + _cross(wd, s) + _cross(w, _cross(w, s)))
    N = _matvec(Ic, wd) + _cross(w, _matvec(Ic, w))
    return F, _cross(s, F) + N


def inertia(robot: DHRobot, q: ArrayLike, payload: Payload | None = None) -> NDArray[np.float64]:
    """Joint-space mass matrix D(q) (n, n): column j is rne(q, 0, e_j) without gravity."""
    n = robot.n
    qv = np.asarray(q, dtype=float)
    if qv.shape != (n,):
        raise ValueError(f"{robot.name}: q must have shape ({n},), got {qv.shape}")
    cols = rne(robot, np.tile(qv, (n, 1)), np.zeros((n, n)), np.eye(n), (0.0, 0.0, 0.0), payload)
    D = cols.T
    return 0.5 * (D + D.T)
