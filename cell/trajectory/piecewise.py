"""Piecewise polynomials in time: the fast form a planned profile is run from at run time.

Segment k covers [breaks[k], breaks[k+1]] with q(t) = sum_j c[k, j] (t - breaks[k])^j per joint.
Every profile of this package is piecewise polynomial, so this is exact, not a fit: the
run-time `at_time` is one bisection and one (3, deg+1) @ (deg+1, n) product, a few microseconds,
where the general vectorised evaluation costs tens (the robot controller calls it at 250 Hz).
"""

from __future__ import annotations

from bisect import bisect_right

import numpy as np

from cell.trajectory.base import State


class PiecewisePolynomial:
    """breaks (k+1,) increasing from 0; coeffs (k, deg+1, n) in local time of each segment."""

    def __init__(self, breaks: np.ndarray, coeffs: np.ndarray) -> None:
        self.breaks = np.asarray(breaks, dtype=float)
        self.coeffs = np.asarray(coeffs, dtype=float)
        self._breaks_list = self.breaks.tolist()
        self.duration = float(self.breaks[-1])
        self.degree = self.coeffs.shape[1] - 1
        self._q_end = self._powers(self.duration - float(self.breaks[-2]))[0] @ self.coeffs[-1]
        self._rest = np.zeros(self.coeffs.shape[2])

    def _powers(self, tau: float) -> np.ndarray:
        """Rows d^i/dt^i of [1, tau, tau^2, ...] for i = 0, 1, 2 (built from Python floats: a
        (3, deg+1) array filled element by element costs several times more). The cubic and
        quadratic pieces the planner makes take a flat literal, with the same floating-point
        operations as the general form (`_powers_general`), so bit for bit the same rows."""
        deg = self.degree
        if deg == 3:
            t2 = tau * tau
            return np.array((1.0, tau, t2, t2 * tau, 0.0, 1.0, 2 * tau, 3 * tau ** 2,
                             0.0, 0.0, 2.0, 6 * tau)).reshape(3, 4)
        if deg == 2:
            return np.array((1.0, tau, tau * tau, 0.0, 1.0, 2 * tau, 0.0, 0.0, 2.0)).reshape(3, 3)
        return self._powers_general(tau)

    def _powers_general(self, tau: float) -> np.ndarray:
        """`_powers` for any degree."""
        deg = self.degree
        row0 = [1.0] * (deg + 1)
        pw = 1.0
        for j in range(deg + 1):
            row0[j] = pw
            pw *= tau
        row1 = [0.0] + [j * (tau ** (j - 1)) for j in range(1, deg + 1)]
        row2 = ([0.0, 0.0] + [j * (j - 1) * (tau ** (j - 2)) for j in range(2, deg + 1)])[:deg + 1]
        return np.array((row0, row1, row2))

    def at_time(self, t: float) -> State:
        """(q, qd, qdd) at t; before 0 the start at rest, after the duration the end at rest."""
        if t > self.duration:
            return self._q_end.copy(), self._rest.copy(), self._rest.copy()
        if t <= 0.0:
            c0 = self.coeffs[0]
            if t < 0.0:
                return c0[0].copy(), self._rest.copy(), self._rest.copy()
            return c0[0].copy(), c0[1].copy(), 2.0 * c0[2] if self.degree >= 2 else self._rest.copy()
        k = min(bisect_right(self._breaks_list, t) - 1, self.coeffs.shape[0] - 1)
        out = self._powers(t - self._breaks_list[k]) @ self.coeffs[k]
        return out[0], out[1], out[2]
