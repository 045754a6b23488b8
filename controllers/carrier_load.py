"""The load / unload station of a carrier loop: unload the finished part, load the next part of
the mix, write its type into the carrier's tag, release the carrier into the line.

Inputs: `<tf>.load.arrival`, `.tag` (what the carrier brings back), `.gate_closed`, the first
station's `released` counter and buffer-full sensor. Outputs: `.tag_value`, `.tag_write`,
`.gate_open`, the counter `<tf>.load.released`. The part types come from the mix, drawn with the
run's seed (`random.Random(seed).choices` by share); after `parts` parts (0: no limit) the station
writes empty tags and the carriers run empty. Loading takes `load_time_s` (the operator's or
loader's time to take the finished part off and put the next one on).
States: `empty` (no carrier), `loading`, `loaded` (blocked until the first buffer has room),
`releasing`, `closing`. Alarms: none.
"""

from __future__ import annotations

import random
import dataclasses
from dataclasses import dataclass

from cell.signals import SignalImage
from controllers.carrier_station import FullSensor
from controllers.statemachine import Action, Condition, RunsTable, StateMachine
from controllers.table import State, Table, Transition

LOAD_TABLE = Table(
    name="carrier_load",
    initial="empty",
    doc="load / unload station: part type into the tag, release into the line",
    states=(
        State("empty", "starved", "no carrier at the load station"),
        State("loading", "busy", "unloading the finished part, loading the next"),
        State("loaded", "blocked", "loaded, waiting for room in the first buffer"),
        State("releasing", "busy", "gate down, the carrier leaves"),
        State("closing", "busy", "gate rising behind the carrier"),
    ),
    transitions=(
        Transition("empty", "loading", "carrier_here", (), ("unload",)),
        Transition("loading", "loaded", "load_time_over", (), ("write_tag",)),
        Transition("loaded", "releasing", "downstream_room", (), ("open_gate",)),
        Transition("releasing", "closing", "lug_gone", (), ("close_gate",)),
        Transition("closing", "empty", "gate_is_closed", (), ()),
    ),
)


class MixDraw:
    """The part types of the mix in loading order, drawn with the run's seed by share (the same
    seed and mix give the same sequence on every line that draws with it)."""

    def __init__(self, part_types: tuple[tuple[str, float], ...], seed: int) -> None:
        self._rng = random.Random(seed)
        self._names = [n for n, _ in part_types]
        self._weights = [w for _, w in part_types]

    def next(self) -> str:
        """The next part's type."""
        return self._rng.choices(self._names, self._weights)[0]


@dataclass(frozen=True)
class LoadConfig:
    """The load station of loop `loop`: the mix (type, share), the seed, the first station."""

    loop: str
    part_types: tuple[tuple[str, float], ...]
    first_stop: str
    first_capacity: int
    load_time_s: float = 2.0
    parts: int = 0
    seed: int = 1
    full_debounce_s: float = 0.3

    @property
    def name(self) -> str:
        """Device name of the load station (`tf1.load`)."""
        return f"{self.loop}.load"


class LoadController(RunsTable):
    """Runs `LOAD_TABLE` once per PLC scan."""

    timeline_role = "transfer"    # its lane in the timeline (cell.timeline)

    def __init__(self, config: LoadConfig) -> None:
        self.config = c = config
        p, q = c.name, f"{c.loop}.{c.first_stop}"
        self.sig = {k: f"{p}.{k}" for k in ("arrival", "tag", "tag_value", "tag_write",
                                               "gate_open", "gate_closed", "released", "state")}
        self.next_released = f"{q}.released"
        self.full = FullSensor(f"{q}.buffer_full", c.full_debounce_s)
        self._draw = MixDraw(c.part_types, c.seed)
        self._names = [n for n, _ in c.part_types]
        self.loaded_types: list[str] = []          # every part released, in order
        self.unloaded: dict[str, int] = {n: 0 for n in self._names}
        self._loading_since = 0.0
        s, i = self.sig, lambda n: lambda img: img[n] is True
        conds = {
            "carrier_here": Condition("carrier_here", i(s["arrival"]), s["arrival"],
                                      category="starved", interlock=False),
            "load_time_over": Condition(
                "load_time_over", lambda img: img.t - self._loading_since >= c.load_time_s - 1e-9,
                f"{c.load_time_s:g} s of loading", interlock=False),
            "downstream_room": Condition("downstream_room", self._room,
                                         f"{q}: zone below capacity {c.first_capacity}, "
                                         "buffer-full sensor clear", category="blocked"),
            "lug_gone": Condition("lug_gone", lambda img: img[s["arrival"]] is False,
                                  f"not {s['arrival']}", interlock=False),
            "gate_is_closed": Condition("gate_is_closed", i(s["gate_closed"]), s["gate_closed"],
                                        interlock=False),
        }
        acts = {
            "unload": Action("unload", self._unload, (), "take the finished part off"),
            "write_tag": Action("write_tag", self._write, (),
                                f"{s['tag_value']} := next part type; {s['tag_write']} on"),
            "open_gate": Action("open_gate", self._open, ("downstream_room",),
                                f"{s['gate_open']} on; {s['tag_write']} off; "
                                f"{s['released']} += 1"),
            "close_gate": Action("close_gate", lambda img: img.__setitem__(s["gate_open"], False),
                                 (), f"{s['gate_open']} off"),
        }
        self.sm = StateMachine(dataclasses.replace(LOAD_TABLE, name=f"{LOAD_TABLE.name} {c.name}"), conds, acts, s["state"])

    def declare(self, image: SignalImage) -> None:
        """Declare the counters and the state."""
        image.declare(self.sig["released"], "INT", 0, "carriers released from the load station")
        image.declare(self.next_released, "INT", 0, "carriers released from the first station")
        image.declare(self.sig["state"], "INT", LOAD_TABLE.initial, "load station state")

    def signals(self) -> tuple[str, ...]:
        """Every signal this controller reads or writes."""
        return (*self.sig.values(), self.next_released, self.full.signal)

    @property
    def state(self) -> str:
        """Current state."""
        return self.sm.state

    @property
    def parts_released(self) -> int:
        """Parts put on carriers and released into the line so far."""
        return len(self.loaded_types)

    def scan(self, t: float, image: SignalImage) -> None:
        """One PLC scan."""
        self.full.update(t, image)
        self.sm.scan(image)

    def _room(self, image: SignalImage) -> bool:
        inside = image[self.sig["released"]] - image[self.next_released]  # type: ignore[operator]
        return inside < self.config.first_capacity and not self.full.full(image.t)

    def _unload(self, image: SignalImage) -> None:
        back = str(image[self.sig["tag"]])
        if back in self.unloaded:
            self.unloaded[back] += 1
        self._loading_since = image.t

    def _write(self, image: SignalImage) -> None:
        c = self.config
        more = c.parts == 0 or len(self.loaded_types) < c.parts
        kind = self._draw.next() if more else ""
        if kind:
            self.loaded_types.append(kind)
        image[self.sig["tag_value"]] = kind
        image[self.sig["tag_write"]] = True

    def _open(self, image: SignalImage) -> None:
        image[self.sig["gate_open"]] = True
        image[self.sig["tag_write"]] = False
        image[self.sig["released"]] = image[self.sig["released"]] + 1  # type: ignore[operator]
