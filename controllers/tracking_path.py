"""A station's work on one part as a timed path in the PART's frame: approach, seam, depart.

The seam comes as points in the part frame (a polyline; arcs sampled finely). The TCP descends
from `approach_m` above the seam start to it, traces the seam at `process_speed_mps` (process on),
and departs to `approach_m` above the seam end. Each straight piece (the descent, every run of the
seam between corners sharper than CORNER_DEG, the departure) is traversed rest to rest along its
arc length with a trapezoidal speed profile (accelerate at `accel_mps2`, cruise, decelerate), so
the TCP never turns a corner at speed. Times in s, lengths in m, frames: part_p_tcp.
"""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from cell.errors import ScenarioError

# A seam point where the direction turns by more than this is a corner: the TCP stops there, deg.
CORNER_DEG = 20.0


def trapezoid_time_s(length_m: float, speed_mps: float, accel_mps2: float) -> float:
    """Rest-to-rest time over `length_m` at most `speed_mps`, `accel_mps2` (triangular if short):
    T = L/v + v/a when L >= v^2/a, else 2 sqrt(L/a)."""
    if length_m <= 0.0:
        return 0.0
    if length_m >= speed_mps ** 2 / accel_mps2:
        return length_m / speed_mps + speed_mps / accel_mps2
    return 2.0 * math.sqrt(length_m / accel_mps2)


def trapezoid_distance_m(t: float, length_m: float, speed_mps: float, accel_mps2: float) -> float:
    """Distance covered at time `t` of that rest-to-rest profile (clamped to [0, length_m])."""
    total = trapezoid_time_s(length_m, speed_mps, accel_mps2)
    if t <= 0.0 or total == 0.0:
        return 0.0
    if t >= total:
        return length_m
    v = min(speed_mps, math.sqrt(length_m * accel_mps2))   # the peak speed reached
    t_acc = v / accel_mps2
    if t < t_acc:
        return 0.5 * accel_mps2 * t * t
    if t > total - t_acc:
        r = total - t
        return length_m - 0.5 * accel_mps2 * r * r
    return 0.5 * accel_mps2 * t_acc * t_acc + v * (t - t_acc)


@dataclass(frozen=True)
class _Piece:
    """One straight-profiled piece: its polyline, cumulative arc length, limits and start time."""

    points: NDArray[np.float64]
    s: NDArray[np.float64]
    speed_mps: float
    accel_mps2: float
    t0_s: float
    duration_s: float
    process: bool

    def at(self, t_local: float) -> NDArray[np.float64]:
        dist = trapezoid_distance_m(t_local, float(self.s[-1]), self.speed_mps, self.accel_mps2)
        k = min(max(int(np.searchsorted(self.s, dist, side="right")) - 1, 0), len(self.s) - 2)
        span = self.s[k + 1] - self.s[k]
        f = 0.0 if span <= 0.0 else (dist - self.s[k]) / span
        return self.points[k] + f * (self.points[k + 1] - self.points[k])


def _polyline(points: NDArray[np.float64]) -> NDArray[np.float64]:
    return np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(points, axis=0), axis=1))])


def split_at_corners(seam: NDArray[np.float64], corner_deg: float = CORNER_DEG
                     ) -> list[NDArray[np.float64]]:
    """The seam's runs between corners (turns sharper than `corner_deg`), each a polyline."""
    d = np.diff(seam, axis=0)
    runs, start = [], 0
    for i in range(1, len(d)):
        a, b = d[i - 1], d[i]
        cos = float(a @ b / (np.linalg.norm(a) * np.linalg.norm(b)))
        if cos < math.cos(math.radians(corner_deg)):
            runs.append(seam[start:i + 1])
            start = i
    runs.append(seam[start:])
    return runs


class WorkPath:
    """The timed approach-seam-depart path of one station on one part (module docstring)."""

    def __init__(self, seam_points: ArrayLike, *, approach_m: float, process_speed_mps: float,
                 approach_speed_mps: float, accel_mps2: float) -> None:
        seam = np.asarray(seam_points, dtype=float)
        if seam.ndim != 2 or seam.shape[1] != 3 or len(seam) < 2:
            raise ScenarioError(f"seam: expected two or more points (n, 3), got shape {seam.shape}")
        keep = np.concatenate([[True], np.linalg.norm(np.diff(seam, axis=0), axis=1) > 1e-12])
        seam = seam[keep]
        up = np.array([0.0, 0.0, approach_m])
        self.approach_point = seam[0] + up
        self.depart_point = seam[-1] + up
        pieces: list[tuple[NDArray[np.float64], float, bool]] = [
            (np.array([self.approach_point, seam[0]]), approach_speed_mps, False)]
        pieces += [(run, process_speed_mps, True) for run in split_at_corners(seam)]
        pieces.append((np.array([seam[-1], self.depart_point]), approach_speed_mps, False))
        self.pieces: list[_Piece] = []
        t = 0.0
        for pts, v, process in pieces:
            s = _polyline(pts)
            dur = trapezoid_time_s(float(s[-1]), v, accel_mps2)
            self.pieces.append(_Piece(pts, s, v, accel_mps2, t, dur, process))
            t += dur
        self.duration_s = t
        self.seam = seam
        self.seam_length_m = float(_polyline(seam)[-1])
        self._starts = [p.t0_s for p in self.pieces]

    def _piece(self, t: float) -> _Piece:
        k = max(bisect.bisect_right(self._starts, t) - 1, 0)
        return self.pieces[k]

    def point(self, t: float) -> NDArray[np.float64]:
        """part_p_tcp at time `t` (s) of the work (clamped to its start and end)."""
        t = min(max(t, 0.0), self.duration_s)
        piece = self._piece(t)
        return piece.at(t - piece.t0_s)

    def process_on(self, t: float) -> bool:
        """Whether the TCP is on the seam (process on) at time `t`."""
        return 0.0 <= t <= self.duration_s and self._piece(t).process
