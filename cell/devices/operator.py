"""The operator's walking path: waypoints from the scenario -> planar position at time t.

Pure math (the plant sets the operator model's servo targets from it every scan: `x`, `y`, `yaw`
positions and `x_vel`, `y_vel`, `yaw_vel` velocities of models/operator/operator.xml).
Two waypoint forms:
- mode "dwell": (x, y, dwell_s): walk in a straight line at `speed_mps` to (x, y), stay dwell_s,
  then go on; the first waypoint is the start, reached at `start_s` (its dwell is the wait before
  walking).
- mode "timed": (t, x, y): be at (x, y) at time t, straight lines between; each leg's speed must
  not exceed `speed_mps`.
Before the first and after the last waypoint the operator stands still. The heading faces the
walking direction and is kept while standing.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np

from cell.errors import ScenarioError

# ISO 13855:2010 (K = 1600 mm/s) / ISO/TS 15066: walking speed of a person approaching a hazard, m/s.
WALKING_SPEED_MPS = 1.6

Mode = Literal["dwell", "timed"]
# Actuators of models/operator/operator.xml in the order of `OperatorPath.servo_targets`.
SERVO_ACTUATORS: tuple[str, ...] = ("x", "y", "yaw", "x_vel", "y_vel", "yaw_vel")


@dataclass(frozen=True)
class Visit:
    """A stay at a waypoint: where, arrival and departure time (s)."""

    x_m: float
    y_m: float
    arrive_s: float
    leave_s: float


class OperatorPath:
    """Piecewise-linear walking path through scenario waypoints; see the module docstring."""

    def __init__(
        self,
        waypoints: Sequence[Sequence[float]],
        speed_mps: float = WALKING_SPEED_MPS,
        mode: Mode = "dwell",
        start_s: float = 0.0,
        initial_yaw: float = 0.0,
    ) -> None:
        if speed_mps <= 0.0:
            raise ScenarioError(f"operator speed_mps = {speed_mps}: expected > 0 m/s")
        if len(waypoints) == 0:
            raise ScenarioError("operator waypoints: expected at least one waypoint")
        if any(len(w) != 3 for w in waypoints):
            form = "(x, y, dwell_s)" if mode == "dwell" else "(t, x, y)"
            raise ScenarioError(f"operator waypoints: expected each as {form}")
        self.speed_mps = speed_mps
        self.mode = mode
        if mode == "dwell":
            knots, visits = self._from_dwell(waypoints, start_s)
        elif mode == "timed":
            knots, visits = self._from_timed(waypoints)
        else:
            raise ScenarioError(f"operator mode = {mode!r}: expected 'dwell' or 'timed'")
        self.knots = knots
        self.visits = tuple(visits)
        self._yaw = self._leg_headings(initial_yaw)

    def _from_dwell(
        self, waypoints: Sequence[Sequence[float]], start_s: float
    ) -> tuple[np.ndarray, list[Visit]]:
        rows: list[tuple[float, float, float]] = []
        visits: list[Visit] = []
        t = start_s
        prev: tuple[float, float] | None = None
        for k, (x, y, dwell) in enumerate(waypoints):
            if dwell < 0.0:
                raise ScenarioError(f"operator waypoint {k}: dwell_s = {dwell}: expected >= 0")
            if prev is not None:
                t += math.hypot(x - prev[0], y - prev[1]) / self.speed_mps
            rows.append((t, x, y))
            visits.append(Visit(x, y, t, t + dwell))
            t += dwell
            rows.append((t, x, y))
            prev = (x, y)
        return np.array(rows, dtype=float), visits

    def _from_timed(self, waypoints: Sequence[Sequence[float]]) -> tuple[np.ndarray, list[Visit]]:
        knots = np.array(waypoints, dtype=float)
        dt = np.diff(knots[:, 0])
        if np.any(dt < 0.0):
            k = int(np.argmax(dt < 0.0)) + 1
            raise ScenarioError(f"operator waypoint {k}: t = {knots[k, 0]} s is before the previous")
        for k in range(len(dt)):
            dist = math.hypot(*(knots[k + 1, 1:] - knots[k, 1:]))
            if dist > 0.0 and (dt[k] == 0.0 or dist / dt[k] > self.speed_mps * (1.0 + 1e-9)):
                speed = math.inf if dt[k] == 0.0 else dist / dt[k]
                raise ScenarioError(
                    f"operator waypoints {k}->{k + 1}: {dist:.2f} m in {dt[k]:.2f} s needs "
                    f"{speed:.2f} m/s: expected <= speed_mps = {self.speed_mps} m/s"
                )
        visits = [Visit(float(x), float(y), float(t), float(t)) for t, x, y in knots]
        return knots, visits

    def _leg_headings(self, initial_yaw: float) -> np.ndarray:
        """Continuous (unwrapped) heading of each leg; standing legs keep the previous one."""
        d = np.diff(self.knots, axis=0)
        moving = np.hypot(d[:, 1], d[:, 2]) > 0.0
        yaw = np.empty(len(d))
        first = int(np.argmax(moving)) if np.any(moving) else -1
        current = math.atan2(d[first, 2], d[first, 1]) if first >= 0 else initial_yaw
        for k in range(len(d)):
            if moving[k]:
                target = math.atan2(d[k, 2], d[k, 1])
                current += (target - current + math.pi) % (2.0 * math.pi) - math.pi
            yaw[k] = current
        return yaw

    @property
    def start_s(self) -> float:
        """Time of the first waypoint, s."""
        return float(self.knots[0, 0])

    @property
    def end_s(self) -> float:
        """Time the operator stops for good at the last waypoint, s."""
        return float(self.knots[-1, 0])

    def _leg(self, t: float) -> int:
        """Index of the leg in progress at t (right-continuous), -1 before, len-1 legs after."""
        return int(np.searchsorted(self.knots[:, 0], t, side="right")) - 1

    def position(self, t: float) -> np.ndarray:
        """Planar position (x, y) at time t, m."""
        tk = self.knots[:, 0]
        return np.array([np.interp(t, tk, self.knots[:, 1]), np.interp(t, tk, self.knots[:, 2])])

    def velocity(self, t: float) -> np.ndarray:
        """Planar velocity (vx, vy) at time t (of the leg starting at t at a knot), m/s."""
        k = self._leg(t)
        if k < 0 or k >= len(self.knots) - 1:
            return np.zeros(2)
        dt = self.knots[k + 1, 0] - self.knots[k, 0]
        if dt <= 0.0:
            return np.zeros(2)
        return (self.knots[k + 1, 1:] - self.knots[k, 1:]) / dt

    def yaw(self, t: float) -> float:
        """Heading about z at time t (continuous across turns), rad."""
        if len(self._yaw) == 0:
            return 0.0
        k = min(max(self._leg(t), 0), len(self._yaw) - 1)
        return float(self._yaw[k])

    def at_time(self, t: float) -> tuple[np.ndarray, np.ndarray, float]:
        """(position (2,), velocity (2,), yaw) at time t: the servo targets of the operator."""
        return self.position(t), self.velocity(t), self.yaw(t)

    def servo_targets(self, t: float) -> np.ndarray:
        """Targets of SERVO_ACTUATORS at t: x, y, yaw positions, then their velocities.

        The yaw velocity target is 0: the heading turns at corners within the yaw servo's
        bandwidth rather than along a planned profile.
        """
        p, v, yaw = self.at_time(t)
        return np.array([p[0], p[1], yaw, v[0], v[1], 0.0])
