"""Cubic polynomials in joint space, as in the lecture notes (Unit IV, "Cubic Polynomials").

theta(t) = a0 + a1 t + a2 t^2 + a3 t^3                                            (3)
With zero end velocities (eq. 6) and with given end velocities theta_dot_0, theta_dot_f (eq. 9):
    a0 = theta0, a1 = theta_dot_0,
    a2 = 3 (thetaf - theta0) / tf^2 - 2 theta_dot_0 / tf - theta_dot_f / tf,
    a3 = -2 (thetaf - theta0) / tf^3 + (theta_dot_f + theta_dot_0) / tf^2.
Eq. (6) is eq. (9) with theta_dot_0 = theta_dot_f = 0.
"""

from __future__ import annotations

import numpy as np

from cell.errors import TrajectoryError
from cell.trajectory.base import Profile, State, as_joint_vector, poly_state
from cell.trajectory.piecewise import PiecewisePolynomial


def cubic_coefficients(theta0: object, thetaf: object, tf: float, v0: object = 0.0,
                       vf: object = 0.0) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(a0, a1, a2, a3) of the cubic from theta0 to thetaf in tf seconds, notes eqs (6) and (9).

    Scalars or arrays of joint values (broadcast together); tf > 0 in seconds.
    """
    tf = float(tf)
    if not tf > 0.0 or not np.isfinite(tf):
        raise TrajectoryError(f"cubic duration tf must be a finite time > 0 s, got {tf!r}")
    th0, thf, dth0, dthf = np.broadcast_arrays(*(np.asarray(x, dtype=float)
                                                 for x in (theta0, thetaf, v0, vf)))
    delta = thf - th0
    a0 = th0.copy()
    a1 = dth0.copy()
    a2 = 3.0 / tf**2 * delta - 2.0 / tf * dth0 - 1.0 / tf * dthf
    a3 = -2.0 / tf**3 * delta + 1.0 / tf**2 * (dthf + dth0)
    return a0, a1, a2, a3


class CubicSegment(Profile):
    """One cubic per joint from q0 to qf in `duration` s with end velocities v0, vf (notes eq. 9)."""

    def __init__(self, q0: object, qf: object, duration: float, v0: object = 0.0,
                 vf: object = 0.0) -> None:
        q0a = as_joint_vector(q0, "q0")
        self.n = q0a.shape[0]
        qfa = as_joint_vector(qf, "qf", self.n)
        v0a = as_joint_vector(v0, "v0", self.n)
        vfa = as_joint_vector(vf, "vf", self.n)
        self.duration = float(duration)
        self.coefficients = np.stack(cubic_coefficients(q0a, qfa, self.duration, v0a, vfa))

    def _evaluate(self, t: np.ndarray) -> State:
        return poly_state(self.coefficients, t)

    def to_piecewise(self) -> PiecewisePolynomial:
        return PiecewisePolynomial(np.array([0.0, self.duration]), self.coefficients[None])

    def __repr__(self) -> str:
        return f"CubicSegment(n={self.n}, duration={self.duration:.4f} s)"
