"""Scenario `[[events]]`: things that happen to the cell at a time (operator, e-stop, faults).

Each event has a time, a kind, and the fields its kind uses; the loader checks the kind against
`EVENT_KINDS` and the fields against `EventSpec`. Handlers live plant-side (cell.sim.safety_events for
safety events, cell.sim.faults for faults) and register the kinds they serve in `EVENT_KINDS`.
"""

from __future__ import annotations

from dataclasses import dataclass

from cell.scenario.schema_fields import spec

# kind -> what it does. Every kind here has a handler (a test checks it).
EVENT_KINDS: dict[str, str] = {
    "operator_walk": "the operator walks the waypoints [[x, y, dwell_s], ...] from t_s",
    "estop_press": "the emergency stop button is pressed",
    "estop_release": "the emergency stop button is released (a reset is still needed)",
    "reset": "the operator presses reset",
    "gate_open": "the operator opens the gate (and leaves it open for duration_s, 0: until gate_close)",
    "gate_close": "the gate is closed",
    "machine_fault": "machine `target` faults for duration_s",
    "sensor_force": "signal `target` is forced to `value` for duration_s (a stuck sensor)",
    "part_misfeed": "the infeed releases no part (or a part askew) at t_s",
    "air_loss": "gripper `target` (e.g. r1.gA) loses air / vacuum for duration_s",
    "conveyor_jam": "conveyor `target` jams (the belt stops moving parts) for duration_s",
}


@dataclass(frozen=True)
class EventSpec:
    """One scenario event."""
    t_s: float = spec(0.0, lo=0.0, hi=1e7, doc="when it happens (simulated seconds)")
    kind: str = spec("", choices=tuple(EVENT_KINDS), doc="what happens: one of EVENT_KINDS")
    target: str = spec("", doc="device or signal it acts on, e.g. 'mc1' or 'cv1.part_present'")
    value: bool = spec(True, doc="for a forced signal: the value it is forced to")
    duration_s: float = spec(0.0, lo=0.0, hi=1e7, doc="how long it lasts (0: until cleared)")
    waypoints: tuple[tuple[float, ...], ...] = spec((), doc="operator_walk: [[x, y, dwell_s], ...]")
