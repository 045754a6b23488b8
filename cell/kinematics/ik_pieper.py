"""Closed-form inverse kinematics of a 6R arm with a spherical wrist (Pieper's case).

Kinematic decoupling (Siciliano et al., Robotics, sec. 2.12; lecture notes, "Spherical wrist"):
the wrist centre p_W (where axes 4, 5, 6 meet) depends on q1..q3 only, so
  1. p_W = origin of  base^-1 T tool^-1 C6^-1  with C6 = Tz(d6) Tx(a6) Rx(alpha6);
  2. q1 from the lateral offset e = d2 + d3 of the arm plane (two branches, shoulder left/right);
  3. q2, q3 from the two-link problem in the arm plane, links a2 and sqrt(a3^2 + d4^2)
     (two branches, elbow up/down; cos psi as the notes' cos(theta2) formula);
  4. R36 = R03^T R06 from the first three links, then q4, q5, q6 from its third column and
     the remaining Rz(theta6) (two branches, wrist flip/no flip).
Handles the pattern of the PUMA 560 and of arm6: alpha1, alpha3, alpha4, alpha5 = +-pi/2,
alpha2 = 0, a4 = a5 = d5 = 0, any a1, d1, d2, d3, a3, d4, d6, a6, alpha6 and theta offsets.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from cell.errors import CellError, UnreachableError
from cell.kinematics.dh import DHLink, DHRobot
from cell.kinematics.transforms import inv_transform

# Tolerance (rad, m, dimensionless) for recognising alpha = +-pi/2, a zero length, cos = +-1.
_TABLE_TOL = 1e-9
# Reach slack (m): a wrist centre this close outside the workspace is rounded onto its boundary.
_REACH_TOL_M = 1e-10
# |sin(theta5)| below this is the wrist singularity (axes 4 and 6 aligned): one solution.
_WRIST_SINGULAR_SIN = 1e-10
# Two solutions closer than this (rad, max norm) are the same branch.
_SAME_SOLUTION_RAD = 1e-9
_TWO_PI = 2.0 * math.pi


class NoClosedFormError(CellError):
    """The robot's DH table is not of the kind the closed-form (Pieper) solver handles."""


@dataclass(frozen=True)
class _Pieper:
    """Constants of the decoupled solution, derived once from the DH table."""

    links: tuple[DHLink, ...]
    s1: float  # sign of alpha1 (+-pi/2)
    s4: float
    s5: float
    d1: float
    a1: float
    e: float  # lateral offset d2 + d3 of the arm plane (m)
    a2: float
    l3: float  # elbow-to-wrist length sqrt(a3^2 + d4^2) (m)
    beta: float  # theta3 = psi + beta, beta = atan2(s3 d4, a3)
    offsets: NDArray[np.float64]
    c6_inv: NDArray[np.float64]


def _sign_of_right_angle(alpha: float, joint: int, name: str) -> float:
    if abs(abs(alpha) - math.pi / 2) > _TABLE_TOL:
        raise NoClosedFormError(
            f"{name}: alpha{joint} = {math.degrees(alpha):.6g} deg; the closed-form IK needs +-90 deg there"
        )
    return math.copysign(1.0, alpha)


def _pieper_constants(robot: DHRobot) -> _Pieper:
    name = robot.name
    if robot.n != 6 or any(lk.prismatic for lk in robot.links):
        raise NoClosedFormError(
            f"{name}: closed-form IK needs 6 revolute joints; use ik_numeric for {robot!r}"
        )
    L = robot.links
    s1 = _sign_of_right_angle(L[0].alpha, 1, name)
    s3 = _sign_of_right_angle(L[2].alpha, 3, name)
    s4 = _sign_of_right_angle(L[3].alpha, 4, name)
    s5 = _sign_of_right_angle(L[4].alpha, 5, name)
    if abs(L[1].alpha) > _TABLE_TOL:
        raise NoClosedFormError(f"{name}: alpha2 must be 0 (shoulder and elbow axes parallel)")
    if max(abs(L[3].a), abs(L[4].a), abs(L[4].d)) > _TABLE_TOL:
        raise NoClosedFormError(f"{name}: a4, a5 and d5 must be 0 (spherical wrist)")
    l3 = math.hypot(L[2].a, L[3].d)
    if abs(L[1].a) < _TABLE_TOL or l3 < _TABLE_TOL:
        raise NoClosedFormError(f"{name}: a2 and sqrt(a3^2 + d4^2) must be non-zero")
    c6 = DHLink(d=L[5].d, a=L[5].a, alpha=L[5].alpha).transform(0.0)
    return _Pieper(
        links=L,
        s1=s1,
        s4=s4,
        s5=s5,
        d1=L[0].d,
        a1=L[0].a,
        e=L[1].d + L[2].d,
        a2=L[1].a,
        l3=l3,
        beta=math.atan2(s3 * L[3].d, L[2].a),
        offsets=np.array([lk.offset for lk in L]),
        c6_inv=inv_transform(c6),
    )


