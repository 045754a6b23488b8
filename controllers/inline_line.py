"""The in-line cell's line controller: load, wait for every station, index, unload.

Inputs  st1.done, st2.done, ... (every station), tf1.in_position and tf1.indexes (the
        transfer's index over, and how many), the load nest's and the unload nest's sensors.
Outputs tf1.index_request (one index of the transfer), tf1.load (the loader puts a part on the
        load nest), tf1.unload (the unloader takes the part off the unload nest).
States  loading -> waiting_stations -> indexing -> loading: after each index the loader and the
        unloader work while the stations do; the line indexes only when every station reports
        done, the load nest holds a part and the unload nest is clear (lecture notes,
        "Intermittent Transfer": all parts move together to the next stop).
`cycle_starts_s` keeps the time of each index request: the line's cycle is the time between two;
`index_times_s` each index's time from the request to the parts in position, as the line sees it.
Scanned after the stations (which scan after the transfer), the line sees a station's done in
the scan it is reported and the stations see the transfer's in-position in the scan it is set:
the cycle is the last station's working time plus the index time, with no scan lost between.
With a mix of part types (`part_types`) the line tracks each nest's part type (the PLC's part
tracking: a shift register moved with the parts): the loader's part gets the mix's next type
(`controllers.carrier_load.MixDraw`, the run's seed), every index request shifts the types one
nest on, and each station's `<tf>.<st>.tag` then holds the type of the part its nest will hold,
before the transfer is in position and the station's robot starts (it picks its program by it).
"""

from __future__ import annotations

from dataclasses import dataclass

from cell.signals import SignalImage
from controllers.carrier_load import MixDraw
from controllers.statemachine import Action, Condition, RunsTable, StateMachine
from controllers.table import State, Table, Transition

LINE_TABLE = Table(
    name="line",
    initial="loading",
    states=(
        State("loading", "busy", "loader and unloader at work, stations working"),
        State("waiting_stations", "blocked", "waiting for every station to report done"),
        State("indexing", "busy", "the transfer moves every part one station on"),
    ),
    transitions=(
        Transition("loading", "waiting_stations", "load_nest_full", ("unload_nest_clear",),
                   ("end_handling",)),
        Transition("waiting_stations", "indexing", "stations_done", ("load_nest_full",
                                                                      "unload_nest_clear"),
                   ("request_index",)),
        Transition("indexing", "loading", "index_complete", (), ("end_index", "load_unload")),
    ),
)


@dataclass(frozen=True)
class LineConfig:
    """The line: its transfer, its stations in order, the load and unload nests' sensors."""
    transfer: str
    stations: tuple[str, ...]
    load_sensor: str
    unload_sensor: str
    name: str = "line"
    # The mix (part type, share) and the run's seed; each station's nest; the nests in all.
    part_types: tuple[tuple[str, float], ...] = ()
    seed: int = 1
    station_nests: tuple[int, ...] = ()
    nests: int = 0


class LineController(RunsTable):
    """Runs `LINE_TABLE` once per PLC scan; see the module docstring."""

    timeline_role = "line"    # its lane in the timeline (cell.timeline)

    def __init__(self, config: LineConfig) -> None:
        self.config = config
        tf = config.transfer
        self.sig = {"request": f"{tf}.index_request", "in_position": f"{tf}.in_position",
                    "indexes": f"{tf}.indexes", "load": f"{tf}.load", "unload": f"{tf}.unload",
                    "load_nest": config.load_sensor, "unload_nest": config.unload_sensor,
                    "state": f"{config.name}.state"}
        self.done_sigs = tuple(f"{st}.done" for st in config.stations)
        self.cycle_starts_s: list[float] = []
        self.index_times_s: list[float] = []
        self._indexes_at_request = 0
        self._loaded = False
        self.tag_sigs = (tuple(f"{tf}.{st}.tag" for st in config.stations)
                         if config.part_types else ())
        self._draw = MixDraw(config.part_types, config.seed) if config.part_types else None
        self.nest_types: list[str] = [""] * config.nests     # part type at each nest ('' none)
        self.loaded_types: list[str] = []                    # every load's type, in order
        s = self.sig
        conds = {
            "load_nest_full": Condition("load_nest_full", lambda img: img[s["load_nest"]] is True,
                                        f"{s['load_nest']}: a part on the load nest"),
            "unload_nest_clear": Condition("unload_nest_clear",
                                           lambda img: img[s["unload_nest"]] is False,
                                           f"not {s['unload_nest']}: the unload nest clear"),
            "stations_done": Condition("stations_done",
                                       lambda img: all(img[d] is True for d in self.done_sigs),
                                       " and ".join(self.done_sigs)),
            "index_complete": Condition("index_complete", lambda img: img[s["in_position"]] is True
                                        and int(img[s["indexes"]]) > self._indexes_at_request,
                                        f"{s['in_position']} after the index", interlock=False),
        }
        acts = {
            "end_handling": Action("end_handling", self._end_handling, (),
                                   f"{s['load']} off, {s['unload']} off"),
            "request_index": Action("request_index", self._request, (), f"{s['request']} on"),
            "end_index": Action("end_index", self._end_index, (), f"{s['request']} off"),
            "load_unload": Action("load_unload", self._load_unload, (),
                                  f"{s['load']} on, {s['unload']} on"),
        }
        self.sm = StateMachine(LINE_TABLE, conds, acts, s["state"])

    def declare(self, image: SignalImage) -> None:
        """Declare the line controller's state signal."""
        image.declare(self.sig["state"], "INT", LINE_TABLE.initial, "line controller state")
        for sig in self.tag_sigs:
            image.declare(sig, "INT", "", "part type of the station's part (tracked; '' none)")

    def signals(self) -> tuple[str, ...]:
        """Every signal this controller reads or writes."""
        return (*self.sig.values(), *self.done_sigs, *self.tag_sigs)

    def scan(self, t: float, image: SignalImage) -> None:
        """One PLC scan (the first one starts the loader and unloader)."""
        if not self._loaded:
            self._loaded = True
            self._load_unload(image)
        self.sm.scan(image)

    def _end_handling(self, image: SignalImage) -> None:
        image[self.sig["load"]] = False
        image[self.sig["unload"]] = False

    def _request(self, image: SignalImage) -> None:
        image[self.sig["request"]] = True
        self._indexes_at_request = int(image[self.sig["indexes"]])
        self.cycle_starts_s.append(image.t)
        if self._draw is not None:    # the parts move one nest on: so do their types
            self.nest_types = ["", *self.nest_types[:-1]]
            for sig, nest in zip(self.tag_sigs, self.config.station_nests):
                image[sig] = self.nest_types[nest]

    def _end_index(self, image: SignalImage) -> None:
        image[self.sig["request"]] = False
        self.index_times_s.append(image.t - self.cycle_starts_s[-1])

    def _load_unload(self, image: SignalImage) -> None:
        image[self.sig["load"]] = True
        image[self.sig["unload"]] = True
        if self._draw is not None and self.nest_types:
            self.nest_types[0] = self._draw.next()
            self.loaded_types.append(self.nest_types[0])
