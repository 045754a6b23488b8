"""A tracking station on the continuous line: which parts its robot starts, which it misses.

Inputs  <tf>.encoder, <tf>.sync_latches, <tf>.sync_count (every part the sync sensor latched,
        in belt order; cell.tracking_io).
Outputs <st>.track_state (the table's state), <st>.track_part (latch index of the part tracked,
        -1: none), <st>.in_sync (robot working on the part), <st>.process_on, <st>.window_alarm.
States  waiting_part (starved) -> tracking (busy: the servo syncs onto the part and works) ->
        returning (busy: back home) -> waiting_part; alarm (final): a part crossed the
        end-of-work-area limit with the robot on it, or the tracked path left the reach; the
        robot stopped and holds.
Positions u are a part's origin relative to the station along the belt, from its latched count
and the encoder (controllers.tracking_window). Each scan, before the table, every part not yet
started whose u is past the maximum start distance is missed: `passed_unserved`
(`station_alarm` while the station stands in alarm). The table then starts the first part that
has reached the start distance if it fits (u + v T_engaged <= end limit), else misses it,
`cannot_finish`; a tracked part past the end limit while the robot is on it is missed,
`window_end`. A part whose work ends (the servo leaves it at the depart point) is done.
"""

from __future__ import annotations

from collections import Counter, deque
from dataclasses import dataclass
from typing import Any

from cell.tracking_io import tracking_station_signals
from controllers.belt_estimate import BeltEstimate
from controllers.statemachine import Action, Condition, RunsTable, StateMachine
from controllers.table import State, Table, Transition
from controllers.tracking_servo import IDLE, RETURN, TrackingServo
from controllers.tracking_window import (MISSED_ALARM, MISSED_NO_FIT, MISSED_PASSED,
                                         MISSED_UNREACHABLE, MISSED_WINDOW_END, TrackingWindow)

WAITING, TRACKING, RETURNING, ALARM = "waiting_part", "tracking", "returning", "alarm"
DONE = "done"

TRACKING_TABLE = Table(
    name="tracking_station",
    initial=WAITING,
    states=(
        State(WAITING, "starved", "robot home, no part at the window's start distance yet"),
        State(TRACKING, "busy", "robot syncing onto the part and working on it"),
        State(RETURNING, "busy", "robot left the part, back to home"),
        State(ALARM, "blocked", "end-of-work-area limit crossed (or path out of reach): the "
              "robot stopped", final=True),
    ),
    transitions=(
        Transition(WAITING, TRACKING, "part_at_window_start", ("part_fits",), ("start_tracking",)),
        Transition(WAITING, WAITING, "part_at_window_start", ("part_cannot_fit",),
                   ("miss_cannot_finish",)),
        Transition(TRACKING, ALARM, "window_end_crossed", (), ("stop_robot",)),
        Transition(TRACKING, ALARM, "robot_fault", (), ("miss_unreachable",)),
        Transition(TRACKING, RETURNING, "work_done", (), ("count_done",)),
        Transition(RETURNING, WAITING, "robot_home", (), ()),
    ),
)


@dataclass(frozen=True)
class TrackingStationConfig:
    """A tracking station's name, transfer, position along it (m) and window; it shares no
    zone (`zones` empty): its robot works only inside its own window."""
    name: str
    transfer: str
    x_m: float
    window: TrackingWindow
    zones: tuple[str, ...] = ()


