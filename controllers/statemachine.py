"""A table-driven state machine run once per PLC scan, with time accounting per interlock.

Each scan the machine tests the transitions leaving its state in table order: a transition fires
when its trigger and every guard hold (the transition's guards, then its actions' own guards);
at most one transition fires per scan, as one step of a PLC's sequential function chart. A forbidden
event raises `SequenceError` and leaves the state unchanged.

Time accounting (seconds of simulation time, from the scan times): the interval from one scan to
the next counts for the state held and, when the machine waits, for the *blocking* condition
found at the first of the two scans: the first unmet condition of the transition that got
furthest (most leading conditions met; ties go to table order). This gives the report's
`interlock_waits_s` and, through the categories of states and conditions, the utilization (busy /
idle / blocked / starved). The interval after a transition fires has no blocking condition yet;
it counts for the new state only. Totals are kept per segment of constant (state, blocking), so
a scan that changes nothing costs no bookkeeping.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass

from cell.errors import SequenceError
from cell.signals import SignalImage
from controllers.table import CATEGORIES, Table, Transition, check, format_table

Test = Callable[[SignalImage], bool]
Do = Callable[[SignalImage], None]


@dataclass(frozen=True)
class Condition:
    """A named condition of the signal image (an input interlock when `interlock` is True).

    `category`, when given, overrides the state's utilization category while the machine waits
    at this condition (e.g. waiting at `raw_part_present` counts as `starved`).
    """

    name: str
    test: Test
    doc: str = ""
    category: str | None = None
    interlock: bool = True


@dataclass(frozen=True)
class Action:
    """A named output action with its output interlocks: it runs only when `guards` all hold."""

    name: str
    do: Do
    guards: tuple[str, ...] = ()
    doc: str = ""


class _Compiled:
    """A transition with its conditions and actions resolved to objects (built once)."""

    __slots__ = ("tr", "conds", "tests", "dos")

    def __init__(self, tr: Transition, conds: tuple[Condition, ...], dos: tuple[Do, ...]) -> None:
        self.tr = tr
        self.conds = conds
        self.tests = tuple(c.test for c in conds)
        self.dos = dos


class StateMachine:
    """Runs a `Table` against a `SignalImage` with named conditions and actions.

    `state_signal`, when given, is an INT str signal that mirrors the current state.
    """

    def __init__(
        self,
        table: Table,
        conditions: Mapping[str, Condition],
        actions: Mapping[str, Action],
        state_signal: str | None = None,
    ) -> None:
        problems = check(table, conditions.keys(), {a: x.guards for a, x in actions.items()})
        if problems:
            raise SequenceError(f"state table {table.name!r} is not sound: " + "; ".join(problems))
        self.table = table
        self.conditions = dict(conditions)
        self.actions = dict(actions)
        self.state_signal = state_signal
        self._scan: dict[str, tuple[_Compiled, ...]] = {}
        self._events: dict[str, dict[str, tuple[_Compiled, ...]]] = {}
        for s in table.states:
            scan: list[_Compiled] = []
            ev: dict[str, list[_Compiled]] = {}
            for tr in table.outgoing(s.name):
                names = [] if table.is_event(tr.on) else [tr.on]
                for g in tr.guards:
                    if g not in names:
                        names.append(g)
                for a in tr.actions:
                    for g in self.actions[a].guards:
                        if g not in names:
                            names.append(g)
                comp = _Compiled(tr, tuple(self.conditions[n] for n in names),
                                 tuple(self.actions[a].do for a in tr.actions))
                if table.is_event(tr.on):
                    ev.setdefault(tr.on, []).append(comp)
                else:
                    scan.append(comp)
            self._scan[s.name] = tuple(scan)
            self._events[s.name] = {e: tuple(c) for e, c in ev.items()}
        self._category = {s.name: s.category for s in table.states}
        self._state_total: dict[str, float] = {s.name: 0.0 for s in table.states}
        self._wait_total: dict[str, float] = {n: 0.0 for n in self.conditions}
        self._cat_total: dict[str, float] = {c: 0.0 for c in CATEGORIES}
        self.transitions_fired = 0
        self._t_last = 0.0
        self.state = table.initial
        self._seg_t0 = 0.0
        self._seg_state = table.initial
        self._seg_wait: str | None = None
        self._seg_cat = self._category[table.initial]
        self.reset(0.0)

    # --- run ---------------------------------------------------------------------------------
    def reset(self, t: float = 0.0) -> None:
        """Back to the initial state at time `t` (s); accumulated times are kept."""
        self._close_segment(max(t, self._t_last))
        self.state: str = self.table.initial
        self.entered_at: float = t
        self._t_last = t
        self.waiting_for: str | None = None
        self._blocking: Condition | None = None
        # The open accounting segment: since `_seg_t0` the time counts for this state, blocking
        # condition and category; it is closed (added to the totals) when one of them changes.
        self._seg_t0 = t
        self._seg_state = self.state
        self._seg_wait = None
        self._seg_cat = self._category[self.state]

    def time_in_state(self, t: float) -> float:
        """Seconds since the current state was entered."""
        return t - self.entered_at

    def time_waiting(self, t: float) -> float:
        """Seconds the machine has been blocked at `waiting_for` (0 when not waiting); the basis
        of a wait timeout."""
        return t - self._seg_t0 if self._seg_wait is not None else 0.0

    def scan(self, image: SignalImage) -> bool:
        """One PLC scan at `image.t`: fire the first enabled transition, else note the blocking.
        """
        t = image.t
        self._t_last = t
        best = -1
        blocking: Condition | None = None
        for comp in self._scan[self.state]:
            n = 0
            for test in comp.tests:
                if not test(image):
                    break
                n += 1
            else:
                self._fire(comp, image, t)
                return True
            if n > best:
                best = n
                blocking = comp.conds[n]
        if blocking is not self._blocking:
            self._blocking = blocking
            self.waiting_for = None if blocking is None else blocking.name
            self._open_segment(t)
        return False

    def send(self, event: str, image: SignalImage) -> bool:
        """Fire `event` now. Forbidden in this state: `SequenceError`, state unchanged.

        Returns False (and changes nothing) when the event is allowed but a guard is unmet.
        """
        comps = self._events[self.state].get(event)
        if comps is None:
            allowed = sorted(self._events[self.state])
            if event not in self.table.events:
                raise SequenceError(
                    f"{self.table.name}: unknown event {event!r}; events: {list(self.table.events)}"
                )
            raise SequenceError(
                f"{self.table.name}: event {event!r} is forbidden in state {self.state!r}; "
                f"allowed here: {allowed or 'none'}"
            )
        for comp in comps:
            if all(test(image) for test in comp.tests):
                self._t_last = max(self._t_last, image.t)
                self._fire(comp, image, image.t)
                return True
        return False

    def _fire(self, comp: _Compiled, image: SignalImage, t: float) -> None:
        for do in comp.dos:
            do(image)
        self.state = comp.tr.target
        self.entered_at = t
        self.waiting_for = None
        self._blocking = None
        self.transitions_fired += 1
        self._open_segment(t)
        if self.state_signal is not None:
            image[self.state_signal] = self.state

    def _open_segment(self, t: float) -> None:
        self._close_segment(t)
        self._seg_state = self.state
        b = self._blocking
        self._seg_wait = None if b is None else b.name
        self._seg_cat = (b.category if b is not None else None) or self._category[self.state]

    def _close_segment(self, t: float) -> None:
        dt = t - self._seg_t0
        if dt > 0.0:
            self._state_total[self._seg_state] += dt
            if self._seg_wait is not None:
                self._wait_total[self._seg_wait] += dt
            self._cat_total[self._seg_cat] += dt
        self._seg_t0 = t

    # --- report ------------------------------------------------------------------------------
    def _with_open(self, totals: dict[str, float], key: str | None) -> dict[str, float]:
        out = dict(totals)
        dt = self._t_last - self._seg_t0
        if key is not None and dt > 0.0:
            out[key] += dt
        return out

    @property
    def state_time_s(self) -> dict[str, float]:
        """Seconds spent in each state, up to the last scan."""
        return self._with_open(self._state_total, self._seg_state)

    @property
    def wait_time_s(self) -> dict[str, float]:
        """Seconds blocked at each condition (interlock or not), up to the last scan."""
        return self._with_open(self._wait_total, self._seg_wait)

    def interlock_waits_s(self) -> dict[str, float]:
        """Seconds spent blocked at each named input interlock (conditions marked interlock)."""
        waits = self.wait_time_s
        return {n: waits[n] for n, c in self.conditions.items() if c.interlock}

    def time_by_category(self) -> dict[str, float]:
        """Seconds counted as busy, idle, blocked and starved, up to the last scan."""
        return self._with_open(self._cat_total, self._seg_cat)

    def describe(self) -> str:
        """The state table as text (what `workcell sequence` prints)."""
        return format_table(self.table, {a: x.guards for a, x in self.actions.items()})


class RunsTable:
    """Mixin for a controller that runs one state machine `self.sm`: its reports, by delegation."""

    sm: StateMachine

    def describe(self) -> str:
        """The controller's state table as text."""
        return self.sm.describe()

    def interlock_waits_s(self) -> dict[str, float]:
        """Seconds waited at each of the controller's named interlocks."""
        return self.sm.interlock_waits_s()

    def time_by_category(self) -> dict[str, float]:
        """Seconds the device was busy, idle, blocked and starved."""
        return self.sm.time_by_category()
