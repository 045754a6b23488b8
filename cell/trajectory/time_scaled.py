"""Uniform time scaling of a planned trajectory: the same path, k times slower.

    q_k(t) = q(t / k),   qd_k = qd(t / k) / k,   qdd_k = qdd(t / k) / k^2,   duration k T
so joint torques become tau_k = c(q) + (tau - c(q)) / k^2: the inertial, Coriolis and centrifugal
part falls with k^2 while gravity stays (the payload check uses this). A piecewise polynomial
stays exact: breaks times k, the coefficient of tau^j divided by k^j.
"""

from __future__ import annotations

import math

import numpy as np

from cell.errors import TrajectoryError
from cell.trajectory.base import Profile, State
from cell.trajectory.joint_trajectory import JointTrajectory
from cell.trajectory.piecewise import PiecewisePolynomial


class TimeScaledProfile(Profile):
    """`profile` run k >= 1 times slower (k = 1: unchanged)."""

    def __init__(self, profile: Profile, factor: float) -> None:
        k = float(factor)
        if not (math.isfinite(k) and k >= 1.0):
            raise TrajectoryError(f"time scale factor must be a finite number >= 1, got {factor!r}")
        self.base = profile
        self.factor = k
        self.n = profile.n
        self.duration = profile.duration * k

    def _evaluate(self, t: np.ndarray) -> State:
        k = self.factor
        q, qd, qdd = self.base._evaluate(np.clip(t / k, 0.0, self.base.duration))
        return q, qd / k, qdd / (k * k)

    def to_piecewise(self) -> PiecewisePolynomial | None:
        pp = self.base.to_piecewise()
        if pp is None:
            return None
        powers = self.factor ** -np.arange(pp.coeffs.shape[1], dtype=float)
        return PiecewisePolynomial(pp.breaks * self.factor, pp.coeffs * powers[None, :, None])


def time_scaled(trajectory: JointTrajectory, factor: float) -> JointTrajectory:
    """The trajectory k times slower, same kind; info["time_scale"] records k."""
    info = {**trajectory.info, "time_scale": float(factor) * trajectory.info.get("time_scale", 1.0)}
    return JointTrajectory(TimeScaledProfile(trajectory, factor), trajectory.kind,
                           trajectory.joint_durations * float(factor), info)
