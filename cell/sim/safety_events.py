"""The scenario's safety events: what people do to the safety devices, applied when due.

`operator_walk` starts the operator's walk (cell.sim.operator_drive); `estop_press` and
`estop_release` work the e-stop button, `reset` presses the reset button (cell.sim.blocks.buttons);
`gate_open` (for `duration_s`, when given) and `gate_close` move the fence gate
(cell.sim.blocks.gate). Each is applied at the first scan at or after its time, before the safety
devices are read, in file order at equal times, and logged as `event.<kind>`.
"""

from __future__ import annotations

from dataclasses import dataclass

from cell.errors import ScenarioError
from cell.scenario import Scenario
from cell.scenario.events import EventSpec
from cell.sim.blocks.buttons import EStopIO, ResetButtonIO
from cell.sim.blocks.gate import GateIO
from cell.sim.operator_drive import OperatorDrive
from cell.sim.safety_record import SafetyRecord

HANDLED_KINDS: tuple[str, ...] = ("operator_walk", "estop_press", "estop_release", "reset",
                                  "gate_open", "gate_close")
# Events are due at the first scan within this of their time (the scan clock's round-off), s.
DUE_TOL_S = 1e-9


@dataclass(frozen=True)
class _Action:
    t_s: float
    kind: str
    event: EventSpec


def safety_events(scenario: Scenario) -> list[EventSpec]:
    """The scenario's safety events; ScenarioError if there are any without `[safety]` enabled."""
    events = [e for e in scenario.events if e.kind in HANDLED_KINDS]
    if events and not scenario.safety.enabled:
        kinds = ", ".join(sorted({e.kind for e in events}))
        raise ScenarioError(f"{scenario.source or scenario.name}: events {kinds}: expected "
                            "[safety] enabled = true (no safety devices in the cell)")
    for e in events:
        if e.kind == "operator_walk" and not e.waypoints:
            raise ScenarioError(f"{scenario.source or scenario.name}: operator_walk at t_s = "
                                f"{e.t_s}: expected waypoints [[x, y, dwell_s], ...]")
    return events


class SafetyEvents:
    """The scenario's safety events on the operator, the buttons and the gate; see the docstring."""

    def __init__(self, scenario: Scenario, operator: OperatorDrive, estop: EStopIO,
                 reset: ResetButtonIO, gate: GateIO, record: SafetyRecord) -> None:
        self.operator, self.estop, self.reset, self.gate = operator, estop, reset, gate
        self.record = record
        actions = []
        for e in safety_events(scenario):
            actions.append(_Action(e.t_s, e.kind, e))
            if e.kind == "gate_open" and e.duration_s > 0.0:
                actions.append(_Action(e.t_s + e.duration_s, "gate_close", e))
        self.actions = sorted(actions, key=lambda a: a.t_s)   # stable: file order at equal times
        self._next = 0

    def apply_due(self, t: float) -> None:
        """Apply every event due at scan time `t` (s) not applied yet."""
        while self._next < len(self.actions) and self.actions[self._next].t_s <= t + DUE_TOL_S:
            self._apply(t, self.actions[self._next])
            self._next += 1

    def _apply(self, t: float, a: _Action) -> None:
        if a.kind == "operator_walk":
            end_s = self.operator.walk(t, a.event.waypoints)
            detail = f"operator walks {len(a.event.waypoints)} waypoints until t = {end_s:.2f} s"
        elif a.kind == "estop_press":
            self.estop.press()
            detail = "emergency stop pressed"
        elif a.kind == "estop_release":
            self.estop.release()
            detail = "emergency stop released"
        elif a.kind == "reset":
            self.reset.press(t)
            detail = "reset pressed"
        elif a.kind == "gate_open":
            self.gate.set_open(True)
            detail = "gate opened"
        else:
            self.gate.set_open(False)
            detail = "gate closed"
        self.record.note(t, "INFO", f"event.{a.kind}", detail)
