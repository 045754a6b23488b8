"""Quintic polynomial in joint space: position, velocity and acceleration given at both ends.

theta(t) = sum_{k=0..5} a_k t^k with theta, theta_dot, theta_ddot prescribed at t = 0 and t = T
(Craig, Introduction to Robotics, 3rd ed., eq. 7.19): with h = thetaf - theta0,
    a0 = theta0, a1 = v0, a2 = acc0 / 2,
    a3 = (20 h - (8 vf + 12 v0) T - (3 acc0 - accf) T^2) / (2 T^3),
    a4 = (-30 h + (14 vf + 16 v0) T + (3 acc0 - 2 accf) T^2) / (2 T^4),
    a5 = (12 h - 6 (vf + v0) T + (accf - acc0) T^2) / (2 T^5).
"""

from __future__ import annotations

import numpy as np

from cell.errors import TrajectoryError
from cell.trajectory.base import Profile, State, as_joint_vector, poly_state
from cell.trajectory.piecewise import PiecewisePolynomial


def quintic_coefficients(theta0: object, thetaf: object, tf: float, v0: object = 0.0,
                         vf: object = 0.0, acc0: object = 0.0, accf: object = 0.0) -> np.ndarray:
    """Coefficients a0..a5 (shape (6, ...)) of the quintic with the given end states."""
    T = float(tf)
    if not T > 0.0 or not np.isfinite(T):
        raise TrajectoryError(f"quintic duration must be a finite time > 0 s, got {tf!r}")
    th0, thf, dv0, dvf, da0, daf = np.broadcast_arrays(
        *(np.asarray(x, dtype=float) for x in (theta0, thetaf, v0, vf, acc0, accf)))
    h = thf - th0
    return np.stack([
        th0,
        dv0,
        da0 / 2.0,
        (20.0 * h - (8.0 * dvf + 12.0 * dv0) * T - (3.0 * da0 - daf) * T**2) / (2.0 * T**3),
        (-30.0 * h + (14.0 * dvf + 16.0 * dv0) * T + (3.0 * da0 - 2.0 * daf) * T**2) / (2.0 * T**4),
        (12.0 * h - 6.0 * (dvf + dv0) * T + (daf - da0) * T**2) / (2.0 * T**5),
    ])


class QuinticSegment(Profile):
    """A quintic per joint from (q0, v0, acc0) to (qf, vf, accf) in `duration` s."""

    def __init__(self, q0: object, qf: object, duration: float, v0: object = 0.0,
                 vf: object = 0.0, acc0: object = 0.0, accf: object = 0.0) -> None:
        q0a = as_joint_vector(q0, "q0")
        self.n = q0a.shape[0]
        args = [as_joint_vector(x, nm, self.n) for x, nm in
                ((qf, "qf"), (v0, "v0"), (vf, "vf"), (acc0, "acc0"), (accf, "accf"))]
        self.duration = float(duration)
        self.coefficients = quintic_coefficients(q0a, args[0], self.duration, *args[1:])

    def _evaluate(self, t: np.ndarray) -> State:
        return poly_state(self.coefficients, t)

    def to_piecewise(self) -> PiecewisePolynomial:
        return PiecewisePolynomial(np.array([0.0, self.duration]), self.coefficients[None])

    def __repr__(self) -> str:
        return f"QuinticSegment(n={self.n}, duration={self.duration:.4f} s)"
