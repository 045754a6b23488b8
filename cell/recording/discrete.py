"""Change-driven series of a recording: signals, controller states, events and cycles.

These arrive at the rate things happen (a few per scan at most), so they are kept as Python
lists and sent as one chunk per entity when the recording is saved. Every change becomes one row:
a signal series has exactly as many rows as the changes handed to `signals`.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field

import numpy as np
import rerun as rr

from cell.errors import RecordingError
from cell.recording import paths

# Rerun's TextLogLevel names (rerun.components.TextLogLevel) and the aliases we accept for them.
LEVELS = ("TRACE", "DEBUG", "INFO", "WARN", "ERROR", "CRITICAL")
LEVEL_ALIASES = {"WARNING": "WARN", "FATAL": "CRITICAL", "ALARM": "ERROR", "FAULT": "ERROR"}

SignalValue = bool | int | float | str
# send(entity, times, items): items are archetypes when times is None (one static row), else
# component columns with one row per time.
Send = Callable[[str, Sequence[float] | None, list], None]


def normalise_level(level: str) -> str:
    """An event level in Rerun's names; aliases WARNING, FATAL, ALARM, FAULT are mapped."""
    name = str(level).strip().upper()
    name = LEVEL_ALIASES.get(name, name)
    if name not in LEVELS:
        valid = ", ".join(LEVELS + tuple(LEVEL_ALIASES))
        raise RecordingError(f"unknown event level {level!r}; expected one of {valid}")
    return name


@dataclass
class _Series:
    """Times and values of one change-driven series."""

    t: list[float] = field(default_factory=list)
    values: list = field(default_factory=list)


def step_style(name: str) -> rr.SeriesLines:
    """A named line drawn as a step (the value holds until the next change)."""
    return rr.SeriesLines(names=[name], interpolation_mode=rr.components.InterpolationMode.StepAfter)


class DiscreteLog:
    """Collects signal changes, state changes, events and cycle markers until `send`."""

    def __init__(self) -> None:
        self._signals: dict[str, _Series] = {}
        self._states: dict[str, _Series] = {}
        self._state_index: dict[str, dict[str, int]] = {}
        self._events = _Series()
        self._event_levels: list[str] = []
        self._cycles = _Series()
        self._cycle_parts: list[int] = []

    @property
    def devices(self) -> list[str]:
        """Device prefixes of every signal seen so far, sorted."""
        return sorted({paths.split_signal(name)[0] for name in self._signals})

    def signals(self, changes: Iterable[tuple[float, str, SignalValue]]) -> None:
        """Append signal changes (t, name, new value); each is one row of its series."""
        for t, name, value in changes:
            series = self._signals.get(name)
            if series is None:
                series = self._signals[name] = _Series()
            series.t.append(float(t))
            series.values.append(value)

    def declare_states(self, controller: str, states: Sequence[str]) -> None:
        """Fix the scalar index of each state of `controller` to its position in `states`."""
        index = self._state_index.setdefault(controller, {})
        for state in states:
            index.setdefault(str(state), len(index))

    def state(self, t: float, controller: str, state: str) -> None:
        """Record a state change of `controller`; a repeat of the current state is not a change."""
        series = self._states.get(controller)
        if series is None:
            series = self._states[controller] = _Series()
        if series.values and series.values[-1] == state:
            return
        index = self._state_index.setdefault(controller, {})
        index.setdefault(str(state), len(index))
        series.t.append(float(t))
        series.values.append(str(state))

    def event(self, t: float, level: str, kind: str, detail: str) -> None:
        """Record an event as `kind: detail` at a Rerun text log level."""
        self._event_levels.append(normalise_level(level))
        self._events.t.append(float(t))
        self._events.values.append(f"{kind}: {detail}" if detail else str(kind))

    def cycle_complete(self, t: float, part_id: int, cycle_time_s: float) -> None:
        """Record a completed cycle: part id and its cycle time (s)."""
        self._cycles.t.append(float(t))
        self._cycles.values.append(float(cycle_time_s))
        self._cycle_parts.append(int(part_id))

    def send(self, send: Send) -> None:
        """Send every series through `send(entity, times or None for static, columns)`."""
        for name in sorted(self._signals):
            self._send_signal(send, name, self._signals[name])
        for controller in sorted(self._states):
            series = self._states[controller]
            entity = paths.state_entity(controller)
            index = self._state_index[controller]
            send(entity, None, [step_style(controller)])
            send(entity, series.t, [*rr.TextLog.columns(text=series.values),
                                    *rr.Scalars.columns(scalars=[index[s] for s in series.values])])
        if self._events.t:
            send(paths.EVENTS, self._events.t,
                 list(rr.TextLog.columns(text=self._events.values, level=self._event_levels)))
        if self._cycles.t:
            send(paths.CYCLES, None, [rr.SeriesPoints(names=["cycle time (s)"])])
            text = [f"part {p} complete: cycle {c:.3f} s"
                    for p, c in zip(self._cycle_parts, self._cycles.values)]
            send(paths.CYCLES, self._cycles.t,
                 [*rr.Scalars.columns(scalars=self._cycles.values),
                  *rr.TextLog.columns(text=text, level=["INFO"] * len(text)),
                  *rr.AnyValues.columns(part_id=np.array(self._cycle_parts, dtype=np.int64))])

    @staticmethod
    def _send_signal(send: Send, name: str, series: _Series) -> None:
        """Numeric values (bool as 0/1) as a step Scalars series, strings as a TextLog."""
        entity = paths.signal_entity(name)
        is_text = [isinstance(v, str) for v in series.values]
        t = np.asarray(series.t)
        mask = np.asarray(is_text, dtype=bool)
        if not mask.all():
            numeric = [float(v) for v, s in zip(series.values, is_text) if not s]
            send(entity, None, [step_style(name)])
            send(entity, t[~mask], list(rr.Scalars.columns(scalars=numeric)))
        if mask.any():
            text = [v for v, s in zip(series.values, is_text) if s]
            send(entity, t[mask], list(rr.TextLog.columns(text=text)))
