"""The common interface of every joint-space profile: offline plan, then `at_time` and `sample`.

A profile is vectorised over joints: positions are arrays of shape (n,). `at_time(t)` clamps t to
[0, duration] (the profile holds its end state outside), `sample(rate_hz)` evaluates it at the
path-update rate, k / rate_hz for k = 0, 1, ... with the last sample at exactly `duration`.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from typing import TYPE_CHECKING

import numpy as np

from cell.errors import TrajectoryError

if TYPE_CHECKING:
    from cell.trajectory.piecewise import PiecewisePolynomial

# Lecture notes, Unit IV "Trajectory Generation": path-update rates of typical manipulator
# systems lie between 60 and 2000 Hz.
PATH_RATE_MIN_HZ = 60.0
PATH_RATE_MAX_HZ = 2000.0
PATH_RATE_DEFAULT_HZ = 250.0

State = tuple[np.ndarray, np.ndarray, np.ndarray]


def validate_rate(rate_hz: float) -> float:
    """Return `rate_hz` as a float, or raise TrajectoryError outside 60..2000 Hz."""
    rate = float(rate_hz)
    if not (PATH_RATE_MIN_HZ <= rate <= PATH_RATE_MAX_HZ) or not math.isfinite(rate):
        raise TrajectoryError(
            f"path-update rate {rate_hz!r} Hz is outside {PATH_RATE_MIN_HZ:g}..{PATH_RATE_MAX_HZ:g} Hz")
    return rate


def as_joint_vector(x: object, name: str, n: int | None = None) -> np.ndarray:
    """`x` as a finite float array of shape (n,) (a scalar is broadcast when n is given)."""
    arr = np.atleast_1d(np.asarray(x, dtype=float))
    if arr.ndim != 1:
        raise TrajectoryError(f"{name} must be a vector of joint values, got shape {arr.shape}")
    if n is not None:
        if arr.shape == (1,) and n != 1:
            arr = np.full(n, arr[0])
        if arr.shape != (n,):
            raise TrajectoryError(f"{name} must have {n} joint values, got {arr.shape[0]}")
    if not np.all(np.isfinite(arr)):
        raise TrajectoryError(f"{name} has a non-finite value: {arr}")
    return arr


def as_positive(x: object, name: str, n: int) -> np.ndarray:
    """A per-joint limit vector of shape (n,), every entry > 0."""
    arr = as_joint_vector(x, name, n)
    if np.any(arr <= 0.0):
        raise TrajectoryError(f"{name} must be > 0 for every joint, got {arr}")
    return arr


def poly_state(coeffs: np.ndarray, t: np.ndarray) -> State:
    """Position, velocity, acceleration of sum_k c_k t^k; coeffs (deg+1, n), t (m,) -> (m, n) each."""
    tt = t[:, None]
    deg = coeffs.shape[0] - 1
    q = np.zeros((t.shape[0], coeffs.shape[1]))
    qd = np.zeros_like(q)
    qdd = np.zeros_like(q)
    for k in range(deg, -1, -1):  # Horner's scheme for q and its two derivatives
        qdd = qdd * tt + 2.0 * qd
        qd = qd * tt + q
        q = q * tt + coeffs[k]
    return q, qd, qdd


class Profile(ABC):
    """A joint-space motion of n joints over [0, duration] seconds."""

    duration: float
    n: int

    @abstractmethod
    def _evaluate(self, t: np.ndarray) -> State:
        """State at times t (m,), already clamped to [0, duration]: three (m, n) arrays."""

    def evaluate(self, t: np.ndarray) -> State:
        """State at an array of times (m,), each clamped to [0, duration]: three (m, n) arrays."""
        tc = np.clip(np.asarray(t, dtype=float).reshape(-1), 0.0, self.duration)
        q, qd, qdd = self._evaluate(tc)
        # Outside the profile the joints hold the end state at rest.
        t_raw = np.asarray(t, dtype=float).reshape(-1)
        outside = (t_raw < 0.0) | (t_raw > self.duration)
        if np.any(outside):
            qd = np.where(outside[:, None], 0.0, qd)
            qdd = np.where(outside[:, None], 0.0, qdd)
        return q, qd, qdd

    def to_piecewise(self) -> PiecewisePolynomial | None:
        """The profile as exact polynomial pieces for fast run-time evaluation (None if not)."""
        return None

    def at_time(self, t: float) -> State:
        """(q, qd, qdd) at time t, each of shape (n,); t is clamped to [0, duration]."""
        q, qd, qdd = self.evaluate(np.array([float(t)]))
        return q[0], qd[0], qdd[0]

    def sample_times(self, rate_hz: float = PATH_RATE_DEFAULT_HZ) -> np.ndarray:
        """k / rate_hz for k = 0, 1, ..., with the last time at exactly `duration`."""
        rate = validate_rate(rate_hz)
        steps = max(1, math.ceil(self.duration * rate - 1e-9))
        t = np.arange(steps + 1, dtype=float) / rate
        t[-1] = self.duration
        return t

    def sample(self, rate_hz: float = PATH_RATE_DEFAULT_HZ) -> tuple[np.ndarray, ...]:
        """(t, q, qd, qdd) at the path-update rate: t (m,), the others (m, n)."""
        t = self.sample_times(rate_hz)
        q, qd, qdd = self.evaluate(t)
        return t, q, qd, qdd

    @property
    def q_start(self) -> np.ndarray:
        """Joint positions at t = 0."""
        return self.at_time(0.0)[0]

    @property
    def q_end(self) -> np.ndarray:
        """Joint positions at t = duration."""
        return self.at_time(self.duration)[0]
