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
_SHIFTS = tuple(_TWO_PI * k for k in range(-2, 3))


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
    offset_list: tuple[float, ...]                 # the offsets as floats
    cos_sin_alpha: tuple[tuple[float, float], ...]  # (cos alpha_i, sin alpha_i) of links 1-3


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
        offset_list=tuple(float(lk.offset) for lk in L),
        cos_sin_alpha=tuple((float(np.cos(lk.alpha)), float(np.sin(lk.alpha))) for lk in L[:3]),
    )


def _constants(robot: DHRobot) -> _Pieper:
    cached = getattr(robot, "_pieper_constants", None)
    if cached is None or cached.links is not robot.links:
        cached = _pieper_constants(robot)
        robot._pieper_constants = cached  # type: ignore[attr-defined]
    return cached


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
    k: _Pieper, R36: list[list[float]], theta4_hint: float
) -> list[tuple[float, float, float]]:
    """(theta4, theta5, theta6) with Rz(t4) Rx(s4 pi/2) Rz(t5) Rx(s5 pi/2) Rz(t6) = R36.

    Rz(t) Rx(s pi/2) = [[c, 0, s sin t], [sin t, 0, -s c], [0, s, 0]] =: A(t, s), so the third
    column of A4 A5 is (s5 sin t5 cos t4, s5 sin t5 sin t4, -s4 s5 cos t5), and Rz(t6) =
    (A4 A5)^T R36 has first column (A5^T w) with w = A4^T R36[:, 0]: cos t6 = cos t5 w0 +
    sin t5 w1, sin t6 = s5 w2.
    """
    c5 = -k.s4 * k.s5 * R36[2][2]
    s5_abs = math.hypot(R36[0][2], R36[1][2])
    if s5_abs < _WRIST_SINGULAR_SIN:
        candidates = [(theta4_hint, math.atan2(0.0, c5))]
    else:
        candidates = []
        for eps in (1.0, -1.0):
            t4 = math.atan2(k.s5 * eps * R36[1][2], k.s5 * eps * R36[0][2])
            candidates.append((t4, math.atan2(eps * s5_abs, c5)))
    r0, r1, r2 = R36[0][0], R36[1][0], R36[2][0]
    out = []
    for t4, t5 in candidates:
        c4, sn4 = math.cos(t4), math.sin(t4)
        w0, w1, w2 = c4 * r0 + sn4 * r1, k.s4 * r2, k.s4 * (sn4 * r0 - c4 * r1)
        out.append((t4, t5, math.atan2(k.s5 * w2, math.cos(t5) * w0 + math.sin(t5) * w1)))
    return out


def _link_rotation(theta: float, ca: float, sa: float) -> tuple[tuple[float, ...], ...]:
    """Rz(theta) Rx(alpha) of a DH link, as DHLink.transform builds its rotation."""
    ct, st = math.cos(theta), math.sin(theta)
    return ((ct, -st * ca, st * sa), (st, ct * ca, -ct * sa), (0.0, sa, ca))


def _times(A: tuple[tuple[float, ...], ...], B: tuple[tuple[float, ...], ...]
           ) -> tuple[tuple[float, ...], ...]:
    """The 3x3 product A B."""
    (b00, b01, b02), (b10, b11, b12), (b20, b21, b22) = B
    return tuple([(a0 * b00 + a1 * b10 + a2 * b20, a0 * b01 + a1 * b11 + a2 * b21,
                   a0 * b02 + a1 * b12 + a2 * b22) for a0, a1, a2 in A])


def _r03(k: _Pieper, t1: float, t2: float, t3: float) -> tuple[tuple[float, ...], ...]:
    """R03, the rotation of links 1-3 at thetas t1, t2, t3 (offsets included)."""
    (c1, s1), (c2, s2), (c3, s3) = k.cos_sin_alpha
    return _times(_times(_link_rotation(t1, c1, s1), _link_rotation(t2, c2, s2)),
                  _link_rotation(t3, c3, s3))


def _wrap(angle: NDArray[np.float64]) -> NDArray[np.float64]:
    """Angle(s) into [-pi, pi)."""
    return (angle + math.pi) % _TWO_PI - math.pi


