"""The safety section's records: the safety log, the time lost per state, and the section's figures.

Not a device. Per scan, after the inputs are read, `account(state)` adds the scan's loss (a stop
loses the whole scan; reduced speed the part of the scan the robot's path did not run: 1 - its
time-scaling rate); after the outputs are applied, `log_state(t, image)` logs each change of
`safety.state` with its cause. `note` logs the scenario's safety events too. `loss_figures` makes
the section's loss figures, `disabled_safety_section` the whole section of a cell without safety
devices (the same keys).
"""

from __future__ import annotations

from typing import Any, Callable

from cell.signals import SignalImage

STOP_STATES = ("protective_stop", "emergency_stop")
REDUCED_STATE = "reduced_speed"
NORMAL_STATE = "normal"
SECONDS_PER_HOUR = 3600.0

Log = Callable[[float, str, str, str], None]


class SafetyRecord:
    """The safety log and time lost, for the robot controller `robot` (its `moving` and `scaler`)."""

    def __init__(self, robot: Any, scan_s: float, log: Log) -> None:
        self.robot, self.scan_s, self.log = robot, scan_s, log
        self._state = NORMAL_STATE
        self.lost_s = {REDUCED_STATE: 0.0, "protective_stop": 0.0, "emergency_stop": 0.0}
        self.log_events: list[dict[str, Any]] = []

    def note(self, t: float, level: str, kind: str, detail: str) -> None:
        """Log one entry in the safety log and the cell's event log."""
        self.log_events.append({"t": round(float(t), 6), "kind": kind, "detail": detail})
        self.log(t, level, kind, detail)

    def account(self, state: str) -> None:
        """Per scan: a stop loses the scan; reduced speed loses the path time not run."""
        if state in STOP_STATES:
            self.lost_s[state] += self.scan_s
        elif state == REDUCED_STATE and getattr(self.robot, "moving", False):
            rate = float(self.robot.scaler.rate)
            self.lost_s[REDUCED_STATE] += max(0.0, 1.0 - rate) * self.scan_s

    def log_state(self, t: float, image: SignalImage) -> None:
        """Log a change of `safety.state` since the last scan, with its cause."""
        state = str(image["safety.state"])
        if state != self._state:
            cause = str(image["safety.cause"]) or ("reset" if self._state in STOP_STATES
                                                   else "warning zone clear")
            level = "WARN" if state in STOP_STATES else "INFO"
            self.note(t, level, f"safety.{state}", f"{self._state} -> {state} ({cause})")
            self._state = state

    def figures(self, power_cuts: int, sim_time_s: float, parts_completed: int) -> dict[str, Any]:
        """The loss figures of the `safety` section (`loss_figures`) from this record."""
        return loss_figures(self.lost_s, self.log_events, power_cuts, sim_time_s, parts_completed)


def loss_figures(lost_s: dict[str, float], log_events: list[dict[str, Any]], power_cuts: int,
                 sim_time_s: float, parts_completed: int) -> dict[str, Any]:
    """Time lost by state, throughput with and without it, the safety log and its counts."""
    lost = {k: round(v, 3) for k, v in lost_s.items()}
    total = sum(lost_s.values())
    hours = sim_time_s / SECONDS_PER_HOUR
    with_losses = parts_completed / hours if hours > 0 else 0.0
    productive_h = max(sim_time_s - total, 1e-9) / SECONDS_PER_HOUR
    counts: dict[str, int] = {}
    for e in log_events:
        counts[e["kind"]] = counts.get(e["kind"], 0) + 1
    return {
        "time_lost_s": lost,
        "time_lost_total_s": round(total, 3),
        "throughput_parts_per_h": round(with_losses, 3),
        "throughput_without_losses_parts_per_h": round(parts_completed / productive_h, 3)
        if hours > 0 else 0.0,
        "counts": counts,
        "log": list(log_events),
        "power_cuts": power_cuts,
    }


def disabled_safety_section(sim_time_s: float, parts_completed: int) -> dict[str, Any]:
    """The `safety` section of a cell without safety devices: the keys of an enabled one, the
    whole run in the normal state, nothing lost, no ISO 13855 check (its figures None)."""
    lost = {REDUCED_STATE: 0.0, **{state: 0.0 for state in STOP_STATES}}
    return {"enabled": False,
            "time_in_state_s": {NORMAL_STATE: sim_time_s, **lost}, "time_lost_s": lost,
            "time_by_cause_s": {}, "stops": 0, "events": [],
            **loss_figures(lost, [], 0, sim_time_s, parts_completed),
            "iso13855": {"required_mm": None, "distance_mm": None, "stopping_time_s": None,
                         "ok": None, "message": "no light curtain: [safety] is not enabled"}}