def _constants(robot: DHRobot) -> _Pieper:
    cached = getattr(robot, "_pieper_constants", None)
    if cached is None or cached.links is not robot.links:
        cached = _pieper_constants(robot)
        robot._pieper_constants = cached  # type: ignore[attr-defined]
    return cached


def _rz(theta: float) -> NDArray[np.float64]:
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _rx_quarter(sign: float) -> NDArray[np.float64]:
    return np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -sign], [0.0, sign, 0.0]])


def _arm_solutions(
    k: _Pieper, p: NDArray[np.float64], theta1_hint: float
) -> tuple[list[tuple[float, float, float]], float]:
    """(theta1, theta2, theta3) of every shoulder/elbow branch, and the reach shortfall (m) if none."""
    px, py, pz = p
    r = math.hypot(px, py)
    if r + _REACH_TOL_M < abs(k.e):
        return [], abs(k.e) - r
    phi = math.atan2(py, px)
    if r < _TABLE_TOL and abs(k.e) < _TABLE_TOL:
        theta1s = [theta1_hint]  # wrist centre on axis 1: shoulder singularity, q1 free
    else:
        g = math.asin(max(-1.0, min(1.0, -k.s1 * k.e / r)))
        theta1s = [phi - g, phi - math.pi + g]
    out: list[tuple[float, float, float]] = []
    shortfall = math.inf
    for t1 in theta1s:
        x1 = math.cos(t1) * px + math.sin(t1) * py - k.a1
        y1 = k.s1 * (pz - k.d1)
        rho = math.hypot(x1, y1)
        if rho > k.a2 + k.l3 + _REACH_TOL_M:
            shortfall = min(shortfall, rho - (k.a2 + k.l3))
            continue
        if rho < abs(k.a2 - k.l3) - _REACH_TOL_M:
            shortfall = min(shortfall, abs(k.a2 - k.l3) - rho)
            continue
        c_psi = max(-1.0, min(1.0, (rho * rho - k.a2**2 - k.l3**2) / (2.0 * k.a2 * k.l3)))
        psi0 = math.acos(c_psi)
        for psi in (psi0, -psi0) if psi0 > 0.0 else (psi0,):
            t2 = math.atan2(y1, x1) - math.atan2(k.l3 * math.sin(psi), k.a2 + k.l3 * math.cos(psi))
            out.append((t1, t2, psi + k.beta))
    return out, (0.0 if out else shortfall)


def _wrist_solutions(
    k: _Pieper, R36: NDArray[np.float64], theta4_hint: float
) -> list[tuple[float, float, float]]:
    """(theta4, theta5, theta6) with Rz(t4) Rx(s4 pi/2) Rz(t5) Rx(s5 pi/2) Rz(t6) = R36."""
    # Third column of that product: (s5 sin t5 cos t4, s5 sin t5 sin t4, -s4 s5 cos t5).
    c5 = -k.s4 * k.s5 * R36[2, 2]
    s5_abs = math.hypot(R36[0, 2], R36[1, 2])
    if s5_abs < _WRIST_SINGULAR_SIN:
        candidates = [(theta4_hint, math.atan2(0.0, c5))]
    else:
        candidates = []
        for eps in (1.0, -1.0):
            t4 = math.atan2(k.s5 * eps * R36[1, 2], k.s5 * eps * R36[0, 2])
            candidates.append((t4, math.atan2(eps * s5_abs, c5)))
    out = []
    for t4, t5 in candidates:
        rest = (_rz(t4) @ _rx_quarter(k.s4) @ _rz(t5) @ _rx_quarter(k.s5)).T @ R36
        out.append((t4, t5, math.atan2(rest[1, 0], rest[0, 0])))
    return out


