"""Closed-form IK of the polar, cylindrical and cartesian configurations with a spherical wrist.

Kinematic decoupling (lecture notes, "Spherical wrist"; Siciliano et al., Robotics, sec. 2.12):
the wrist centre p_W = o_3 + d_4 z_3 depends on q1..q3 only, so
  1. p_W = origin of  base^-1 T tool^-1 C6^-1  (C6 = Tz(d6) Tx(a6) Rx(alpha6));
  2. q1..q3 from p_W by the configuration's closed form:
     cartesian P-P-P:   p_W(q) = p_W(0) + [z0 z1 z2] q, a linear solve (one solution);
     cylindrical R-P-P: height q2 = z - z_0, radial q3 from |(x, y)| (a quadratic; the root of
                        a lateral offset), theta1 = atan2(y, x) - atan2 of the arm's direction;
     polar R-R-P:       radial length l = sqrt(|p_W - o_1|^2 - d2^2), elevation from z / l
                        (two branches), theta1 = atan2(y, x) - atan2(lateral offset, reach);
  3. R36 = R03^T R06 and theta4, theta5, theta6 from Rz(t4) Rx(+-pi/2) Rz(t5) Rx(+-pi/2) Rz(t6)
     = R36 (two branches, wrist flip / no flip; the notes' T_6^3).
`ik_closed_form` picks this solver for a 6-joint chain with a prismatic joint among the first
three, Pieper's (cell.kinematics.ik_pieper) for six revolute joints.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from cell.errors import UnreachableError
from cell.kinematics.dh import DHLink, DHRobot
from cell.kinematics.ik_pieper import NoClosedFormError, ik_pieper
from cell.kinematics.transforms import inv_transform

_TABLE_TOL = 1e-9          # recognising a right angle (rad), a zero length (m), parallel axes
_REACH_TOL_M = 1e-10       # a wrist centre this close outside is rounded onto the boundary
_WRIST_SINGULAR_SIN = 1e-10  # |sin theta5| below this: axes 4 and 6 aligned, one wrist solution
_SAME_SOLUTION = 1e-9      # two solutions closer than this (rad or m, max norm) are one
_TWO_PI = 2.0 * math.pi


@dataclass(frozen=True)
class _Decoupled:
    """Constants of the decoupled solution, derived once from the DH table."""

    links: tuple[DHLink, ...]
    arm: str                       # "PPP", "RPP" or "RRP"
    prismatic: NDArray[np.bool_]
    offsets: NDArray[np.float64]   # theta offsets (rad; unused for prismatic joints)
    s4: float
    s5: float
    c6_inv: NDArray[np.float64]
    w0: NDArray[np.float64]        # wrist centre at q = 0 (PPP, frame 0), at theta1 = 0 (RPP),
    #                                in frame 2 at q3 = 0 (RRP)
    axes: NDArray[np.float64]      # PPP: [z0 z1 z2]; RPP: z2 at theta1 = 0; RRP: (s1, s2, d1, d2)


def _right_angle_sign(alpha: float, joint: int, name: str) -> float:
    if abs(abs(alpha) - math.pi / 2) > _TABLE_TOL:
        raise NoClosedFormError(f"{name}: alpha{joint} = {math.degrees(alpha):.6g} deg; the "
                                "closed-form IK needs +-90 deg there (spherical wrist)")
    return math.copysign(1.0, alpha)


def _chain(links: tuple[DHLink, ...], q: list[float], d4: float) -> tuple[NDArray, list[NDArray]]:
    """Wrist centre (origin of the first links' product, then d4 along z) and the frames passed."""
    T = np.eye(4)
    frames = [T]
    for lk, qi in zip(links, q):
        T = T @ lk.transform(qi)
        frames.append(T)
    return (T @ np.array([0.0, 0.0, d4, 1.0]))[:3], frames


def _constants(robot: DHRobot) -> _Decoupled:
    name, L = robot.name, robot.links
    kinds = "".join("P" if lk.prismatic else "R" for lk in L)
    if robot.n != 6 or kinds[3:] != "RRR" or kinds[:3] not in ("PPP", "RPP", "RRP"):
        raise NoClosedFormError(f"{name}: joints {kinds}; the decoupled closed form needs a "
                                "P-P-P, R-P-P or R-R-P arm and a 3-revolute wrist")
    if max(abs(L[3].a), abs(L[4].a), abs(L[4].d)) > _TABLE_TOL:
        raise NoClosedFormError(f"{name}: a4, a5 and d5 must be 0 (spherical wrist)")
    s4 = _right_angle_sign(L[3].alpha, 4, name)
    s5 = _right_angle_sign(L[4].alpha, 5, name)
    arm = kinds[:3]
    d4 = L[3].d
    if arm == "PPP":
        w0, frames = _chain(L[:3], [0.0, 0.0, 0.0], d4)
        axes = np.column_stack([f[:3, 2] for f in frames[:3]])
        if abs(np.linalg.det(axes)) < 1e-6:
            raise NoClosedFormError(f"{name}: the three slides' axes must not be coplanar")
    elif arm == "RPP":
        if abs(L[0].alpha) > _TABLE_TOL:
            raise NoClosedFormError(f"{name}: alpha1 must be 0 (vertical slide along the column)")
        w0, frames = _chain(L[:3], [-L[0].offset, 0.0, 0.0], d4)
        axes = frames[2][:3, 2]
        if abs(axes[2]) > _TABLE_TOL:
            raise NoClosedFormError(f"{name}: the radial slide (joint 3) must be perpendicular "
                                    "to the column")
    else:
        s1 = _right_angle_sign(L[0].alpha, 1, name)
        s2 = _right_angle_sign(L[1].alpha, 2, name)
        if abs(L[0].a) > _TABLE_TOL or abs(L[1].a) > _TABLE_TOL:
            raise NoClosedFormError(f"{name}: a1 and a2 must be 0 (pivot on the base axis)")
        w0, _ = _chain(L[2:3], [0.0], d4)
        if math.hypot(w0[0], w0[1]) > _TABLE_TOL:
            raise NoClosedFormError(f"{name}: the wrist centre must lie on the telescope's axis "
                                    "(a3 = 0, alpha3 = 0 or d4 = 0)")
        axes = np.array([s1, s2, L[0].d, L[1].d])
    c6 = DHLink(d=L[5].d, a=L[5].a, alpha=L[5].alpha).transform(0.0)
    return _Decoupled(links=L, arm=arm, prismatic=np.array([lk.prismatic for lk in L]),
                      offsets=np.array([0.0 if lk.prismatic else lk.offset for lk in L]),
                      s4=s4, s5=s5, c6_inv=inv_transform(c6), w0=w0, axes=axes)


def _cached(robot: DHRobot) -> _Decoupled:
    k = getattr(robot, "_decoupled_constants", None)
    if k is None or k.links is not robot.links:
        k = _constants(robot)
        robot._decoupled_constants = k  # type: ignore[attr-defined]
    return k


def _arm_solutions(k: _Decoupled, p: NDArray[np.float64], hint1: float) -> tuple[list, float]:
    """Joint values (q1, q2, q3) of every arm branch reaching wrist centre p, and the shortfall (m)."""
    if k.arm == "PPP":
        return [tuple(np.linalg.solve(k.axes, p - k.w0))], 0.0
    if k.arm == "RPP":
        v = k.axes
        q2 = p[2] - k.w0[2]
        rho = math.hypot(p[0], p[1])
        b = float(k.w0[:2] @ v[:2])
        c = float(k.w0[:2] @ k.w0[:2]) - rho * rho
        disc = b * b - c * float(v[:2] @ v[:2])
        if disc < -_REACH_TOL_M:
            return [], math.sqrt(-disc)
        out = []
        for sign in (1.0, -1.0):
            q3 = (-b + sign * math.sqrt(max(disc, 0.0))) / float(v[:2] @ v[:2])
            h = k.w0[:2] + q3 * v[:2]
            theta1 = (math.atan2(p[1], p[0]) - math.atan2(h[1], h[0]) if rho > _TABLE_TOL
                      else hint1)
            out.append((theta1 - k.offsets[0], q2, q3))
        return out, 0.0
    s1, s2, d1, d2 = k.axes
    rel = p - np.array([0.0, 0.0, d1])
    sq = float(rel @ rel) - d2 * d2
    if sq < -_REACH_TOL_M:
        return [], math.sqrt(-sq)
    length = math.sqrt(max(sq, 0.0))
    out = []
    for ell in (length, -length) if length > 0.0 else (length,):
        c2 = max(-1.0, min(1.0, -s1 * s2 * rel[2] / ell)) if ell != 0.0 else 0.0
        s2_abs = math.sqrt(max(0.0, 1.0 - c2 * c2))
        for sn in (1.0, -1.0) if s2_abs > 0.0 else (1.0,):
            theta2 = math.atan2(sn * s2_abs, c2)
            reach = s2 * ell * sn * s2_abs
            if math.hypot(rel[0], rel[1]) > _TABLE_TOL:
                theta1 = math.atan2(rel[1], rel[0]) - math.atan2(-s1 * d2, reach)
            else:
                theta1 = hint1
            out.append((theta1 - k.offsets[0], theta2 - k.offsets[1], ell - k.w0[2]))
    return out, 0.0


def _rz(t: float) -> NDArray[np.float64]:
    c, s = math.cos(t), math.sin(t)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _rx_quarter(sign: float) -> NDArray[np.float64]:
    return np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -sign], [0.0, sign, 0.0]])


