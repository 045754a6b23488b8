"""Run-time time scaling of a planned trajectory: speed override, reduced speed, controlled stop.

The controller advances a path time s with ds/dt = r(t), where the rate r (1 = as planned) is
slewed toward its target (the speed override, 0 for a stop) at a bounded ramp |dr/dt| <= ramp.
With q(s) the planned trajectory, the commanded motion is
    q(t) = q(s),   qd = q'(s) r,   qdd = q''(s) r^2 + q'(s) dr/dt,
so the robot stays on the planned path at every rate. A stop (target 0) is therefore a
controlled deceleration along the path that then holds with power kept: IEC 60204-1 stop
category 2. From rate r the braking lasts r / ramp seconds and covers r^2 / (2 ramp) of path time.
"""

from __future__ import annotations

import numpy as np

from cell.errors import TrajectoryError
from cell.trajectory.base import Profile, State

# Default ramp of the path rate, 1/s: full speed to standstill in 0.25 s. Chosen so that the
# override term q'(s) dr/dt stays within the joint acceleration limits of arm6 at full speed
# (J1..J3: 4.36 rad/s * 4 /s = 17 rad/s^2, about the 15.7 rad/s^2 limit; models/arm6/dh.toml).
DEFAULT_RAMP_PER_S = 4.0


class PathTimeScaler:
    """Path time s and its rate r, advanced by `step(dt, target_rate)`."""

    def __init__(self, ramp_per_s: float = DEFAULT_RAMP_PER_S) -> None:
        ramp = float(ramp_per_s)
        if not ramp > 0.0 or not np.isfinite(ramp):
            raise TrajectoryError(f"override ramp must be a finite rate > 0 1/s, got {ramp_per_s!r}")
        self.ramp_per_s = ramp
        self.s = 0.0
        self.rate = 0.0
        self.rate_dot = 0.0

    def reset(self, s: float = 0.0, rate: float = 0.0) -> None:
        """Start a trajectory at path time s with rate r (a move from rest may start at any r)."""
        self.s = float(s)
        self.rate = float(rate)
        self.rate_dot = 0.0

    def braking_time_s(self) -> float:
        """Time (s) to bring the current rate to zero."""
        return self.rate / self.ramp_per_s

    def step(self, dt: float, target_rate: float, s_end: float = np.inf) -> float:
        """Advance by dt (s) with the rate slewed toward `target_rate` (>= 0); return s (<= s_end)."""
        if dt < 0.0:
            raise TrajectoryError(f"time went backwards by {-dt:g} s")
        if dt == 0.0:
            return self.s
        target = max(0.0, float(target_rate))
        dr_max = self.ramp_per_s * dt
        new_rate = self.rate + min(max(target - self.rate, -dr_max), dr_max)
        self.rate_dot = (new_rate - self.rate) / dt
        # Trapezoidal rule: exact for a rate that ramps linearly over the step.
        self.s = min(self.s + 0.5 * (self.rate + new_rate) * dt, s_end)
        self.rate = new_rate
        return self.s

    def q_qd(self, profile: Profile) -> tuple[np.ndarray, np.ndarray]:
        """Commanded (q, qd) of `profile` at the current path time and rate (`state` without
        the acceleration, which the servo does not use)."""
        q, dq_ds, _ = profile.at_time(self.s)
        return q, dq_ds * self.rate

    def state(self, profile: Profile) -> State:
        """Commanded (q, qd, qdd) of `profile` at the current path time and rate."""
        q, dq_ds, d2q_ds2 = profile.at_time(self.s)
        r = self.rate
        return q, dq_ds * r, d2q_ds2 * r * r + dq_ds * self.rate_dot