class TrackingStation(RunsTable):
    """Station `name` at `x_m` along transfer `tf`, its robot's `servo`, its `window`.

    `u_latch_m` is where a part's origin is, along the transfer, when it trips the sync sensor
    (the sensor's position less half a part length, plus the mean latch delay of half a scan);
    `owns_estimate`: this station feeds the shared belt estimate each scan (one station does)."""

    def __init__(self, name: str, tf: str, x_m: float, window: TrackingWindow,
                 servo: TrackingServo, estimate: BeltEstimate, u_latch_m: float,
                 owns_estimate: bool = True) -> None:
        self.name, self.tf, self.x_m, self.window = name, tf, float(x_m), window
        self.config = TrackingStationConfig(name, tf, float(x_m), window)
        self.servo, self.estimate = servo, estimate
        self.u_latch_m = float(u_latch_m)
        self.owns_estimate = owns_estimate
        self.pending: deque[tuple[int, int]] = deque()   # (latch index, latched count)
        self.latched = 0
        self.outcomes: dict[int, str] = {}               # latch index -> done | missed cause
        self.missed_log: list[tuple[int, str]] = []      # (latch index, cause), in order
        self.missed: Counter[str] = Counter()
        self.done = 0
        self.alarm_reason = ""
        self.tracked: tuple[int, int] | None = None
        self._t = 0.0
        self._sigs = (f"{name}.track_state", f"{name}.track_part", f"{name}.in_sync",
                      f"{name}.process_on", f"{name}.window_alarm")
        self._in = (f"{tf}.encoder", f"{tf}.sync_latches", f"{tf}.sync_count")
        conds = {
            "part_at_window_start": Condition(
                "part_at_window_start", lambda img: self._head_u() >= window.start_m,
                f"the next part at the window's start distance ({window.start_m:g} m)",
                category="starved", interlock=False),
            "part_fits": Condition("part_fits", lambda img: self._head_fits(),
                                   f"u + v T_engaged <= window end ({window.end_m:g} m)",
                                   interlock=False),
            "part_cannot_fit": Condition("part_cannot_fit", lambda img: not self._head_fits(),
                                         "the part would cross the window end", interlock=False),
            "window_end_crossed": Condition(
                "window_end_crossed", lambda img: self.servo.engaged and self._tracked_u() >
                window.end_m, f"tracked part past the window end ({window.end_m:g} m)",
                interlock=False),
            "robot_fault": Condition("robot_fault", lambda img: self.servo.fault,
                                     "tracked path out of reach", interlock=False),
            "work_done": Condition("work_done",
                                   lambda img: self.servo.phase in (RETURN, IDLE),
                                   "robot left the part at the depart point", interlock=False),
            "robot_home": Condition("robot_home", lambda img: self.servo.phase == IDLE,
                                    "robot back home"),
        }
        acts = {
            "start_tracking": Action("start_tracking", self._start, (), "servo engages the part"),
            "miss_cannot_finish": Action("miss_cannot_finish",
                                         lambda img: self._miss(self.pending.popleft()[0],
                                                                MISSED_NO_FIT), (),
                                         "part missed: cannot_finish"),
            "stop_robot": Action("stop_robot", self._stop, (),
                                 "robot stops and holds, part missed: window_end"),
            "miss_unreachable": Action("miss_unreachable", self._unreachable, (),
                                       "part missed: unreachable"),
            "count_done": Action("count_done", self._count_done, (), "part done"),
        }
        self.sm = StateMachine(TRACKING_TABLE, conds, acts, self._sigs[0])
        self.timeline_role = "station"

    # ------------------------------------------------------------------ signals
    def signal_declarations(self) -> list[tuple[str, str, object, str]]:
        return [tuple(s) for s in tracking_station_signals(self.name)]

    def declare(self, image: Any) -> None:
        for name, kind, initial, doc in self.signal_declarations():
            image.declare(name, kind, initial, doc)

    def signals(self) -> tuple[str, ...]:
        return tuple(s[0] for s in self.signal_declarations()) + self._in

    # ------------------------------------------------------------------ positions
    def part_u_m(self, count: int, t: float) -> float:
        """Position (relative to the station) of the part latched at `count`, at time `t`."""
        return self.u_latch_m + self.estimate.travel_since_m(count, t) - self.x_m

    def _head_u(self) -> float:
        return self.part_u_m(self.pending[0][1], self._t) if self.pending else -float("inf")

    def _head_fits(self) -> bool:
        if not self.pending:
            return False
        u, v = self._head_u(), self.estimate.speed_mps
        return self.window.fits(u, v, self.servo.engaged_s(u + self.x_m, v))

    def _tracked_u(self) -> float:
        return self.part_u_m(self.tracked[1], self._t) if self.tracked else -float("inf")

    # ------------------------------------------------------------------ actions
    def _miss(self, part: int, cause: str) -> None:
        self.outcomes[part] = cause
        self.missed[cause] += 1
        self.missed_log.append((part, cause))

    def _start(self, image: Any) -> None:
        part, count = self.pending.popleft()
        self.servo.engage(self._t, part, self.u_latch_m, count)
        self.tracked = (part, count)

    def _stop(self, image: Any) -> None:
        part = self.tracked[0] if self.tracked else -1
        self.servo.stop(f"{self.name}: part {part} crossed the end-of-work-area limit "
                        f"({self.window.end_m:g} m) with the robot on it")
        self._alarm(part, MISSED_WINDOW_END)

    def _unreachable(self, image: Any) -> None:
        self._alarm(self.tracked[0] if self.tracked else -1, MISSED_UNREACHABLE)

    def _alarm(self, part: int, cause: str) -> None:
        self._miss(part, cause)
        self.alarm_reason = self.servo.fault_reason
        self.tracked = None

    def _count_done(self, image: Any) -> None:
        if self.tracked is not None:
            self.outcomes[self.tracked[0]] = DONE
            self.done += 1
        self.tracked = None

    # ------------------------------------------------------------------ scan
    def scan(self, t: float, image: Any) -> None:
        """One PLC scan (module docstring)."""
        self._t = t
        s_enc, s_n, s_count = self._in
        if self.owns_estimate:
            self.estimate.observe(t, int(image[s_enc]))
        n = int(image[s_n])
        if n > self.latched:   # one latch per scan at most: parts are a pitch apart
            self.pending.append((n - 1, int(image[s_count])))
            self.latched = n
        alarm = self.sm.state == ALARM
        while self.pending and self._head_u() > self.window.max_start_m:
            self._miss(self.pending.popleft()[0], MISSED_ALARM if alarm else MISSED_PASSED)
        self.sm.scan(image)
        servo = self.servo
        image[self._sigs[1]] = self.tracked[0] if self.tracked else -1
        image[self._sigs[2]] = servo.phase == "work"
        image[self._sigs[3]] = servo.process_on(t)
        image[self._sigs[4]] = self.sm.state == ALARM

    def describe(self) -> str:
        """The station's state table as text, under its name and window."""
        w = self.window
        return (f"station {self.name} (window {w.start_m:+g} / {w.max_start_m:+g} / "
                f"{w.end_m:+g} m)\n" + self.sm.describe())

    @property
    def state(self) -> str:
        return self.sm.state

    def report(self) -> dict[str, Any]:
        """Parts done and missed (by cause), and the alarm if one stopped the station."""
        return {"parts_done": self.done, "parts_missed": sum(self.missed.values()),
                "missed_by_cause": dict(sorted(self.missed.items())),
                "alarm": self.alarm_reason}