def _wrist_solutions(k: _Decoupled, R36: NDArray[np.float64], hint4: float) -> list[tuple]:
    """(theta4, theta5, theta6) with Rz(t4) Rx(s4 pi/2) Rz(t5) Rx(s5 pi/2) Rz(t6) = R36.

    Third column of the product: (s5 sin t5 cos t4, s5 sin t5 sin t4, -s4 s5 cos t5).
    """
    c5 = -k.s4 * k.s5 * R36[2, 2]
    s5_abs = math.hypot(R36[0, 2], R36[1, 2])
    if s5_abs < _WRIST_SINGULAR_SIN:
        candidates = [(hint4, math.atan2(0.0, c5))]
    else:
        candidates = [(math.atan2(k.s5 * e * R36[1, 2], k.s5 * e * R36[0, 2]),
                       math.atan2(e * s5_abs, c5)) for e in (1.0, -1.0)]
    out = []
    for t4, t5 in candidates:
        rest = (_rz(t4) @ _rx_quarter(k.s4) @ _rz(t5) @ _rx_quarter(k.s5)).T @ R36
        out.append((t4, t5, math.atan2(rest[1, 0], rest[0, 0])))
    return out


def _place(k: _Decoupled, raw: NDArray[np.float64], ref: NDArray[np.float64],
           qlim: NDArray[np.float64] | None) -> NDArray[np.float64]:
    """Revolute joints moved by 2 pi k nearest ref inside qlim; rows outside the limits dropped."""
    rev = ~k.prismatic
    wrapped = raw.copy()
    wrapped[:, rev] = (raw[:, rev] + math.pi) % _TWO_PI - math.pi
    if qlim is None:
        wrapped[:, rev] += _TWO_PI * np.round((ref[rev] - wrapped[:, rev]) / _TWO_PI)
        return wrapped
    lo, hi = qlim[:, 0], qlim[:, 1]
    shifts = _TWO_PI * np.arange(-2, 3)[:, None, None] * rev[None, None, :]
    cand = wrapped[None] + shifts
    inside = (cand >= lo - 1e-12) & (cand <= hi + 1e-12)
    cost = np.where(inside, np.abs(cand - ref), np.inf)
    best = np.argmin(cost, axis=0)
    placed = np.take_along_axis(cand, best[None], axis=0)[0]
    ok = np.all(np.isfinite(np.take_along_axis(cost, best[None], axis=0)[0]), axis=1)
    return np.clip(placed[ok], lo, hi)


