"""A power-and-free station's stop: stop gate, lift-and-locate, tag read, program, release.

Inputs: `<tf>.<st>.arrival` (a carrier's lug at the gate), `.tag` (its part type), `.carrier`,
`.lift_up` / `.lift_down`, `.gate_closed`, the robot side's `<tf>.<st>.work_done`, and the
downstream zone's `released` counters and buffer-full sensor (debounced: a lug passing the beam
is not a full buffer). Outputs: `.lift`, `.gate_open`, `.program` (the seam the part type picks
from the station's programs, '' none), `.work_start`, the counter `.released` (`work_start` and
`work_done` may be named otherwise: the in-line station controller's ready and done).
States: `starved` (no carrier), `lifting`, `working` (the robot traces the program), `done`
(blocked until the downstream zone has room), `lowering`, `releasing` (gate down until the lug
has left), `closing`. A carrier whose part type has no program here (or an empty carrier) is
let through without lifting. Alarms: none (a missing tag is an empty carrier).
Downstream room: carriers released here and not yet released by the next stop fewer than the
next zone's capacity, and its buffer-full sensor clear for the debounce time.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

from cell.signals import SignalImage
from controllers.statemachine import Action, Condition, RunsTable, StateMachine
from controllers.table import State, Table, Transition

STATION_STOP_TABLE = Table(
    name="carrier_station",
    initial="starved",
    doc="stop gate, lift-and-locate and program selection by tag at one station",
    states=(
        State("starved", "starved", "gate up, no carrier at the stop"),
        State("lifting", "busy", "lifting the carrier onto the locating pin"),
        State("working", "busy", "carrier located, the robot works the program"),
        State("done", "blocked", "work done, waiting for room downstream"),
        State("lowering", "busy", "lowering the carrier onto the belt"),
        State("releasing", "busy", "gate down, the carrier leaves"),
        State("closing", "busy", "gate rising behind the carrier"),
    ),
    transitions=(
        Transition("starved", "lifting", "carrier_here", ("has_program",), ("lift_up", "read_tag")),
        Transition("starved", "done", "carrier_here", ("no_program",), ("read_tag",)),
        Transition("lifting", "working", "lift_is_up", (), ("start_work",)),
        Transition("working", "done", "work_done", (), ("end_work",)),
        Transition("done", "lowering", "downstream_room", ("lifted",), ("lift_down",)),
        Transition("done", "releasing", "downstream_room", ("not_lifted",), ("open_gate",)),
        Transition("lowering", "releasing", "lift_is_down", (), ("open_gate",)),
        Transition("releasing", "closing", "lug_gone", (), ("close_gate",)),
        Transition("closing", "starved", "gate_is_closed", (), ()),
    ),
)


@dataclass(frozen=True)
class StationStopConfig:
    """One station `station` of loop `loop`; `next_stop` the stop after it with the capacity of
    the zone before it (its buffer plus its own place) and whether it has a buffer-full sensor."""

    loop: str
    station: str
    next_stop: str
    next_capacity: int
    next_has_full_sensor: bool = True
    programs: dict[str, str] = field(default_factory=dict)
    full_debounce_s: float = 0.3
    start_signal: str = ""          # the robot side's "work the part" (default <name>.work_start)
    done_signal: str = ""           # the robot side's "done" (default <name>.work_done)

    @property
    def name(self) -> str:
        """Device name of the stop (`tf1.st1`)."""
        return f"{self.loop}.{self.station}"


class FullSensor:
    """A buffer-full beam debounced in the PLC: full once it has been blocked `hold_s`."""

    def __init__(self, signal: str, hold_s: float) -> None:
        self.signal, self.hold_s = signal, hold_s
        self._since: float | None = None

    def update(self, t: float, image: SignalImage) -> None:
        """Follow the beam at scan time `t`."""
        if image[self.signal] is True:
            if self._since is None:
                self._since = t
        else:
            self._since = None

    def full(self, t: float) -> bool:
        """The buffer is full (the beam blocked for the debounce time)."""
        return self._since is not None and t - self._since >= self.hold_s - 1e-9


class StationStopController(RunsTable):
    """Runs `STATION_STOP_TABLE` for one station once per PLC scan."""

    timeline_role = "transfer"    # its lane in the timeline (cell.timeline)

    def __init__(self, config: StationStopConfig) -> None:
        self.config = c = config
        p, q = c.name, f"{c.loop}.{c.next_stop}"
        self.sig = {k: f"{p}.{k}" for k in ("arrival", "tag", "carrier", "lift", "lift_up",
                                               "lift_down", "gate_open", "gate_closed", "program",
                                               "work_start", "work_done", "released", "state")}
        self.sig["work_start"] = c.start_signal or self.sig["work_start"]
        self.sig["work_done"] = c.done_signal or self.sig["work_done"]
        self.next_released = f"{q}.released"
        self.full = FullSensor(f"{q}.buffer_full", c.full_debounce_s) if c.next_has_full_sensor else None
        self.part_type = ""
        self.work_started_at = 0.0
        self.work_s: dict[str, list[float]] = {}      # part type -> station times, s
        self.passed = 0                                # carriers let through without work
        s, i = self.sig, lambda n: lambda img: img[n] is True
        conds = {
            "carrier_here": Condition("carrier_here", i(s["arrival"]), s["arrival"],
                                      category="starved", interlock=False),
            "has_program": Condition("has_program", lambda img: img[s["tag"]] in c.programs,
                                     "the tag's part type has a program here", interlock=False),
            "no_program": Condition("no_program", lambda img: img[s["tag"]] not in c.programs,
                                    "no program here for the tag's part type", interlock=False),
            "lift_is_up": Condition("lift_is_up", i(s["lift_up"]), s["lift_up"], interlock=False),
            "work_done": Condition("work_done", i(s["work_done"]), s["work_done"], interlock=False),
            "downstream_room": Condition("downstream_room", self._room,
                                         f"{q}: zone below capacity {c.next_capacity}"
                                         + (", buffer-full sensor clear" if self.full else ""),
                                         category="blocked"),
            "lifted": Condition("lifted", lambda img: img[s["lift"]] is True, s["lift"],
                                interlock=False),
            "not_lifted": Condition("not_lifted", lambda img: img[s["lift"]] is False,
                                    f"not {s['lift']}", interlock=False),
            "lift_is_down": Condition("lift_is_down", i(s["lift_down"]), s["lift_down"],
                                      interlock=False),
            "lug_gone": Condition("lug_gone", lambda img: img[s["arrival"]] is False,
                                  f"not {s['arrival']}", interlock=False),
            "gate_is_closed": Condition("gate_is_closed", i(s["gate_closed"]), s["gate_closed"],
                                        interlock=False),
        }
        acts = {
            "lift_up": Action("lift_up", lambda img: img.__setitem__(s["lift"], True), (),
                              f"{s['lift']} on"),
            "read_tag": Action("read_tag", self._read_tag, (), f"keep {s['tag']}"),
            "start_work": Action("start_work", self._start, (),
                                 f"{s['program']} := programs[tag]; {s['work_start']} on"),
            "end_work": Action("end_work", self._end, (), f"{s['work_start']} off"),
            "lift_down": Action("lift_down", lambda img: img.__setitem__(s["lift"], False), (),
                                f"{s['lift']} off"),
            "open_gate": Action("open_gate", self._open, ("downstream_room",),
                                f"{s['gate_open']} on; {s['released']} += 1"),
            "close_gate": Action("close_gate", lambda img: img.__setitem__(s["gate_open"], False),
                                 (), f"{s['gate_open']} off"),
        }
        self.sm = StateMachine(dataclasses.replace(STATION_STOP_TABLE, name=f"{STATION_STOP_TABLE.name} {c.name}"), conds, acts, s["state"])

    def declare(self, image: SignalImage) -> None:
        """Declare the station's handshake with the robot side and its counter."""
        s = self.sig
        image.declare(s["program"], "INT", "", "seam the part type picks ('' none)")
        image.declare(s["work_start"], "INT", False, "carrier located: work the program")
        image.declare(s["work_done"], "INT", False, "the robot side finished the program")
        image.declare(s["released"], "INT", 0, "carriers released from this stop (counter)")
        image.declare(self.next_released, "INT", 0, "carriers released from the next stop")
        image.declare(s["state"], "INT", STATION_STOP_TABLE.initial, "station stop state")

    def signals(self) -> tuple[str, ...]:
        """Every signal this controller reads or writes."""
        out = (*self.sig.values(), self.next_released)
        return out + ((self.full.signal,) if self.full else ())

    @property
    def state(self) -> str:
        """Current state."""
        return self.sm.state

    def scan(self, t: float, image: SignalImage) -> None:
        """One PLC scan."""
        if self.full is not None:
            self.full.update(t, image)
        self.sm.scan(image)

    def _room(self, image: SignalImage) -> bool:
        inside = image[self.sig["released"]] - image[self.next_released]  # type: ignore[operator]
        if inside >= self.config.next_capacity:
            return False
        return self.full is None or not self.full.full(image.t)

    def _read_tag(self, image: SignalImage) -> None:
        self.part_type = str(image[self.sig["tag"]])
        if self.part_type not in self.config.programs:
            self.passed += 1

    def _start(self, image: SignalImage) -> None:
        image[self.sig["program"]] = self.config.programs[self.part_type]
        image[self.sig["work_start"]] = True
        self.work_started_at = image.t

    def _end(self, image: SignalImage) -> None:
        image[self.sig["work_start"]] = False
        image[self.sig["program"]] = ""
        self.work_s.setdefault(self.part_type, []).append(image.t - self.work_started_at)

    def _open(self, image: SignalImage) -> None:
        image[self.sig["gate_open"]] = True
        image[self.sig["released"]] = image[self.sig["released"]] + 1  # type: ignore[operator]
