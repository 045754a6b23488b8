"""Velocity-limited trapezoidal profile per joint: accelerate at amax, cruise, decelerate.

For a joint that travels D = |qf - q0| with limits vmax, amax the shortest rest-to-rest time is
    T_min = D / vmax + vmax / amax      if D >= vmax^2 / amax (it reaches vmax),
    T_min = 2 sqrt(D / amax)            otherwise (triangular profile, peak a T / 2).
Stretched to a longer time T at the same acceleration, the cruise velocity solves
D = v (T - v / amax):  v = 2 D / (T + sqrt(T^2 - 4 D / amax))  (the stable root, v <= vmax).
Every joint has its own duration; a joint that has arrived holds its target.
"""

from __future__ import annotations

import numpy as np

from cell.errors import TrajectoryError
from cell.trajectory.base import Profile, State, as_joint_vector, as_positive
from cell.trajectory.piecewise import PiecewisePolynomial

# Relative slack when checking a requested duration against the shortest one (float rounding).
_DURATION_RTOL = 1e-9
# Shortest piece (s) kept when the phase boundaries of several joints nearly coincide.
_MIN_PIECE_S = 1e-12


def minimum_durations(distance: np.ndarray, vmax: np.ndarray, amax: np.ndarray) -> np.ndarray:
    """Shortest rest-to-rest time (s) per joint for |distance| under vmax, amax."""
    d = np.abs(distance)
    reaches = d >= vmax**2 / amax
    return np.where(reaches, d / vmax + vmax / amax, 2.0 * np.sqrt(d / amax))


class TrapezoidalProfile(Profile):
    """Per-joint trapezoids from q0 to qf within vmax (rad/s) and amax (rad/s^2).

    `durations=None` gives every joint its shortest time (slew motion); a scalar or (n,) array
    stretches each joint to that time (it must not be shorter than the joint's shortest time).
    """

    def __init__(self, q0: object, qf: object, vmax: object, amax: object,
                 durations: object | None = None) -> None:
        self.q0 = as_joint_vector(q0, "q0")
        self.n = self.q0.shape[0]
        self.qf = as_joint_vector(qf, "qf", self.n)
        self.vmax = as_positive(vmax, "vmax", self.n)
        self.amax = as_positive(amax, "amax", self.n)
        delta = self.qf - self.q0
        self.sign = np.sign(delta)
        self.distance = np.abs(delta)
        t_min = minimum_durations(self.distance, self.vmax, self.amax)
        self.minimum_durations = t_min
        if durations is None:
            t_joint = t_min
        else:
            t_joint = as_joint_vector(durations, "durations", self.n)
            short = t_joint < t_min * (1.0 - _DURATION_RTOL) - 1e-12
            if np.any(short):
                j = int(np.argmax(short))
                raise TrajectoryError(
                    f"joint {j + 1} needs at least {t_min[j]:.6f} s to travel "
                    f"{self.distance[j]:.6f} rad "
                    f"within vmax {self.vmax[j]:g} rad/s and amax {self.amax[j]:g} rad/s^2, "
                    f"asked for {t_joint[j]:.6f} s")
            t_joint = np.maximum(t_joint, t_min)
        disc = np.maximum(t_joint**2 - 4.0 * self.distance / self.amax, 0.0)
        denom = t_joint + np.sqrt(disc)
        v = np.divide(2.0 * self.distance, denom, out=np.zeros(self.n), where=denom > 0.0)
        self.cruise_velocity = np.minimum(v, self.vmax)
        self.accel_time = self.cruise_velocity / self.amax
        self.joint_durations = t_joint
        self.duration = float(np.max(t_joint)) if self.n else 0.0

    def _evaluate(self, t: np.ndarray) -> State:
        tt = np.minimum(t[:, None], self.joint_durations)
        a, v, ta, T, D = self.amax, self.cruise_velocity, self.accel_time, self.joint_durations, \
            self.distance
        tr = T - tt  # time remaining for each joint
        accel = tt < ta
        decel = tr < ta
        s_acc = 0.5 * a * tt**2
        s_cruise = 0.5 * a * ta**2 + v * (tt - ta)
        s_dec = D - 0.5 * a * tr**2
        s = np.where(accel & ~decel, s_acc, np.where(decel, s_dec, s_cruise))
        # At the peak of a triangular profile both phases meet; take the nearer formula.
        both = accel & decel
        s = np.where(both, np.where(tt <= T / 2.0, s_acc, s_dec), s)
        sd = np.where(both, np.where(tt <= T / 2.0, a * tt, a * tr),
                      np.where(accel, a * tt, np.where(decel, a * tr, v)))
        sdd = np.where(both, np.where(tt <= T / 2.0, a, -a),
                       np.where(accel, a, np.where(decel, -a, 0.0)))
        arrived = t[:, None] > T
        sd = np.where(arrived, 0.0, sd)
        sdd = np.where(arrived, 0.0, sdd)
        s = np.where(arrived, D, s)
        return self.q0 + self.sign * s, self.sign * sd, self.sign * sdd

    def to_piecewise(self) -> PiecewisePolynomial:
        """Quadratic pieces between the union of every joint's phase boundaries."""
        T, ta = self.joint_durations, self.accel_time
        cuts = np.unique(np.concatenate([[0.0, self.duration], ta, T - ta, T]))
        cuts = cuts[(cuts >= 0.0) & (cuts <= self.duration)]
        keep = np.concatenate([[True], np.diff(cuts) > _MIN_PIECE_S])
        breaks = cuts[keep]
        if breaks.shape[0] < 2:
            breaks = np.array([0.0, max(self.duration, _MIN_PIECE_S)])
        breaks[-1] = max(self.duration, breaks[-1])
        start, mid = breaks[:-1], 0.5 * (breaks[:-1] + breaks[1:])
        q, qd, qdd = self._evaluate(mid)
        # Each joint is one quadratic on every piece: Taylor coefficients about the piece start.
        h = (mid - start)[:, None]
        c2 = 0.5 * qdd
        c1 = qd - qdd * h
        c0 = q - c1 * h - c2 * h**2
        return PiecewisePolynomial(breaks, np.stack([c0, c1, c2], axis=1))

    def __repr__(self) -> str:
        return (f"TrapezoidalProfile(n={self.n}, duration={self.duration:.4f} s, "
                f"joint durations={np.round(self.joint_durations, 4).tolist()})")
