"""An in-line station's controller: work each part the transfer brings, then report done.

Inputs  st1.part_in_position (the nest's sensor), <transfer ready> (`tf1.in_position` of an
        intermittent transfer: the index is over), st1.part_rejected (the part carries a reject
        mark: nothing to do), r1.busy, r1.done, r1.fault, and with a shared zone
        <zone>.grant.r1 of each zone it shares.
Outputs r1.start (the robot's program), st1.done (INT: this station is done with the part at
        its nest, or has none; the line indexes only when every station is done), with a shared
        zone <zone>.req.r1 (asked before the program starts, dropped when it is done).
States  waiting_part -> [zone_wait ->] working -> done -> waiting_part (when the transfer moves
        again); faulted on a robot fault.
The station talks to the transfer only through these signals, so any transfer that says when a
part may be worked (`ready`) drives it.
"""

from __future__ import annotations

from dataclasses import dataclass

from cell.signals import SignalImage
from controllers.statemachine import Action, Condition, RunsTable, StateMachine
from controllers.table import State, Table, Transition


def station_table(zoned: bool, name: str = "station") -> Table:
    """The station's table, with the zone request between the part and the program if `zoned`."""
    start = (Transition("waiting_part", "zone_wait", "part_ready", ("part_good",),
                        ("request_zone",)),
             Transition("zone_wait", "working", "zone_granted", (), ("start_robot",))) if zoned \
        else (Transition("waiting_part", "working", "part_ready", ("part_good",),
                         ("start_robot",)),)
    states = (State("waiting_part", "starved", "no part registered at the station yet"),
              *((State("zone_wait", "blocked", "part here, waiting for the shared zone"),)
                if zoned else ()),
              State("working", "busy", "robot running the station's program on the part"),
              State("done", "blocked", "done with the part (or none here): waiting for the line "
                    "to move it on"),
              State("faulted", "blocked", "robot fault: the station stopped (the line waits)",
                    final=True))
    return Table(
        name=name,
        initial="waiting_part",
        states=states,
        transitions=(
            *start,
            Transition("waiting_part", "done", "part_ready", ("part_marked_rejected",),
                       ("report_done",)),
            Transition("waiting_part", "done", "nest_empty", (), ("report_done",)),
            Transition("working", "done", "robot_done", (), ("end_program", "report_done")),
            Transition("working", "faulted", "robot_fault", (), ("end_program",)),
            Transition("done", "waiting_part", "transfer_moving", (), ("clear_done",)),
        ),
    )


@dataclass(frozen=True)
class StationConfig:
    """One station: its name, robot, the signal that says the transfer lets it work, its zone."""
    name: str
    robot: str
    ready: str                       # e.g. "tf1.in_position"
    zones: tuple[str, ...] = ()      # the shared zones its robot works in (all granted to start)


class StationController(RunsTable):
    """Runs the station's table once per PLC scan; see the module docstring."""

    timeline_role = "station"    # its lane in the timeline (cell.timeline)

    def __init__(self, config: StationConfig) -> None:
        self.config = config
        st, r = config.name, config.robot
        self.sig = {"part": f"{st}.part_in_position", "rejected": f"{st}.part_rejected",
                    "ready": config.ready, "done": f"{st}.done", "state": f"{st}.state",
                    "start": f"{r}.start", "r_busy": f"{r}.busy", "r_done": f"{r}.done",
                    "r_fault": f"{r}.fault"}
        self.req_sigs = tuple(f"{z}.req.{r}" for z in config.zones)
        self.grant_sigs = tuple(f"{z}.grant.{r}" for z in config.zones)
        self.parts_done = 0
        self.parts_skipped = 0          # parts marked rejected upstream, let pass
        self.parts_missed = 0           # parts that passed unserved (none on an indexing line)
        self.busy_times_s: list[float] = []
        self._started_at = 0.0
        s = self.sig

        def is_true(name: str):
            return lambda img: img[s[name]] is True

        conds = {
            "part_ready": Condition("part_ready", lambda img: img[s["ready"]] is True
                                    and img[s["part"]] is True,
                                    f"{s['ready']} and {s['part']}", category="starved",
                                    interlock=False),
            "part_good": Condition("part_good", lambda img: img[s["rejected"]] is False,
                                   f"not {s['rejected']}", interlock=False),
            "part_marked_rejected": Condition("part_marked_rejected", is_true("rejected"),
                                              s["rejected"], interlock=False),
            "nest_empty": Condition("nest_empty", lambda img: img[s["ready"]] is True
                                    and img[s["part"]] is False,
                                    f"{s['ready']} and not {s['part']}", interlock=False),
            "robot_done": Condition("robot_done", lambda img: img[s["r_done"]] is True
                                    and img[s["r_busy"]] is False, f"{s['r_done']}",
                                    interlock=False),
            "robot_fault": Condition("robot_fault", is_true("r_fault"), s["r_fault"],
                                     interlock=False),
            "transfer_moving": Condition("transfer_moving", lambda img: img[s["ready"]] is False,
                                         f"not {s['ready']}", interlock=False),
        }
        if config.zones:
            conds["zone_granted"] = Condition(
                "zone_granted", lambda img: all(img[g] is True for g in self.grant_sigs),
                " and ".join(self.grant_sigs))
        acts = {
            "start_robot": Action("start_robot", self._start, (), f"{s['start']} on"),
            "end_program": Action("end_program", self._end, (), ", ".join(
                (f"{s['start']} off", *(f"{q} off" for q in self.req_sigs)))),
            "report_done": Action("report_done", lambda img: img.__setitem__(s["done"], True), (),
                                  f"{s['done']} on"),
            "clear_done": Action("clear_done", lambda img: img.__setitem__(s["done"], False), (),
                                 f"{s['done']} off"),
        }
        if config.zones:
            acts["request_zone"] = Action("request_zone", self._request, (),
                                          ", ".join(f"{q} on" for q in self.req_sigs))
        self.sm = StateMachine(station_table(bool(config.zones), f"station {config.name}"), conds, acts, s["state"])

    def declare(self, image: SignalImage) -> None:
        """Declare the INT signals this controller owns."""
        image.declare(self.sig["done"], "INT", False, f"station {self.config.name} done")
        image.declare(self.sig["state"], "INT", self.sm.table.initial,
                      f"station {self.config.name} controller state")

    def signals(self) -> tuple[str, ...]:
        """Every signal this controller reads or writes."""
        return (*self.sig.values(), *self.req_sigs, *self.grant_sigs)

    def scan(self, t: float, image: SignalImage) -> None:
        """One PLC scan."""
        before = self.sm.state
        self.sm.scan(image)
        if before == "waiting_part" and self.sm.state == "done":
            self.parts_skipped += image[self.sig["part"]] is True

    def _start(self, image: SignalImage) -> None:
        image[self.sig["start"]] = True
        self._started_at = image.t

    def _request(self, image: SignalImage) -> None:
        for q in self.req_sigs:
            image[q] = True

    def _end(self, image: SignalImage) -> None:
        image[self.sig["start"]] = False
        for q in self.req_sigs:
            image[q] = False
        if self.sm.state == "working" and image[self.sig["r_done"]] is True:
            self.parts_done += 1
            self.busy_times_s.append(image.t - self._started_at)