def _wrap(angle: NDArray[np.float64]) -> NDArray[np.float64]:
    """Angle(s) into [-pi, pi)."""
    return (angle + math.pi) % _TWO_PI - math.pi


def _place(
    raw: NDArray[np.float64], ref: NDArray[np.float64], qlim: NDArray[np.float64] | None
) -> NDArray[np.float64]:
    """Per joint, the 2 pi equivalent of each row of raw nearest ref inside qlim; rows outside dropped."""
    if qlim is None:
        return raw + _TWO_PI * np.round((ref - raw) / _TWO_PI)
    lo, hi = qlim[:, 0], qlim[:, 1]
    # Candidates raw + 2 pi k, k = -2..2 covers joint ranges up to 4 pi (e.g. +-360 deg).
    shifts = _TWO_PI * np.arange(-2, 3)[:, None, None]
    cand = raw[None, :, :] + shifts  # (5, m, 6)
    inside = (cand >= lo - 1e-12) & (cand <= hi + 1e-12)
    cost = np.where(inside, np.abs(cand - ref), np.inf)
    best = np.argmin(cost, axis=0)  # (m, 6)
    placed = np.take_along_axis(cand, best[None], axis=0)[0]
    ok = np.all(np.isfinite(np.take_along_axis(cost, best[None], axis=0)[0]), axis=1)
    return np.clip(placed[ok], lo, hi)


def _distinct(q: NDArray[np.float64]) -> NDArray[np.float64]:
    """Rows of q that differ (modulo 2 pi) from every earlier row by more than _SAME_SOLUTION_RAD."""
    if len(q) < 2:
        return q
    diff = np.max(np.abs(_wrap(q[:, None, :] - q[None, :, :])), axis=2)
    earlier_same = np.tril(diff < _SAME_SOLUTION_RAD, k=-1)
    return q[~earlier_same.any(axis=1)]


def ik_pieper(robot: DHRobot, T: ArrayLike, q_near: ArrayLike | None = None) -> list[NDArray[np.float64]]:
    """Every joint vector q (rad) with robot.fk(q) = T, up to 8, sorted by |q - q_near|.

    Each joint is the 2 pi equivalent nearest q_near (default zeros) inside robot.qlim, and
    solutions outside qlim are dropped. An arm branch at the wrist singularity (q5 = 0) gives one
    wrist solution instead of two, keeping q4 = q_near[3]. Raises UnreachableError when the wrist centre is
    out of reach (message: by how many metres) or when every solution violates qlim, and
    NoClosedFormError when the DH table is not of this kind.
    """
    k = _constants(robot)
    ref = np.zeros(6) if q_near is None else np.asarray(q_near, dtype=float)
    if ref.shape != (6,):
        raise ValueError(f"{robot.name}: q_near must have shape (6,), got {ref.shape}")
    T = np.asarray(T, dtype=float)
    M = inv_transform(robot.base) @ T @ inv_transform(robot.tool) @ k.c6_inv
    p_wrist = M[:3, 3]
    arms, shortfall = _arm_solutions(k, p_wrist, float(ref[0] + k.offsets[0]))
    if not arms:
        raise UnreachableError(
            f"{robot.name}: pose out of reach by {shortfall:.6f} m (wrist centre at "
            f"{np.round(p_wrist, 4).tolist()} m in frame 0)"
        )
    L = k.links
    raw_rows: list[tuple[float, ...]] = []
    for t1, t2, t3 in arms:
        R03 = L[0].transform(t1 - k.offsets[0])[:3, :3] @ L[1].transform(t2 - k.offsets[1])[:3, :3]
        R03 = R03 @ L[2].transform(t3 - k.offsets[2])[:3, :3]
        R36 = R03.T @ M[:3, :3]
        for t4, t5, t6 in _wrist_solutions(k, R36, float(ref[3] + k.offsets[3])):
            raw_rows.append((t1, t2, t3, t4, t5, t6))
    raw = _wrap(np.array(raw_rows) - k.offsets)
    placed = _distinct(_place(raw, ref, robot.qlim))
    if len(placed) == 0:
        raise UnreachableError(
            f"{robot.name}: pose within reach but all {len(raw)} closed-form solutions violate the "
            f"joint limits (first: {np.round(np.degrees(raw[0]), 2).tolist()} deg)"
        )
    order = np.argsort(np.linalg.norm(placed - ref, axis=1), kind="stable")
    solutions = [placed[i] for i in order]
    return solutions
