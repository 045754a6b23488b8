"""A robot's zone flags: whether the flange or any TCP is inside each zone box, from FK of the
measured joints, with FK skipped while it cannot change a flag.

With the points computed at joints q0 at least `margin` (m) from every zone face (inside or out,
measured per axis), a point at joints q has moved at most sum_i |q_i - q0_i| R_i (m), R_i bounding
the distance of every point from revolute axis i, 1 for a slide (`DHRobot.axis_reach_bound_m`,
integrated along the straight line from q0 to q in joint space): while that stays below the
margin no point can have crossed a face, and the flags are those at q0, exactly. A prismatic
joint without limits (a rail of unknown travel) has no bound: then FK runs on every change of the
joints beyond the caller's tolerance.
"""

from __future__ import annotations

import math
from typing import Callable

import numpy as np

from cell.errors import ScenarioError
from cell.kinematics.dh import DHRobot

# Zone margins are shortened by this (m) against rounding in FK and the margin itself.
ZONE_MARGIN_ROUNDING_M = 1e-9


def zone_boxes(zones: dict[str, tuple[object, object]] | None
               ) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """The zones as (lo, hi) arrays, each checked to be two points with lo <= hi."""
    boxes = {k: (np.asarray(lo, dtype=float), np.asarray(hi, dtype=float))
             for k, (lo, hi) in (zones or {}).items()}
    for zone, (lo, hi) in boxes.items():
        if lo.shape != (3,) or hi.shape != (3,) or np.any(lo > hi):
            raise ScenarioError(f"zone {zone!r}: expected (lo_xyz, hi_xyz) with lo <= hi")
    return boxes


class ZoneFlags:
    """The flags of the boxes of `zone_boxes` in world coordinates for the points that
    `tcp_points(q)` returns (an (m, 3) array: the flange, then each TCP at `tcp_offsets` from it
    in the flange frame)."""

    def __init__(self, zones: dict[str, tuple[np.ndarray, np.ndarray]], robot: DHRobot,
                 tcp_points: Callable[[np.ndarray], np.ndarray], tcp_offsets: np.ndarray) -> None:
        self.zones = zones
        self._tcp_points = tcp_points
        self._q: list[float] | None = None     # joints the cached flags are for
        self._flags: dict[str, bool] = {}
        self._margin_m = -np.inf
        try:
            self._reach_m = robot.axis_reach_bound_m(tcp_offsets).tolist()
            self.bound = True     # False: FK on every change beyond the tolerance
        except ValueError:
            self._reach_m = [math.inf] * robot.n
            self.bound = False

    def flags(self, q: np.ndarray, q_tol_rad: float) -> dict[str, bool]:
        """For each zone, whether a point is inside at joints q; the cached flags while no joint
        moved more than q_tol_rad or the bound shows no point can have reached a face."""
        if not self.zones:
            return {}
        last = self._q
        if last is not None:
            dq = [abs(a - b) for a, b in zip(q.tolist(), last)]
            if max(dq) <= q_tol_rad:
                return dict(self._flags)
            if self.bound and sum(d * r for d, r in zip(dq, self._reach_m)) < self._margin_m:
                return dict(self._flags)
        pts = self._tcp_points(q)
        self._q = q.tolist()
        self._flags = {z: bool(np.any(np.all((pts >= lo) & (pts <= hi), axis=1)))
                       for z, (lo, hi) in self.zones.items()}
        # Per point and zone, the distance to the nearest face to cross (per axis, an L-infinity
        # distance, which no Euclidean displacement smaller than it can cover).
        margin = np.inf
        for lo, hi in self.zones.values():
            inside = np.minimum(pts - lo, hi - pts).min(axis=1)      # > 0 inside: to leave
            outside = np.maximum(lo - pts, pts - hi).max(axis=1)     # > 0 outside: to enter
            margin = min(margin, float(np.abs(np.where(inside >= 0.0, inside, outside)).min()))
        self._margin_m = margin - ZONE_MARGIN_ROUNDING_M
        return dict(self._flags)