def _place(raw: list[list[float]], ref: list[float],
           qlim: list[list[float]] | None) -> list[list[float]]:
    """Per joint, the 2 pi equivalent of each row of raw nearest ref inside qlim (the first of
    equally near ones); rows with a joint that has none are dropped."""
    if qlim is None:
        return [[a + _TWO_PI * round((r - a) / _TWO_PI) for a, r in zip(row, ref)] for row in raw]
    out = []
    for row in raw:
        placed = []
        for a, r, (lo, hi) in zip(row, ref, qlim):
            k = round((r - a) / _TWO_PI)
            best = a + _TWO_PI * k
            # The nearest equivalent when it is inside the limits; else the nearest inside among
            # a + 2 pi k, k = -2..2 (covers joint ranges up to 4 pi, e.g. +-360 deg).
            if not (-2 <= k <= 2 and lo - 1e-12 <= best <= hi + 1e-12):
                cost = math.inf
                for shift in _SHIFTS:
                    c = a + shift
                    if lo - 1e-12 <= c <= hi + 1e-12 and abs(c - r) < cost:
                        best, cost = c, abs(c - r)
                if cost == math.inf:
                    break
            placed.append(lo if best < lo else hi if best > hi else best)
        else:
            out.append(placed)
    return out


def _distinct(q: list[list[float]]) -> list[list[float]]:
    """Rows of q that differ (modulo 2 pi) from every earlier row by more than _SAME_SOLUTION_RAD."""
    pi = math.pi
    out = []
    for i, row in enumerate(q):
        for earlier in q[:i]:
            for a, b in zip(row, earlier):
                if abs((a - b + pi) % _TWO_PI - pi) >= _SAME_SOLUTION_RAD:
                    break
            else:
                break      # the same as an earlier row in every joint
        else:
            out.append(row)
    return out


def _frame_inverses(robot: DHRobot) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """inv(base) and inv(tool) of the robot, kept while its base and tool stay the same."""
    key = robot.base.tobytes() + robot.tool.tobytes()
    cached = getattr(robot, "_pieper_frames", None)
    if cached is None or cached[0] != key:
        cached = (key, inv_transform(robot.base), inv_transform(robot.tool))
        robot._pieper_frames = cached  # type: ignore[attr-defined]
    return cached[1], cached[2]


def ik_pieper(robot: DHRobot, T: ArrayLike, q_near: ArrayLike | None = None) -> list[NDArray[np.float64]]:
    """Every joint vector q (rad) with robot.fk(q) = T, up to 8, sorted by |q - q_near|.

    Each joint is the 2 pi equivalent nearest q_near (default zeros) inside robot.qlim, and
    solutions outside qlim are dropped. An arm branch at the wrist singularity (q5 = 0) gives one
    wrist solution instead of two, keeping q4 = q_near[3]. Raises UnreachableError when the wrist centre is
    out of reach (message: by how many metres) or when every solution violates qlim, and
    NoClosedFormError when the DH table is not of this kind.

    One pose at a time in plain floats (`math`): a tracking servo solves one at every path update.
    """
    k = _constants(robot)
    ref = np.zeros(6) if q_near is None else np.asarray(q_near, dtype=float)
    if ref.shape != (6,):
        raise ValueError(f"{robot.name}: q_near must have shape (6,), got {ref.shape}")
    base_inv, tool_inv = _frame_inverses(robot)
    M = (base_inv @ np.asarray(T, dtype=float) @ tool_inv @ k.c6_inv).tolist()
    p_wrist = (M[0][3], M[1][3], M[2][3])
    off = k.offset_list
    ref_l = ref.tolist()
    arms, shortfall = _arm_solutions(k, p_wrist, ref_l[0] + off[0])
    if not arms:
        raise UnreachableError(
            f"{robot.name}: pose out of reach by {shortfall:.6f} m (wrist centre at "
            f"{np.round(p_wrist, 4).tolist()} m in frame 0)"
        )
    pi = math.pi
    raw: list[list[float]] = []
    for t1, t2, t3 in arms:
        # theta = (q - offset) + offset, as DHLink.transform forms it (and the path solver)
        R03 = _r03(k, (t1 - off[0]) + off[0], (t2 - off[1]) + off[1], (t3 - off[2]) + off[2])
        R36 = [[c0 * m0 + c1 * m1 + c2 * m2 for m0, m1, m2 in zip(M[0][:3], M[1][:3], M[2][:3])]
               for c0, c1, c2 in zip(*R03)]     # R03^T R06
        for t4, t5, t6 in _wrist_solutions(k, R36, ref_l[3] + off[3]):
            raw.append([(t - o + pi) % _TWO_PI - pi
                        for t, o in zip((t1, t2, t3, t4, t5, t6), off)])
    qlim = None if robot.qlim is None else robot.qlim.tolist()
    placed = _distinct(_place(raw, ref_l, qlim))
    if not placed:
        raise UnreachableError(
            f"{robot.name}: pose within reach but all {len(raw)} closed-form solutions violate the "
            f"joint limits (first: {np.round(np.degrees(raw[0]), 2).tolist()} deg)"
        )
    dist = [math.sqrt(sum((a - r) ** 2 for a, r in zip(row, ref_l))) for row in placed]
    order = sorted(range(len(placed)), key=dist.__getitem__)
    return [np.array(placed[i]) for i in order]