def ik_decoupled(robot: DHRobot, T: ArrayLike,
                 q_near: ArrayLike | None = None) -> list[NDArray[np.float64]]:
    """Every joint vector q (rad and m) with robot.fk(q) = T, sorted by |q - q_near|.

    Up to 2 (cartesian) or 8 (cylindrical, polar) solutions before the joint limits. Raises
    UnreachableError when the wrist centre is out of reach or every solution violates qlim, and
    NoClosedFormError when the DH table is not of this kind.
    """
    k = _cached(robot)
    ref = np.zeros(6) if q_near is None else np.asarray(q_near, dtype=float)
    if ref.shape != (6,):
        raise ValueError(f"{robot.name}: q_near must have shape (6,), got {ref.shape}")
    M = inv_transform(robot.base) @ np.asarray(T, dtype=float) @ inv_transform(robot.tool) @ k.c6_inv
    p_wrist = M[:3, 3]
    arms, shortfall = _arm_solutions(k, p_wrist, float(ref[0] + k.offsets[0]))
    if not arms:
        raise UnreachableError(f"{robot.name}: pose out of reach by {shortfall:.6f} m (wrist "
                               f"centre at {np.round(p_wrist, 4).tolist()} m in frame 0)")
    L = k.links
    rows = []
    for q1, q2, q3 in arms:
        R03 = (L[0].transform(q1) @ L[1].transform(q2) @ L[2].transform(q3))[:3, :3]
        for t4, t5, t6 in _wrist_solutions(k, R03.T @ M[:3, :3], float(ref[3] + k.offsets[3])):
            rows.append((q1, q2, q3, t4 - k.offsets[3], t5 - k.offsets[4], t6 - k.offsets[5]))
    raw = np.array(rows)
    placed = _place(k, raw, ref, robot.qlim)
    if len(placed) == 0:
        raise UnreachableError(
            f"{robot.name}: pose within reach but all {len(raw)} closed-form solutions violate "
            f"the joint limits (first: {np.round(raw[0], 4).tolist()}, rad and m)")
    keep: list[NDArray[np.float64]] = []
    for row in placed[np.argsort(np.linalg.norm(placed - ref, axis=1), kind="stable")]:
        if all(np.max(np.abs(row - other)) > _SAME_SOLUTION for other in keep):
            keep.append(row)
    return keep


def ik_closed_form(robot: DHRobot, T: ArrayLike,
                   q_near: ArrayLike | None = None) -> list[NDArray[np.float64]]:
    """The closed form for the chain: decoupled with prismatic joints, Pieper's for 6R."""
    if any(lk.prismatic for lk in robot.links):
        return ik_decoupled(robot, T, q_near)
    return ik_pieper(robot, T, q_near)
