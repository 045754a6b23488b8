"""Cubics through via points without stopping (lecture notes, "Cubic Polynomials for a path with
via points"): one cubic per segment from eq. (9), with the velocity at each via point chosen by

- "spline": continuous acceleration as well (a clamped cubic spline). At an interior via point j,
  with segment lengths h and slopes m_j = (theta_{j+1} - theta_j) / h_j, equating the end
  acceleration of segment j-1 with the start acceleration of segment j gives the tridiagonal system
      h_j v_{j-1} + 2 (h_{j-1} + h_j) v_j + h_{j-1} v_{j+1} = 3 (h_j m_{j-1} + h_{j-1} m_j);
- "heuristic": Craig's rule (Introduction to Robotics, 3rd ed., section 7.3): the average of the two
  neighbouring slopes, or zero where the slope changes sign (velocity only is continuous);
- or given explicitly as an array (k, n) (e.g. from the inverse Jacobian along a path).
Start and end velocities are v0 and vf (default at rest).
"""

from __future__ import annotations

import numpy as np

from cell.errors import TrajectoryError
from cell.trajectory.base import Profile, State, as_joint_vector
from cell.trajectory.cubic import cubic_coefficients
from cell.trajectory.piecewise import PiecewisePolynomial

VELOCITY_RULES = ("spline", "heuristic")


def heuristic_velocities(times: np.ndarray, points: np.ndarray, v0: np.ndarray,
                         vf: np.ndarray) -> np.ndarray:
    """Via-point velocities (k, n) by Craig's heuristic."""
    slopes = np.diff(points, axis=0) / np.diff(times)[:, None]
    v = np.empty_like(points)
    v[0], v[-1] = v0, vf
    left, right = slopes[:-1], slopes[1:]
    v[1:-1] = np.where(np.sign(left) * np.sign(right) > 0.0, 0.5 * (left + right), 0.0)
    return v


def spline_velocities(times: np.ndarray, points: np.ndarray, v0: np.ndarray,
                      vf: np.ndarray) -> np.ndarray:
    """Via-point velocities (k, n) for continuous acceleration (clamped spline, Thomas algorithm)."""
    h = np.diff(times)
    m = np.diff(points, axis=0) / h[:, None]
    k = points.shape[0]
    v = np.empty_like(points)
    v[0], v[-1] = v0, vf
    if k == 2:
        return v
    # Unknowns v_1..v_{k-2}; row j (1-based interior index) couples v_{j-1}, v_j, v_{j+1}.
    sub = h[1:]            # coefficient of v_{j-1}: h_j
    diag = 2.0 * (h[:-1] + h[1:])
    sup = h[:-1]           # coefficient of v_{j+1}: h_{j-1}
    rhs = 3.0 * (h[1:, None] * m[:-1] + h[:-1, None] * m[1:])
    rhs[0] -= sub[0] * v0
    rhs[-1] -= sup[-1] * vf
    c = np.empty(k - 2)
    d = np.empty_like(rhs)
    c[0] = sup[0] / diag[0]
    d[0] = rhs[0] / diag[0]
    for j in range(1, k - 2):
        denom = diag[j] - sub[j] * c[j - 1]
        c[j] = sup[j] / denom
        d[j] = (rhs[j] - sub[j] * d[j - 1]) / denom
    x = np.empty_like(rhs)
    x[-1] = d[-1]
    for j in range(k - 4, -1, -1):
        x[j] = d[j] - c[j] * x[j + 1]
    v[1:-1] = x
    return v


class ViaPointSpline(Profile):
    """Piecewise cubics through via points `points` (k, n) at increasing `times` (k,), times[0] = 0."""

    def __init__(self, times: object, points: object, velocities: str | object = "spline",
                 v0: object = 0.0, vf: object = 0.0) -> None:
        t = np.asarray(times, dtype=float).reshape(-1)
        p = np.asarray(points, dtype=float)
        if p.ndim == 1:
            p = p[:, None]
        if t.shape[0] < 2 or p.shape[0] != t.shape[0]:
            raise TrajectoryError(
                f"via points need at least 2 times and one point per time, got {t.shape[0]} times "
                f"and {p.shape[0]} points")
        if not np.all(np.isfinite(t)) or not np.all(np.isfinite(p)):
            raise TrajectoryError("via point times and points must be finite")
        if abs(t[0]) > 0.0 or np.any(np.diff(t) <= 0.0):
            raise TrajectoryError(f"via point times must start at 0 and increase, got {t}")
        self.n = p.shape[1]
        v0a = as_joint_vector(v0, "v0", self.n)
        vfa = as_joint_vector(vf, "vf", self.n)
        if isinstance(velocities, str):
            if velocities == "spline":
                vel = spline_velocities(t, p, v0a, vfa)
            elif velocities == "heuristic":
                vel = heuristic_velocities(t, p, v0a, vfa)
            else:
                raise TrajectoryError(
                    f"unknown via-point velocity rule {velocities!r}; valid: "
                    f"{', '.join(VELOCITY_RULES)}"
                    " or an array of velocities")
            self.rule = velocities
        else:
            vel = np.asarray(velocities, dtype=float)
            if vel.shape != p.shape or not np.all(np.isfinite(vel)):
                raise TrajectoryError(
                    f"given via-point velocities must be finite with shape {p.shape}, got {vel.shape}")
            self.rule = "given"
        self.times = t
        self.points = p
        self.velocities = vel
        self.duration = float(t[-1])
        h = np.diff(t)
        # (4, k-1, n): eq. (9) per segment, every joint at once.
        self.coefficients = np.stack(cubic_coefficients(p[:-1], p[1:], 1.0, vel[:-1] * h[:, None],
                                                        vel[1:] * h[:, None]))
        self._h = h

    def _evaluate(self, t: np.ndarray) -> State:
        seg = np.clip(np.searchsorted(self.times, t, side="right") - 1, 0, self.times.shape[0] - 2)
        h = self._h[seg][:, None]
        u = (t - self.times[seg])[:, None] / h  # normalised time in the segment, 0..1
        c = self.coefficients[:, seg, :]        # (4, m, n), cubic in u
        q = c[0] + u * (c[1] + u * (c[2] + u * c[3]))
        dq_du = c[1] + u * (2.0 * c[2] + u * 3.0 * c[3])
        d2q_du2 = 2.0 * c[2] + 6.0 * u * c[3]
        return q, dq_du / h, d2q_du2 / h**2

    def to_piecewise(self) -> PiecewisePolynomial:
        # c_j in normalised time u = tau / h becomes c_j / h^j in local time tau.
        scale = self._h[None, :, None] ** -np.arange(4.0)[:, None, None]
        return PiecewisePolynomial(self.times, np.moveaxis(self.coefficients * scale, 0, 1))

    def __repr__(self) -> str:
        return (f"ViaPointSpline(n={self.n}, via points={self.times.shape[0]}, rule={self.rule!r}, "
                f"duration={self.duration:.4f} s)")
