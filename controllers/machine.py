"""The machining centre's controller: door, clamp, spindle, NC timer and the cell handshake.

Handshake with the cell controller (all INT signals, declared here; prefix = machine name):
- `mc1.clamp_req` (cell -> machine, level): after the robot has seated a raw part, clamp it.
  The cell drops the request once it senses `mc1.part_present` and `mc1.clamp_closed`.
- `mc1.cycle_start` (cell -> machine, level): start the NC cycle. The machine acknowledges with
  `mc1.cycle_running`; the cell then drops the request.
- `mc1.unclamp_req` (cell -> machine, level): the robot holds the finished part (grasp sensed),
  unclamp it. The cell drops the request once it senses `mc1.clamp_open`.
- `mc1.ready` (machine -> cell): door open, no cycle running, no fault: the robot may enter.
- `mc1.cycle_complete` (machine -> cell): the cycle has run to its end and the finished part is
  still in the machine (true until the fixture is sensed empty).
- `mc1.cycle_running` (machine -> cell): from accepting cycle start to the door open again.
- `mc1.alarm` (machine -> cell): the machine is in fault.
- `mc1.wait_alarm` (machine -> cell): the interlock the machine has waited at for longer than its
  timeout (`MACHINE_TIMEOUTS_S`: a door, clamp or spindle that does not reach its switch), "" none.
These outputs and the lamp (`mc1.lamp`: 1 green running, 2 amber waiting, 3 red fault) follow
the state and are rewritten every scan, as a PLC rewrites its outputs.

Fault input `mc1.fault` (DI, declared here: the NC's alarm contact, driven plant-side by
cell.sim.faults): on -> event `fault`; off again -> event `reset` (retried each scan until its
guards hold). A fault sent by `send("fault")` waits for `send("reset")`.

NC cycle: cycle start -> close the door (interlock: robot clear) -> door closed -> clamp if not
already -> clamp closed -> spindle on -> `machining_time_s` -> spindle off -> spindle stopped ->
open the door -> door open -> cycle complete. Events `fault` (from any state: spindle off, lamp
red) and `reset` (resume: an interrupted cycle runs again from the door closing).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

from cell.errors import ScenarioError
from cell.signals import SignalImage
from controllers.statemachine import Action, Condition, RunsTable, StateMachine
from controllers.table import State, Table, Transition

# Status lamp codes (contract: mc1.lamp int: 0 off, 1 green, 2 amber, 3 red).
LAMP_OFF, LAMP_GREEN, LAMP_AMBER, LAMP_RED = 0, 1, 2, 3

# Timeouts of the machine's own waits, s: door travel ~1 s, clamp ~0.3 s, spindle run-down
# ~1 s on mc1 (models/machining_centre), with a margin of 5-10 times.
MACHINE_TIMEOUTS_S: dict[str, float] = {
    "door_open": 10.0, "door_closed": 10.0, "clamp_closed": 5.0, "clamp_is_open": 5.0,
    "part_clamped": 5.0, "spindle_stopped": 10.0,
}

_CYCLE = ("door_closing", "cycle_clamping", "machining", "spindle_stopping", "door_opening")
_READY = ("empty", "loaded", "clamping", "complete", "unclamping", "unloading")

MACHINE_TABLE = Table(
    name="machine",
    initial="power_on",
    states=(
        State("power_on", "idle", "after power on: open the door once the spindle stands"),
        State("door_opening", "busy", "door opening; then empty, loaded or complete"),
        State("empty", "starved", "door open, fixture empty: waiting for a raw part"),
        State("loaded", "idle", "part in the fixture, waiting for clamp request or cycle start"),
        State("clamping", "idle", "clamp closing on the raw part"),
        State("door_closing", "busy", "cycle accepted, door closing"),
        State("cycle_clamping", "busy", "door closed, clamping the part"),
        State("machining", "busy", "spindle on for the machining time"),
        State("spindle_stopping", "busy", "spindle off, running down"),
        State("complete", "blocked", "cycle complete: finished part waiting to be unloaded"),
        State("unclamping", "blocked", "clamp opening, the robot holds the finished part"),
        State("unloading", "blocked", "waiting for the finished part to leave the fixture"),
        State("fault", "idle", "machine fault: spindle off, lamp red, waiting for reset"),
    ),
    events=("fault", "reset"),
    transitions=(
        Transition("power_on", "door_opening", "spindle_stopped", (), ("open_door",)),
        Transition("door_opening", "empty", "door_open", ("fixture_empty",), ()),
        Transition("door_opening", "complete", "door_open", ("part_machined",), ()),
        Transition("door_opening", "loaded", "door_open", ("raw_part_in_fixture",), ()),
        Transition("empty", "loaded", "part_in_fixture", (), ()),
        Transition("loaded", "clamping", "clamp_req", ("clamp_is_open",), ("clamp",)),
        Transition("clamping", "loaded", "clamp_closed", (), ()),
        Transition("loaded", "door_closing", "cycle_start", (), ("accept_cycle", "close_door")),
        Transition("loaded", "empty", "fixture_empty", (), ()),
        Transition("door_closing", "machining", "door_closed", ("part_clamped",), ("spindle_on",)),
        Transition("door_closing", "cycle_clamping", "door_closed", ("clamp_is_open",),
                   ("clamp",)),
        Transition("cycle_clamping", "machining", "part_clamped", (), ("spindle_on",)),
        Transition("machining", "spindle_stopping", "machining_done", (), ("spindle_off",)),
        Transition("spindle_stopping", "door_opening", "spindle_stopped", (),
                   ("mark_machined", "open_door")),
        Transition("complete", "unclamping", "unclamp_req", (), ("unclamp",)),
        Transition("unclamping", "unloading", "clamp_is_open", (), ()),
        Transition("unloading", "empty", "fixture_empty", (), ("clear_machined",)),
        Transition("*", "fault", "fault", (), ("spindle_off",)),
        Transition("fault", "door_closing", "reset", ("cycle_interrupted", "spindle_stopped"),
                   ("close_door",)),
        Transition("fault", "door_opening", "reset", ("no_cycle_interrupted", "spindle_stopped"),
                   ("open_door",)),
    ),
)


@dataclass(frozen=True)
class MachineConfig:
    """One machining centre: its device name, NC machining time and the robot zone signals."""

    name: str = "mc1"
    machining_time_s: float = 10.0
    robot_zones: tuple[str, ...] = field(default=("r1.in_zone.mc1",))

    def __post_init__(self) -> None:
        if not self.machining_time_s > 0.0:
            raise ScenarioError(f"machine {self.name}: machining_time_s must be > 0, "
                                f"got {self.machining_time_s!r}")


class MachineController(RunsTable):
    """Runs `MACHINE_TABLE` for one machining centre once per PLC scan."""

    def __init__(self, config: MachineConfig) -> None:
        self.config = c = config
        n = c.name
        self.sig = {k: f"{n}.{k}" for k in (
            "door_open", "door_closed", "clamp_closed", "clamp_open", "part_present",
            "spindle_running", "door_cmd", "clamp_cmd", "spindle_cmd", "lamp", "ready",
            "cycle_running", "cycle_complete", "cycle_start", "clamp_req", "unclamp_req",
            "state", "fault", "alarm", "wait_alarm")}
        self.faults_seen = 0
        self._input_fault = False
        self.machined = False
        self.in_cycle = False
        self.cycles_completed = 0
        self.sm = StateMachine(MACHINE_TABLE, self._conditions(), self._actions(),
                               self.sig["state"])
        self._last_state = ""

    def declare(self, image: SignalImage) -> None:
        """Declare the INT handshake signals this controller owns (see the module docstring)."""
        s = self.sig
        image.declare(s["ready"], "INT", False, "machine idle with the door open")
        image.declare(s["cycle_running"], "INT", False, "NC cycle accepted and running")
        image.declare(s["cycle_complete"], "INT", False, "finished part waiting for unload")
        image.declare(s["cycle_start"], "INT", False, "request from the cell: start the cycle")
        image.declare(s["clamp_req"], "INT", False, "request from the cell: clamp the part")
        image.declare(s["unclamp_req"], "INT", False, "request from the cell: unclamp the part")
        image.declare(s["state"], "INT", MACHINE_TABLE.initial, "machine controller state")
        image.declare(s["fault"], "DI", False, "machine fault input (NC alarm contact)")
        image.declare(s["alarm"], "INT", False, "the machine is in fault")
        image.declare(s["wait_alarm"], "INT", "", "interlock the machine waited too long at")

    def signals(self) -> tuple[str, ...]:
        """Every signal this controller reads or writes."""
        return (*self.sig.values(), *self.config.robot_zones)

    @property
    def state(self) -> str:
        """Current state."""
        return self.sm.state

    def scan(self, t: float, image: SignalImage) -> None:
        """One PLC scan: the fault input, else one step of the table; then the status outputs."""
        fault_in = image[self.sig["fault"]] is True
        state = self.sm.state
        if fault_in and state != "fault":
            self.sm.send("fault", image)
            self._input_fault = True
            self.faults_seen += 1
        elif state == "fault" and self._input_fault and not fault_in:
            if self.sm.send("reset", image):
                self._input_fault = False
        else:
            self.sm.scan(image)
        self._status(image)
        wait = self.sm.waiting_for
        limit = MACHINE_TIMEOUTS_S.get(wait or "")
        late = limit is not None and self.sm.state != "fault" and (
            self.sm.time_waiting(t) >= limit)
        image[self.sig["wait_alarm"]] = wait if late and wait else ""

    def send(self, event: str, image: SignalImage) -> bool:
        """Fire `fault` or `reset` (SequenceError if forbidden in the current state)."""
        fired = self.sm.send(event, image)
        self._status(image)
        return fired

    def next_timer_s(self) -> float:
        """Simulation time at which the running NC timer ends (inf when no timer runs)."""
        if self.sm.state == "machining":
            return self.sm.entered_at + self.config.machining_time_s
        return float("inf")


    def _status(self, image: SignalImage) -> None:
        s, state = self.sig, self.sm.state
        if state == "fault":
            lamp = LAMP_RED
        elif state in _CYCLE:
            lamp = LAMP_GREEN
        elif state == "power_on":
            lamp = LAMP_OFF
        else:
            lamp = LAMP_AMBER
        image[s["lamp"]] = lamp
        image[s["alarm"]] = state == "fault"
        image[s["ready"]] = state in _READY
        image[s["cycle_running"]] = self.in_cycle and state != "fault"
        image[s["cycle_complete"]] = state in ("complete", "unclamping", "unloading")
        if state == "complete" and self._last_state != "complete":
            self.cycles_completed += 1
        self._last_state = state

    # --- conditions and actions -------------------------------------------------------------
    def _conditions(self) -> dict[str, Condition]:
        s = self.sig
        zones = self.config.robot_zones

        def on(name: str) -> Callable[[SignalImage], bool]:
            return lambda img: img[name] is True

        def off(name: str) -> Callable[[SignalImage], bool]:
            return lambda img: img[name] is False

        def robot_clear(img: SignalImage) -> bool:
            for z in zones:
                if img[z]:
                    return False
            return True

        def machining_done(img: SignalImage) -> bool:
            return self.sm.time_in_state(img.t) >= self.config.machining_time_s

        pp = s["part_present"]
        conds = [
            Condition("spindle_stopped", off(s["spindle_running"]), "spindle stands"),
            Condition("door_open", on(s["door_open"]), "door at its open limit switch"),
            Condition("door_closed", on(s["door_closed"]), "door at its closed limit switch"),
            Condition("fixture_empty", off(pp), "no part in the fixture", interlock=False),
            Condition("part_in_fixture", on(pp), "part sensed in the fixture", interlock=False),
            Condition("part_machined", lambda img: img[pp] is True and self.machined,
                      "part in the fixture and its cycle has run", interlock=False),
            Condition("raw_part_in_fixture", lambda img: img[pp] is True and not self.machined,
                      "part in the fixture, not yet machined", interlock=False),
            Condition("clamp_closed", on(s["clamp_closed"]), "clamp at its closed switch"),
            Condition("clamp_is_open", on(s["clamp_open"]), "clamp at its open switch"),
            Condition("part_clamped",
                      lambda img: img[pp] is True and img[s["clamp_closed"]] is True,
                      "part present and clamp closed"),
            Condition("robot_clear", robot_clear, f"robot out of the machine: {list(zones)} off"),
            Condition("clamp_req", on(s["clamp_req"]), "cell requests clamp", interlock=False),
            Condition("cycle_start", on(s["cycle_start"]), "cell requests cycle start",
                      interlock=False),
            Condition("unclamp_req", on(s["unclamp_req"]), "cell requests unclamp",
                      interlock=False),
            Condition("machining_done", machining_done, "NC timer has run machining_time_s",
                      interlock=False),
            Condition("cycle_interrupted", lambda img: self.in_cycle,
                      "a fault interrupted a cycle", interlock=False),
            Condition("no_cycle_interrupted", lambda img: not self.in_cycle,
                      "no cycle was running at the fault", interlock=False),
        ]
        return {x.name: x for x in conds}

    def _actions(self) -> dict[str, Action]:
        s = self.sig

        def write(name: str, value: bool) -> Callable[[SignalImage], None]:
            def do(img: SignalImage) -> None:
                img[name] = value
            return do

        def accept(img: SignalImage) -> None:
            self.in_cycle = True

        def mark_machined(img: SignalImage) -> None:
            self.machined = True
            self.in_cycle = False

        def clear_machined(img: SignalImage) -> None:
            self.machined = False

        acts = [
            Action("open_door", write(s["door_cmd"], True), ("spindle_stopped",),
                   f"{s['door_cmd']} on (open)"),
            Action("close_door", write(s["door_cmd"], False), ("robot_clear",),
                   f"{s['door_cmd']} off (close)"),
            Action("clamp", write(s["clamp_cmd"], True), ("part_in_fixture",),
                   f"{s['clamp_cmd']} on"),
            Action("unclamp", write(s["clamp_cmd"], False), ("spindle_stopped", "door_open"),
                   f"{s['clamp_cmd']} off"),
            Action("spindle_on", write(s["spindle_cmd"], True), ("door_closed", "part_clamped"),
                   f"{s['spindle_cmd']} on"),
            Action("spindle_off", write(s["spindle_cmd"], False), (), f"{s['spindle_cmd']} off"),
            Action("accept_cycle", accept, ("part_in_fixture", "robot_clear"),
                   f"{s['cycle_running']} on"),
            Action("mark_machined", mark_machined, (), "the part in the fixture is finished"),
            Action("clear_machined", clear_machined, (), "the fixture is empty"),
        ]
        return {a.name: a for a in acts}
