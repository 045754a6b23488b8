"""A station's tracking window in belt coordinates, and the continuous line's analytic estimate.

Positions are a part's origin along the transfer minus the station's `x_m` (m, + downstream).
The robot starts a part once it has reached `start_m`; a part past `max_start_m` is not started;
the robot must have left the part before it reaches `end_m` (the end-of-work-area limit).

Engaged time T_e = sync time + work time (the robot on the part). A part started at u0 finishes
at u0 + v T_e, so a part started at the window start fits while v T_e <= end_m - start_m:
  v_window = (end_m - start_m) / T_e.
The robot is back for the next part, a pitch p later, only while its cycle T_c (sync, work,
return) fits the arrival interval p / v:  v_pitch = p / T_c.
T_e and T_c grow a little with v (the part moves on while the robot comes and goes), so each
limit is the fixed point of its formula. The line then does v / p parts per second (the belt's
speed over the part pitch), every part served; above min(v_window, v_pitch) of the slowest
station the estimate stops holding.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from cell.errors import ScenarioError

# The speed limits' fixed-point iteration: rounds at most, and the change that ends it (m/s).
FIXED_POINT_ROUNDS = 50
FIXED_POINT_TOL_MPS = 1e-9

# Missed-part causes (report keys).
MISSED_PASSED = "passed_unserved"      # past the maximum start distance before the robot was free
MISSED_NO_FIT = "cannot_finish"        # would cross the end-of-work-area limit if started
MISSED_WINDOW_END = "window_end"       # crossed the end-of-work-area limit with the robot on it
MISSED_ALARM = "station_alarm"         # passed while the station stood in alarm
MISSED_UNREACHABLE = "unreachable"     # the tracked path left the robot's reach
MISSED_CAUSES = (MISSED_PASSED, MISSED_NO_FIT, MISSED_WINDOW_END, MISSED_ALARM,
                 MISSED_UNREACHABLE)


@dataclass(frozen=True)
class TrackingWindow:
    """start_m <= max_start_m < end_m, metres relative to the station along the belt."""

    start_m: float
    max_start_m: float
    end_m: float

    def __post_init__(self) -> None:
        if not self.start_m <= self.max_start_m < self.end_m:
            raise ScenarioError(
                f"tracking window: expected window_start_m <= window_max_start_m < window_end_m, "
                f"got {self.start_m:g}, {self.max_start_m:g}, {self.end_m:g}")

    @property
    def length_m(self) -> float:
        """From the start distance to the end-of-work-area limit, m."""
        return self.end_m - self.start_m

    def fits(self, u_m: float, speed_mps: float, engaged_s: float) -> bool:
        """Whether a part at `u_m` now, started now, is left before the end limit."""
        return u_m + speed_mps * engaged_s <= self.end_m


def window_speed_limit_mps(window: TrackingWindow, engaged_s: float) -> float:
    """Highest belt speed at which a part started at the window start finishes inside it."""
    return window.length_m / engaged_s


def pitch_speed_limit_mps(pitch_m: float, cycle_s: float) -> float:
    """Highest belt speed at which the robot's cycle fits the arrival interval pitch / speed."""
    return pitch_m / cycle_s


def fixed_point_mps(limit: Callable[[float], float], start_mps: float) -> float:
    """The speed v = limit(v): a station's times grow a little with the belt speed (the part
    moves on while the robot comes and goes), so its limit is where the two meet, found by
    iterating from `start_mps` (the times change slowly with v: the iteration contracts)."""
    v = start_mps
    for _ in range(FIXED_POINT_ROUNDS):
        nxt = limit(v)
        if abs(nxt - v) <= FIXED_POINT_TOL_MPS:
            return nxt
        v = nxt
    return v


def analytic_line(speed_mps: float, pitch_m: float,
                  stations: dict[str, tuple[TrackingWindow, Callable[[float], float],
                                            Callable[[float], float]]]) -> dict[str, object]:
    """The line's estimate: `stations` maps a station to (window, engaged_s(v), cycle_s(v)).

    Returns parts per second (speed / pitch), each station's two speed limits (each the fixed
    point of its formula) with its engaged and cycle times at `speed_mps`, the station and limit
    where the estimate stops holding (the lowest), and whether it holds at `speed_mps`."""
    limits = {}
    for st, (w, engaged, cycle) in stations.items():
        limits[st] = {
            "window_mps": fixed_point_mps(lambda v: window_speed_limit_mps(w, engaged(v)),
                                          speed_mps),
            "pitch_mps": fixed_point_mps(lambda v: pitch_speed_limit_mps(pitch_m, cycle(v)),
                                         speed_mps),
            "engaged_s": engaged(speed_mps), "cycle_s": cycle(speed_mps)}
    worst_station, worst_kind, worst = "", "", float("inf")
    for st, lim in limits.items():
        for kind in ("window_mps", "pitch_mps"):
            if lim[kind] < worst:
                worst_station, worst_kind, worst = st, kind[:-4], lim[kind]
    return {"parts_per_s": speed_mps / pitch_m, "per_station": limits,
            "holds_up_to_mps": worst, "limited_by": worst_station, "limit": worst_kind,
            "holds": speed_mps <= worst}
