"""State tables as data: states, transitions, the printed table and the structural check.

A transition fires from `source` to `target` when its trigger `on` holds and every guard holds;
then its actions run in order. `on` names either an event of the table (fired by `send`) or a
condition (tested every scan, like a guard). `source="*"` means every state but the target (used
for faults). Guards are named input interlocks; actions are named outputs, each with its own
output-interlock guards (see `controllers.statemachine.Action`).

>>> t = Table("lamp", "off", (State("off"), State("on")),
...           (Transition("off", "on", "switch_on"), Transition("on", "off", "switch_off")))
>>> check(t)
[]
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field

# Utilization categories of the report (busy, idle, blocked, starved as fractions of the run).
CATEGORIES: tuple[str, ...] = ("busy", "idle", "blocked", "starved")
ANY = "*"


@dataclass(frozen=True)
class State:
    """A named state; `category` says how time in it counts for the device's utilization."""

    name: str
    category: str = "idle"
    doc: str = ""
    final: bool = False


@dataclass(frozen=True)
class Transition:
    """source --on [guards] / actions--> target."""

    source: str
    target: str
    on: str
    guards: tuple[str, ...] = ()
    actions: tuple[str, ...] = ()


@dataclass(frozen=True)
class Table:
    """A state machine declared as data: the initial state, the states, the transitions, events."""

    name: str
    initial: str
    states: tuple[State, ...]
    transitions: tuple[Transition, ...]
    events: tuple[str, ...] = ()
    doc: str = ""
    _by_name: dict[str, State] = field(default_factory=dict, init=False, compare=False,
                                       repr=False)

    def __post_init__(self) -> None:
        self._by_name.update({s.name: s for s in self.states})

    def state(self, name: str) -> State:
        """The state called `name` (KeyError if none)."""
        return self._by_name[name]

    def state_names(self) -> tuple[str, ...]:
        """State names in declaration order."""
        return tuple(s.name for s in self.states)

    def outgoing(self, state: str) -> tuple[Transition, ...]:
        """Transitions leaving `state`, explicit ones first, then the `*` ones, in table order."""
        own = tuple(tr for tr in self.transitions if tr.source == state)
        wild = tuple(tr for tr in self.transitions if tr.source == ANY and tr.target != state)
        return own + wild

    def is_event(self, name: str) -> bool:
        """True if `name` is one of the table's events (else it is a condition)."""
        return name in self.events


def check(
    table: Table,
    conditions: Iterable[str] | None = None,
    actions: Mapping[str, tuple[str, ...]] | Iterable[str] | None = None,
) -> list[str]:
    """Problems of `table`: unknown states, unreachable states, dead ends, duplicates.

    With `conditions` (names) and `actions` (names, or a mapping name -> its guard names) it also
    reports triggers, guards and actions that are not registered. An empty list means sound.
    """
    problems: list[str] = []
    names = [s.name for s in table.states]
    known = set(names)
    for dup in sorted({n for n in names if names.count(n) > 1}):
        problems.append(f"{table.name}: state {dup!r} declared twice")
    if table.initial not in known:
        problems.append(f"{table.name}: initial state {table.initial!r} is not a state")
    for s in table.states:
        if s.category not in CATEGORIES:
            problems.append(f"{table.name}: state {s.name!r} has category {s.category!r}, "
                            f"expected one of {CATEGORIES}")
    for tr in table.transitions:
        if tr.source != ANY and tr.source not in known:
            problems.append(f"{table.name}: transition from unknown state {tr.source!r}")
        if tr.target not in known:
            problems.append(f"{table.name}: transition to unknown state {tr.target!r}")
    seen: set[tuple[str, str, tuple[str, ...]]] = set()
    for tr in table.transitions:
        key = (tr.source, tr.on, tr.guards)
        if key in seen:
            problems.append(f"{table.name}: two transitions from {tr.source!r} on {tr.on!r} "
                            f"with guards {list(tr.guards)}")
        seen.add(key)

    # Reachability from the initial state (breadth first).
    reached = {table.initial} if table.initial in known else set()
    queue = deque(reached)
    while queue:
        here = queue.popleft()
        for tr in table.outgoing(here):
            if tr.target in known and tr.target not in reached:
                reached.add(tr.target)
                queue.append(tr.target)
    for n in names:
        if n not in reached:
            problems.append(f"{table.name}: state {n!r} is unreachable from {table.initial!r}")
        elif not table.state(n).final and not table.outgoing(n):
            problems.append(f"{table.name}: state {n!r} is a dead end (no transition leaves it)")

    if conditions is not None:
        cond = set(conditions)
        for tr in table.transitions:
            if not table.is_event(tr.on) and tr.on not in cond:
                problems.append(f"{table.name}: trigger {tr.on!r} is neither an event nor a "
                                "registered condition")
            for g in tr.guards:
                if g not in cond:
                    problems.append(f"{table.name}: guard {g!r} is not a registered condition")
        if actions is not None:
            act = dict(actions) if isinstance(actions, Mapping) else {a: () for a in actions}
            for tr in table.transitions:
                for a in tr.actions:
                    if a not in act:
                        problems.append(f"{table.name}: action {a!r} is not registered")
                        continue
                    for g in act[a]:
                        if g not in cond:
                            problems.append(f"{table.name}: action {a!r} guard {g!r} is not a "
                                            "registered condition")
    return problems


def format_table(
    table: Table, action_guards: Mapping[str, tuple[str, ...]] | None = None
) -> str:
    """The table as text: one row per transition, columns state | on | guards | actions | next.

    Guards that come with an action (its output interlocks) are shown after the transition's own
    guards, marked with the action name, e.g. `robot_clear (cycle_start)`.
    """
    action_guards = action_guards or {}
    rows: list[tuple[str, str, str, str, str]] = []
    for tr in table.transitions:
        guards = list(tr.guards)
        by_guard: dict[str, list[str]] = {}
        for a in tr.actions:
            for g in action_guards.get(a, ()):
                if g not in tr.guards and g != tr.on:
                    by_guard.setdefault(g, []).append(a)
        guards += [f"{g} ({', '.join(acts)})" for g, acts in by_guard.items()]
        on = f"event {tr.on}" if table.is_event(tr.on) else tr.on
        rows.append((tr.source, on, ", ".join(guards) or "-", ", ".join(tr.actions) or "-",
                     tr.target))
    header = ("state", "on", "guards", "actions", "next")
    widths = [max(len(r[i]) for r in [header, *rows]) for i in range(5)]
    line = "  ".join("{:<%d}" % w for w in widths)
    out = [f"{table.name}: initial state {table.initial}"]
    if table.doc:
        out.append(table.doc)
    out.append(line.format(*header).rstrip())
    out.append("  ".join("-" * w for w in widths))
    out += [line.format(*r).rstrip() for r in rows]
    cats = ", ".join(f"{s.name}={s.category}" for s in table.states)
    out.append(f"states (utilization category): {cats}")
    return "\n".join(out)
