"""Jerk-limited rest-to-rest profile per joint ("double S"): jerk, acceleration and velocity
bounded, acceleration continuous (Biagiotti & Melchiorri, Trajectory Planning for Automatic
Machines and Robots, 2008, sec. 3.4, with zero end velocities).

For a joint travelling h > 0 under vmax V, amax A, jmax J:
    Tj = A / J and Ta = Tj + V / A if V J >= A^2, else Tj = sqrt(V / J), Ta = 2 Tj;
    Tv = h / V - Ta; if Tv < 0 the cruise speed is not reached: Tv = 0, Tj = A / J,
    Ta = (A^2 / J + sqrt(A^4 / J^2 + 4 h A)) / (2 A), and if Ta < 2 Tj (amax not reached either)
    Tj = (h / (2 J))^(1/3), Ta = 2 Tj.
Peak acceleration a_lim = J Tj, cruise speed v_lim = (Ta - Tj) a_lim, duration T = 2 Ta + Tv.
A longer duration T' is reached by time scaling (V, A, J) by (k, k^2, k^3), k = T / T'.
"""

from __future__ import annotations

import numpy as np

from cell.errors import TrajectoryError
from cell.trajectory.base import Profile, State, as_joint_vector, as_positive
from cell.trajectory.piecewise import PiecewisePolynomial

_MIN_PIECE_S = 1e-12


def _phase_times(h: np.ndarray, V: np.ndarray, A: np.ndarray, J: np.ndarray) -> tuple[np.ndarray, ...]:
    """(Tj, Ta, Tv) per joint for distances h >= 0."""
    reach_a = V * J >= A * A
    Tj = np.where(reach_a, A / J, np.sqrt(V / J))
    Ta = np.where(reach_a, Tj + V / A, 2.0 * Tj)
    Tv = np.divide(h, V) - Ta
    short = Tv < 0.0
    Tj_s = A / J
    Ta_s = (A * A / J + np.sqrt((A * A / J) ** 2 + 4.0 * h * A)) / (2.0 * A)
    tiny = Ta_s < 2.0 * Tj_s
    Tj_t = np.cbrt(h / (2.0 * J))
    Tj = np.where(short, np.where(tiny, Tj_t, Tj_s), Tj)
    Ta = np.where(short, np.where(tiny, 2.0 * Tj_t, Ta_s), Ta)
    Tv = np.where(short, 0.0, Tv)
    zero = h <= 0.0
    return np.where(zero, 0.0, Tj), np.where(zero, 0.0, Ta), np.where(zero, 0.0, Tv)


