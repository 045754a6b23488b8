"""Closed forms of the planar arms of the lecture notes (angles rad, lengths m).

2-link arm, FORWARD/REVERSE KINEMATICS OF MANIPULATORS WITH 2 DOF IN 2D, eqs (1)-(4):
  x = L1 cos th1 + L2 cos(th1 + th2),  y = L1 sin th1 + L2 sin(th1 + th2),
  cos th2 = (x^2 + y^2 - L1^2 - L2^2) / (2 L1 L2).
3-link arm with orientation phi, eqs (5)-(14):
  x2 = x3 - L3 cos phi, y2 = y3 - L3 sin phi, th2 from (12), th1 from (13), th3 = phi - th1 - th2.
Eq. (13) as printed in the notes has its signs swapped; the notes' own "Algebraic solution" gives
the correct form used here: th1 = Atan2((L1 + L2 c2) y2 - L2 s2 x2, (L1 + L2 c2) x2 + L2 s2 y2).
"""

from __future__ import annotations

import math

from cell.errors import UnreachableError

# Slack (dimensionless) on |cos th2| <= 1 for targets on the workspace boundary (rounding).
_COS_TOL = 1e-12


def planar2_fk(L1: float, L2: float, th1: float, th2: float) -> tuple[float, float]:
    """End point (x, y) of the 2-link planar arm, eqs (1)-(2)."""
    return (L1 * math.cos(th1) + L2 * math.cos(th1 + th2), L1 * math.sin(th1) + L2 * math.sin(th1 + th2))


def planar2_ik(L1: float, L2: float, x: float, y: float) -> list[tuple[float, float]]:
    """Both elbow branches (th1, th2) reaching (x, y): [elbow with th2 >= 0, elbow with th2 <= 0].

    One branch when the arm is stretched or folded (th2 = 0 or pi). Raises UnreachableError
    saying by how much (m) the point lies outside the annulus |L1 - L2| <= r <= L1 + L2.
    """
    r2 = x * x + y * y
    c2 = (r2 - L1 * L1 - L2 * L2) / (2.0 * L1 * L2)
    if abs(c2) > 1.0 + _COS_TOL:
        r = math.sqrt(r2)
        by = r - (L1 + L2) if c2 > 0 else abs(L1 - L2) - r
        raise UnreachableError(f"planar 2-link arm: point ({x:.6g}, {y:.6g}) out of reach by {by:.6g} m")
    c2 = max(-1.0, min(1.0, c2))
    s2_abs = math.sqrt(max(0.0, 1.0 - c2 * c2))
    out: list[tuple[float, float]] = []
    for s2 in (s2_abs, -s2_abs) if s2_abs > 0.0 else (0.0,):
        th2 = math.atan2(s2, c2)
        k1, k2 = L1 + L2 * c2, L2 * s2
        th1 = math.atan2(k1 * y - k2 * x, k1 * x + k2 * y)
        out.append((th1, th2))
    return out


def planar3_fk(
    L1: float, L2: float, L3: float, th1: float, th2: float, th3: float
) -> tuple[float, float, float]:
    """(x3, y3, phi) of the 3-link planar arm, eqs (5)-(7)."""
    x, y = planar2_fk(L1, L2, th1, th2)
    phi = th1 + th2 + th3
    return (x + L3 * math.cos(phi), y + L3 * math.sin(phi), phi)


def planar3_ik(
    L1: float, L2: float, L3: float, x: float, y: float, phi: float
) -> list[tuple[float, float, float]]:
    """Both elbow branches (th1, th2, th3) reaching (x, y) with orientation phi, eqs (8)-(14)."""
    x2, y2 = x - L3 * math.cos(phi), y - L3 * math.sin(phi)
    try:
        arms = planar2_ik(L1, L2, x2, y2)
    except UnreachableError as exc:
        raise UnreachableError(
            f"planar 3-link arm: wrist point of ({x:.6g}, {y:.6g}, phi={phi:.6g}): {exc}"
        ) from exc
    return [(th1, th2, phi - (th1 + th2)) for th1, th2 in arms]
