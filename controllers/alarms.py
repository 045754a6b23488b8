"""The cell's alarm list: named alarms raised and cleared by the controllers, with their history.

Each alarm is an INT signal `alarm.<name>` (True while active), declared at build time so that
a dashboard or the recorder sees every alarm the cell can raise. `alarm.active` holds the names of
the active alarms, comma separated; `alarm.count` counts every raise. The history (name, time on,
time off, detail) is what the report's `faults` section lists.

>>> from cell.signals import SignalImage
>>> img = SignalImage(); alarms = Alarms({"machine_fault": "machine mc1 in fault"})
>>> alarms.declare(img)
>>> alarms.raise_(img, 1.0, "machine_fault", "lamp red")
True
>>> img["alarm.machine_fault"], img["alarm.active"]
(True, 'machine_fault')
>>> alarms.clear(img, 4.5, "machine_fault")
True
>>> alarms.records[0].duration_s(10.0)
3.5
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from cell.errors import ScenarioError
from cell.signals import SignalImage

PREFIX = "alarm"


@dataclass
class AlarmRecord:
    """One occurrence of an alarm: raised at `t_on`, cleared at `t_off` (None while active)."""

    name: str
    t_on: float
    detail: str = ""
    t_off: float | None = None
    prefix: str = PREFIX

    def duration_s(self, t_end: float) -> float:
        """Seconds active, up to `t_end` while still active."""
        return (self.t_off if self.t_off is not None else t_end) - self.t_on

    def as_dict(self, t_end: float) -> dict[str, object]:
        """JSON-ready record."""
        return {"name": self.name, "signal": f"{self.prefix}.{self.name}", "t_on": self.t_on,
                "t_off": self.t_off, "duration_s": self.duration_s(t_end), "detail": self.detail}


class Alarms:
    """Declared alarm names (name -> what it means) and the record of raises and clears.

    The signals are `<prefix>.<name>`: `alarm.robot_fault`, or with one panel per robot in a cell
    of several, `alarm.r2.robot_fault` (prefix `alarm.r2`).
    """

    def __init__(self, names: Mapping[str, str], prefix: str = PREFIX) -> None:
        self.docs = dict(names)
        self.prefix = prefix
        self.records: list[AlarmRecord] = []
        self._open: dict[str, AlarmRecord] = {}
        self.count_signal = f"{prefix}.count"
        self.active_signal = f"{prefix}.active"

    def signal(self, name: str) -> str:
        """The INT signal of alarm `name`."""
        return f"{self.prefix}.{name}"

    def declare(self, image: SignalImage) -> None:
        """Declare `alarm.<name>` for every alarm, `alarm.active` and `alarm.count`."""
        for name, doc in self.docs.items():
            image.declare(self.signal(name), "INT", False, doc)
        image.declare(self.active_signal, "INT", "", "active alarms, comma separated")
        image.declare(self.count_signal, "INT", 0, "alarms raised so far")

    def signals(self) -> tuple[str, ...]:
        """Every alarm signal."""
        return (*(self.signal(n) for n in self.docs), self.active_signal, self.count_signal)

    def active(self, name: str | None = None) -> bool:
        """Whether alarm `name` (or any alarm, when None) is active."""
        return bool(self._open) if name is None else name in self._open

    def active_names(self) -> tuple[str, ...]:
        """Names of the active alarms, in the order raised."""
        return tuple(self._open)

    def raise_(self, image: SignalImage, t: float, name: str, detail: str = "") -> bool:
        """Raise `name` at `t` (s); False if it is already active (the first raise stands)."""
        if name not in self.docs:
            raise ScenarioError(f"unknown alarm {name!r}; alarms: {', '.join(sorted(self.docs))}")
        if name in self._open:
            return False
        rec = AlarmRecord(name, float(t), detail, prefix=self.prefix)
        self._open[name] = rec
        self.records.append(rec)
        image[self.signal(name)] = True
        image[self.count_signal] = len(self.records)
        image[self.active_signal] = ",".join(self._open)
        return True

    def clear(self, image: SignalImage, t: float, name: str) -> bool:
        """Clear `name` at `t` (s); False if it was not active."""
        rec = self._open.pop(name, None)
        if rec is None:
            return False
        rec.t_off = float(t)
        image[self.signal(name)] = False
        image[self.active_signal] = ",".join(self._open)
        return True

    def set(self, image: SignalImage, t: float, name: str, on: bool, detail: str = "") -> None:
        """Raise or clear `name` to follow the condition `on`."""
        if on:
            self.raise_(image, t, name, detail)
        else:
            self.clear(image, t, name)
