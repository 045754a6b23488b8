"""A tracking station on the continuous line: which parts its robot starts, which it misses.

Inputs (cell.tracking_io): `<tf>.encoder`, `<tf>.sync_latches`, `<tf>.sync_count` (every part
the sync sensor latched, in belt order). Outputs: `<st>.track_state`, `<st>.track_part`,
`<st>.in_sync`, `<st>.process_on`, `<st>.window_alarm`.
States: idle (robot home, waiting for a part to reach the window start), tracking (the servo's
sync, work and return phases), alarm (a part crossed the end-of-work-area limit with the robot
on it, or the path left the reach: the robot stopped and holds; latched for the run).
Each scan, for the parts not yet dealt with, in belt order (u = position relative to the
station, from the latched count and the encoder; controllers.tracking_window):
  - u > max start distance and not started: missed, `passed_unserved` (`station_alarm` in alarm);
  - idle, u >= start distance: started if it fits (u + v T_engaged <= end limit), else missed,
    `cannot_finish`;
  - tracking and the tracked part at u > end limit while the robot is on it: alarm, the part
    missed, `window_end`.
A part whose work ends (the servo leaves it at the depart point) is done.
"""

from __future__ import annotations

from collections import Counter, deque
from typing import Any

from cell.tracking_io import tracking_station_signals
from controllers.belt_estimate import BeltEstimate
from controllers.tracking_servo import TrackingServo
from controllers.tracking_window import (MISSED_ALARM, MISSED_NO_FIT, MISSED_PASSED,
                                         MISSED_UNREACHABLE, MISSED_WINDOW_END, TrackingWindow)

ST_IDLE, ST_TRACKING, ST_ALARM = "idle", "tracking", "alarm"
DONE = "done"


class TrackingStation:
    """Station `name` at `x_m` along transfer `tf`, its robot's `servo`, its `window`.

    `u_latch_m` is where a part's origin is, along the transfer, when it trips the sync sensor
    (the sensor's position less half a part length, plus the mean latch delay of half a scan)."""

    def __init__(self, name: str, tf: str, x_m: float, window: TrackingWindow,
                 servo: TrackingServo, estimate: BeltEstimate, u_latch_m: float,
                 owns_estimate: bool = True) -> None:
        self.name, self.tf, self.x_m, self.window = name, tf, float(x_m), window
        self.servo, self.estimate = servo, estimate
        self.u_latch_m = float(u_latch_m)
        self.owns_estimate = owns_estimate   # one station feeds the shared estimate per scan
        self.state = ST_IDLE
        self.pending: deque[tuple[int, int]] = deque()   # (latch index, latched count)
        self.latched = 0
        self.outcomes: dict[int, str] = {}               # latch index -> done | missed cause
        self.missed: Counter[str] = Counter()
        self.done = 0
        self.alarm_reason = ""
        self.busy_s = 0.0
        self._t: float | None = None
        self._tracked: tuple[int, int] | None = None
        self._sigs = (f"{name}.track_state", f"{name}.track_part", f"{name}.in_sync",
                      f"{name}.process_on", f"{name}.window_alarm")
        self._in = (f"{tf}.encoder", f"{tf}.sync_latches", f"{tf}.sync_count")

    def signal_declarations(self) -> list[tuple[str, str, object, str]]:
        return [tuple(s) for s in tracking_station_signals(self.name)]

    def declare(self, image: Any) -> None:
        for name, kind, initial, doc in self.signal_declarations():
            image.declare(name, kind, initial, doc)

    def signals(self) -> tuple[str, ...]:
        return tuple(s[0] for s in self.signal_declarations()) + self._in

    def part_u_m(self, count: int, t: float) -> float:
        """Position (relative to the station) of the part latched at `count`, at time `t`."""
        return self.u_latch_m + self.estimate.travel_since_m(count, t) - self.x_m

    def _miss(self, part: int, cause: str) -> None:
        self.outcomes[part] = cause
        self.missed[cause] += 1

    def scan(self, t: float, image: Any) -> None:
        """One PLC scan (module docstring)."""
        s_enc, s_n, s_count = self._in
        if self.owns_estimate:
            self.estimate.observe(t, int(image[s_enc]))
        n = int(image[s_n])
        if n > self.latched:   # one latch per scan at most: parts are a pitch apart
            self.pending.append((n - 1, int(image[s_count])))
            self.latched = n
        if self._t is not None and self.state == ST_TRACKING:
            self.busy_s += t - self._t
        self._t = t
        servo, w, v = self.servo, self.window, self.estimate.speed_mps
        if self.state == ST_TRACKING:
            part, count = self._tracked  # type: ignore[misc]
            if servo.fault:
                self._alarm(part, MISSED_UNREACHABLE, servo.fault_reason)
            elif servo.engaged and self.part_u_m(count, t) > w.end_m:
                servo.stop(f"{self.name}: part {part} crossed the end-of-work-area limit "
                           f"({w.end_m:g} m) with the robot on it")
                self._alarm(part, MISSED_WINDOW_END, servo.fault_reason)
            elif part not in self.outcomes and servo.phase in ("return", "idle"):
                self.outcomes[part] = DONE
                self.done += 1
            if self.state == ST_TRACKING and servo.phase == "idle":
                self.state, self._tracked = ST_IDLE, None
        while self.pending:
            part, count = self.pending[0]
            u = self.part_u_m(count, t)
            if u > w.max_start_m:
                self.pending.popleft()
                self._miss(part, MISSED_ALARM if self.state == ST_ALARM else MISSED_PASSED)
                continue
            if self.state != ST_IDLE or u < w.start_m:
                break
            self.pending.popleft()
            if not w.fits(u, v, servo.engaged_s(u + self.x_m, v)):
                self._miss(part, MISSED_NO_FIT)
                continue
            servo.engage(t, part, self.u_latch_m, count)
            self.state, self._tracked = ST_TRACKING, (part, count)
            break
        tracked = self._tracked[0] if self._tracked else -1
        image[self._sigs[0]] = self.state
        image[self._sigs[1]] = tracked
        image[self._sigs[2]] = servo.phase == "work"
        image[self._sigs[3]] = servo.process_on(t)
        image[self._sigs[4]] = self.state == ST_ALARM

    def _alarm(self, part: int, cause: str, reason: str) -> None:
        self._miss(part, cause)
        self.state, self.alarm_reason = ST_ALARM, reason

    def report(self) -> dict[str, Any]:
        """Parts done and missed (by cause), and the alarm if one stopped the station."""
        return {"parts_done": self.done, "parts_missed": sum(self.missed.values()),
                "missed_by_cause": dict(sorted(self.missed.items())),
                "alarm": self.alarm_reason}