class DoubleSProfile(Profile):
    """Per-joint jerk-limited profiles from q0 to qf within vmax, amax, jmax (rad/s, /s^2, /s^3).

    `durations=None`: each joint its shortest time; a scalar or (n,) array stretches each joint
    to that time by time scaling (not shorter than its shortest time).
    """

    def __init__(self, q0: object, qf: object, vmax: object, amax: object, jmax: object,
                 durations: object | None = None) -> None:
        self.q0 = as_joint_vector(q0, "q0")
        self.n = self.q0.shape[0]
        self.qf = as_joint_vector(qf, "qf", self.n)
        V = as_positive(vmax, "vmax", self.n)
        A = as_positive(amax, "amax", self.n)
        J = as_positive(jmax, "jmax", self.n)
        delta = self.qf - self.q0
        self.sign, self.distance = np.sign(delta), np.abs(delta)
        Tj, Ta, Tv = _phase_times(self.distance, V, A, J)
        t_min = 2.0 * Ta + Tv
        self.minimum_durations = t_min
        if durations is None:
            T = t_min
        else:
            T = as_joint_vector(durations, "durations", self.n)
            short = T < t_min * (1.0 - 1e-9) - 1e-12
            if np.any(short):
                j = int(np.argmax(short))
                raise TrajectoryError(
                    f"joint {j + 1} needs at least {t_min[j]:.6f} s for {self.distance[j]:.6f} rad "
                    f"under its jerk-limited profile, asked for {T[j]:.6f} s")
            T = np.maximum(T, t_min)
        scale = np.divide(T, t_min, out=np.ones(self.n), where=t_min > 0.0)  # time stretch >= 1
        self.Tj, self.Ta, self.Tv = Tj * scale, Ta * scale, Tv * scale
        self.jerk = np.divide(J, scale**3)
        self.peak_accel = self.jerk * self.Tj
        self.cruise_velocity = (self.Ta - self.Tj) * self.peak_accel
        self.joint_durations = np.where(self.distance > 0.0, T, 0.0)
        self.duration = float(np.max(self.joint_durations)) if self.n else 0.0

    def _accel_phase(self, tau: np.ndarray) -> tuple[np.ndarray, ...]:
        """(s, sd, sdd, sddd) of the acceleration phase at its local time tau in [0, Ta]."""
        Jk, Tj, Ta, al, vl = self.jerk, self.Tj, self.Ta, self.peak_accel, self.cruise_velocity
        r = Ta - tau
        first, last = tau < Tj, tau > Ta - Tj
        s_mid = al / 6.0 * (3 * tau**2 - 3 * Tj * tau + Tj**2)
        s_last = vl * Ta / 2.0 - vl * r + Jk * r**3 / 6.0
        s = np.where(first, Jk * tau**3 / 6.0, np.where(last, s_last, s_mid))
        sd_mid = al * (tau - Tj / 2.0)
        sd = np.where(first, Jk * tau**2 / 2.0, np.where(last, vl - Jk * r**2 / 2.0, sd_mid))
        sdd = np.where(first, Jk * tau, np.where(last, Jk * r, al))
        sddd = np.where(first, Jk, np.where(last, -Jk, 0.0))
        return s, sd, sdd, sddd

    def _state(self, t: np.ndarray) -> tuple[np.ndarray, ...]:
        T = self.joint_durations
        tt = np.minimum(t[:, None], T)
        Ta = self.Ta
        acc = tt <= Ta
        dec = tt >= T - Ta
        a_s, a_sd, a_sdd, a_sddd = self._accel_phase(np.clip(tt, 0.0, Ta))
        d_s, d_sd, d_sdd, d_sddd = self._accel_phase(np.clip(T - tt, 0.0, Ta))
        cruise_s = self.cruise_velocity * (Ta / 2.0 + (tt - Ta))
        mid_dec = acc & dec  # only when Tv = 0, at the join of the two phases
        use_dec = dec & ~(mid_dec & (tt <= T / 2.0))
        use_acc = acc & ~use_dec
        s = np.where(use_acc, a_s, np.where(use_dec, self.distance - d_s, cruise_s))
        sd = np.where(use_acc, a_sd, np.where(use_dec, d_sd, self.cruise_velocity))
        sdd = np.where(use_acc, a_sdd, np.where(use_dec, -d_sdd, 0.0))
        sddd = np.where(use_acc, a_sddd, np.where(use_dec, d_sddd, 0.0))
        moving = (self.distance > 0.0) & (t[:, None] <= T)
        s = np.where(self.distance > 0.0, np.where(t[:, None] > T, self.distance, s), 0.0)
        sd, sdd, sddd = (np.where(moving, x, 0.0) for x in (sd, sdd, sddd))
        return self.q0 + self.sign * s, self.sign * sd, self.sign * sdd, self.sign * sddd

    def _evaluate(self, t: np.ndarray) -> State:
        q, qd, qdd, _ = self._state(t)
        return q, qd, qdd

    def to_piecewise(self) -> PiecewisePolynomial:
        """Cubic pieces between the union of every joint's seven phase boundaries."""
        T, Tj, Ta, Tv = self.joint_durations, self.Tj, self.Ta, self.Tv
        cuts = np.concatenate([[0.0, self.duration], Tj, Ta - Tj, Ta, Ta + Tv, T - Ta + Tj, T - Tj, T])
        cuts = np.unique(np.clip(cuts, 0.0, self.duration))
        breaks = cuts[np.concatenate([[True], np.diff(cuts) > _MIN_PIECE_S])]
        if breaks.shape[0] < 2:
            breaks = np.array([0.0, max(self.duration, _MIN_PIECE_S)])
        breaks[-1] = max(self.duration, breaks[-1])
        start, mid = breaks[:-1], 0.5 * (breaks[:-1] + breaks[1:])
        q, qd, qdd, qddd = self._state(mid)
        h = (mid - start)[:, None]
        c3 = qddd / 6.0
        c2 = 0.5 * qdd - 3.0 * c3 * h
        c1 = qd - 2.0 * c2 * h - 3.0 * c3 * h**2
        c0 = q - c1 * h - c2 * h**2 - c3 * h**3
        return PiecewisePolynomial(breaks, np.stack([c0, c1, c2, c3], axis=1))

    def __repr__(self) -> str:
        return f"DoubleSProfile(n={self.n}, duration={self.duration:.4f} s)"
