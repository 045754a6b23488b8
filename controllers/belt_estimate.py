"""The belt's position and speed as the robot controller knows them: from the encoder count only.

Counts arrive once per PLC scan; the servo needs the belt's position at every path update (and a
little ahead, to lead the servo lag). Speed is the count difference over the last
SPEED_WINDOW_S divided by its time; position between scans is the last count extrapolated at that
speed:  u(t) = n res + v (t - t_n).  A part's position follows from its latched count:
u_part(t) = u_latch + u(t) - n_latch res.
"""

from __future__ import annotations

from collections import deque

# Speed from the counts of the last 0.2 s (chosen: at 0.1 mm a count and 0.2 m/s, 400 counts,
# so the quantisation error of the speed is 0.25 %; a longer window lags a speed change more).
SPEED_WINDOW_S = 0.2


class BeltEstimate:
    """Encoder counts of `resolution_m` each, observed at scan times."""

    def __init__(self, resolution_m: float) -> None:
        self.resolution_m = float(resolution_m)
        self._history: deque[tuple[float, int]] = deque()
        self.t_s: float | None = None
        self.count = 0
        self.speed_mps = 0.0

    def observe(self, t: float, count: int) -> None:
        """The count read at scan time `t` (s)."""
        if self.t_s is not None and t <= self.t_s:
            return
        hist = self._history
        hist.append((t, count))
        while len(hist) > 2 and hist[1][0] <= t - SPEED_WINDOW_S:
            hist.popleft()
        t0, n0 = hist[0]
        if t > t0:
            self.speed_mps = (count - n0) * self.resolution_m / (t - t0)
        self.t_s, self.count = t, count

    def position_m(self, t: float) -> float:
        """Belt travel (m) at time `t`, extrapolated from the last count."""
        if self.t_s is None:
            return 0.0
        return self.count * self.resolution_m + self.speed_mps * (t - self.t_s)

    def travel_since_m(self, count: int, t: float) -> float:
        """Belt travel (m) from the moment the encoder read `count` to time `t`."""
        return self.position_m(t) - count * self.resolution_m
