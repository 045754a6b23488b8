"""Plant-side fault injection from the scenario's `[[events]]`, and the report's `faults` section.

A PlantIO block (cell.sim.loop): `read(t, img)` runs right after the plant sampled its inputs,
`write(t, img)` right after it applied its outputs. Kinds served (`FAULT_KINDS`):
- `machine_fault` (target: a machine's name, default the first machine's): the machine's fault
  input `<target>.fault` is on for `duration_s` (the NC's alarm contact; the machine controller
  stops, lamp red);
- `sensor_force` (target: a signal): the input is overwritten with `value` after the plant
  sampled it, for `duration_s` (a stuck photo-eye, a failed limit switch);
- `part_misfeed`: the first release due at or after `t_s` does not happen (no part at the infeed);
- `air_loss` (target: `<robot>.<gripper>`, e.g. r1.gA): the gripper has no grip force for
  `duration_s`; a part it holds is released and falls (cell.sim.plant: scrapped after it fell);
- `conveyor_jam` (target: conveyor name): the belt moves no part for `duration_s` although run.
`duration_s = 0` means until the end of the run. `write` logs every alarm the controllers raise or
clear (`alarm.<name>` changes) as events of the run.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from cell.errors import ScenarioError
from cell.scenario.events import EventSpec
from cell.signals import SignalImage

FAULT_KINDS: tuple[str, ...] = ("machine_fault", "sensor_force", "part_misfeed", "air_loss",
                                "conveyor_jam")
ALARM_PREFIX = "alarm."
# Summary signals, not alarms themselves: `alarm.active`, `alarm.count` (`alarm.r2.active` ...).
_ALARM_BOOK = ("active", "count")


@dataclass
class _Fault:
    """One injected fault: its event, resolved target and whether it is active."""

    event: EventSpec
    target: str
    t_on: float
    t_off: float
    active: bool = False
    done: bool = False

    def as_dict(self) -> dict[str, Any]:
        return {"t_s": self.t_on, "kind": self.event.kind, "target": self.target,
                "value": self.event.value if self.event.kind == "sensor_force" else None,
                "t_end_s": self.t_off if math.isfinite(self.t_off) else None}


class FaultInjector:
    """Applies the scenario's fault events to the plant and the input image (see module doc)."""

    def __init__(self, plant: Any, events: tuple[EventSpec, ...] | list[EventSpec],
                 image: SignalImage, source: str = "scenario") -> None:
        self.plant = plant
        self.image = image
        self.faults: list[_Fault] = []
        for i, e in enumerate(events):
            if e.kind not in FAULT_KINDS:
                continue
            t_off = e.t_s + e.duration_s if e.duration_s > 0.0 else math.inf
            self.faults.append(_Fault(e, self._target(e, f"{source}: events[{i}]"), e.t_s, t_off))
        self._saved: dict[str, Any] = {}
        self._mark = len(image.changes)
        self._jams = any(f.event.kind == "conveyor_jam" for f in self.faults)

    def _target(self, e: EventSpec, where: str) -> str:
        """The event's target, checked against the plant and the image."""
        n = self.plant.n
        if e.kind == "machine_fault":
            machines = n.all_machines
            name = e.target or machines[0]
            if name not in machines or f"{name}.fault" not in self.image:
                raise ScenarioError(f"{where}: machine_fault target {name!r}: no machine of that "
                                    f"name; machines: {', '.join(machines)}")
            return name
        if e.kind == "sensor_force":
            if e.target not in self.image:
                self.image[e.target]  # raises ScenarioError naming the close matches
            if self.image.kind(e.target) not in ("DI", "AI"):
                raise ScenarioError(f"{where}: sensor_force target {e.target!r} is a "
                                    f"{self.image.kind(e.target)}, expected an input (DI or AI)")
            if self.image.type_of(e.target) is not bool:
                raise ScenarioError(f"{where}: sensor_force target {e.target!r} is not a "
                                    "boolean input")
            return e.target
        if e.kind == "air_loss":
            grippers = list(self.plant.grippers)   # `r1.gA`, ... in robot and tool order
            name = e.target or grippers[0]
            if name not in grippers:
                raise ScenarioError(f"{where}: air_loss target {e.target!r}: expected one of "
                                    f"{', '.join(grippers)}")
            return name
        if e.kind == "conveyor_jam":
            name = e.target or n.conveyor
            if name != n.conveyor:
                raise ScenarioError(f"{where}: conveyor_jam target {name!r}: expected "
                                    f"{n.conveyor!r}")
            return name
        return e.target  # part_misfeed acts on the infeed

    # --- PlantIO ------------------------------------------------------------------------------
    def read(self, t: float, img: SignalImage) -> None:
        """Apply the faults due at `t` (s) on top of the inputs the plant just sampled."""
        if not self.faults:
            return
        machine: dict[str, bool] = {}
        air_lost: dict[str, bool] = {}
        jam = False
        for f in self.faults:
            now = f.t_on <= t < f.t_off
            kind = f.event.kind
            if kind == "part_misfeed":
                self._misfeed(t, f)
                continue
            if now != f.active:
                f.active = now
                what = "begins" if now else "ends"
                self.plant.log(t, "WARN" if now else "INFO", f"fault.{kind}",
                               f"{kind} {f.target} {what}".strip())
            if kind == "machine_fault":
                machine[f.target] = machine.get(f.target, False) or now
            elif kind == "air_loss":
                air_lost[f.target] = air_lost.get(f.target, False) or now
            elif kind == "conveyor_jam":
                jam = jam or now
            elif kind == "sensor_force" and now:
                img[f.target] = f.event.value
        for name, on in machine.items():
            img[f"{name}.fault"] = on
        for tool, lost in air_lost.items():
            self.plant.set_air(tool, not lost)
        if self._jams:
            self.plant.set_belt_jam(jam)

    def _misfeed(self, t: float, f: _Fault) -> None:
        arrivals = self.plant.arrivals
        if f.done or t < f.t_on or arrivals.next_s > t:
            return
        due = arrivals.pop()
        f.done = f.active = True
        f.t_off = t
        self.plant.log(t, "WARN", "fault.part_misfeed",
                       f"infeed misfeed: no part released (due at {due:.3f} s)")

    def write(self, t: float, img: SignalImage) -> None:
        """Log the alarms raised and cleared in this scan."""
        changes = img.changes
        if len(changes) == self._mark:
            return
        for i in range(self._mark, len(changes)):
            _, name, value = changes[i]
            if name.startswith(ALARM_PREFIX) and name.rsplit(".", 1)[-1] not in _ALARM_BOOK:
                alarm = name[len(ALARM_PREFIX):]
                if value:
                    self.plant.log(t, "ERROR", "alarm", f"{alarm} raised")
                else:
                    self.plant.log(t, "INFO", "alarm", f"{alarm} cleared")
        self._mark = len(changes)

    def report(self) -> list[dict[str, Any]]:
        """The injected faults: time, kind, target, end."""
        return [f.as_dict() for f in self.faults]
