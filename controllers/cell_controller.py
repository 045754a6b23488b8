"""The cell controller: sequences robot, machine, conveyor and pallet through named interlocks.

It sees the plant only through the signal image: the robot job interface (`r1.job`, `r1.start`,
`r1.busy`, `r1.done`, `r1.fault`, `r1.in_zone.<machine>`), the grippers (`r1.gA.close`,
`r1.gA.grasp_ok`, `r1.gA.open`, and `gB` for the double gripper), the machine's sensors and its
controller's handshake (`mc1.ready`, `mc1.cycle_running`, `mc1.cycle_complete`; requests
`mc1.cycle_start`, `mc1.clamp_req`, `mc1.unclamp_req`), the photo-eye `cv1.part_present` and
the pallet's `pal1.present` / `pal1.slot<k>` / `pal1.swap`. It counts picks, loads, unloads and
places (INT signals `cell.picks` ...) and tells the conveyor controller of each pick through the
counter `cv1.parts_taken`. With several machines (`CellConfig.machines`) it serves them in turn:
the machine served, its *target*, is mirrored in `<cell>.target_machine`, and the machine-side
conditions and actions read and write the target's signals (`controllers.sequences`). When the
robot shares the pick position with other robots (`CellConfig.zone`, controllers.zone) it asks
for the zone (`cv1.req.r1`) in the states that lead to the pick and through it, and starts the
pick only with the grant (`cv1.grant.r1`, interlock `zone_granted`). The
sequences are in `controllers.sequences`; wait timeouts,
plausibility checks, missed grasps and dropped parts in `controllers.cell_faults` (alarms
`alarm.<name>`, the protective stop `r1.stop` after a drop).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

from cell.errors import ScenarioError
from cell.signals import SignalImage
from controllers.cell_faults import FaultSupervisor
from controllers.fault_config import FaultConfig
from controllers.job_handshake import JobHandshake
from controllers.pallet import PalletHandler
from controllers.sequences import PICK_STATES, VARIANTS, machine_job, required_jobs, table_for
from controllers.statemachine import Action, Condition, StateMachine


@dataclass(frozen=True)
class CellConfig:
    """Device names, gripper variant and pallet size of one robot-centred cell."""

    robot: str = "r1"
    machine: str = "mc1"
    conveyor: str = "cv1"
    pallet: str = "pal1"
    variant: str = "single"
    n_slots: int = 6
    name: str = "cell"
    faults: FaultConfig = field(default_factory=FaultConfig)
    machines: tuple[str, ...] = ()   # several machines, served in this order; () = (machine,)
    zone: str = ""   # a zone shared with other robots at the conveyor's pick (controllers.zone)
    alarms: str = "alarm"   # prefix of its alarm signals (`alarm.r2` in a cell of several robots)

    def __post_init__(self) -> None:
        if self.machines and self.machines[0] != self.machine:
            raise ScenarioError(f"cell machines {self.machines!r} must start with machine "
                                f"{self.machine!r}")
        if len(set(self.all_machines)) != len(self.all_machines):
            raise ScenarioError(f"cell machines {self.machines!r}: a name is used twice")
        if self.variant not in VARIANTS:
            raise ScenarioError(f"cell variant {self.variant!r} is not one of {VARIANTS}")
        if not isinstance(self.n_slots, int) or self.n_slots < 1:
            raise ScenarioError(f"cell n_slots must be an int >= 1, got {self.n_slots!r}")

    @property
    def grippers(self) -> tuple[str, ...]:
        """Gripper names on the robot: gA, and gB for the double gripper."""
        return ("gA", "gB") if self.variant == "double" else ("gA",)

    @property
    def unload_gripper(self) -> str:
        """The gripper that takes the finished part out of the machine."""
        return "gB" if self.variant == "double" else "gA"

    @property
    def all_machines(self) -> tuple[str, ...]:
        """The machines the robot serves, in turn."""
        return self.machines or (self.machine,)

    def required_jobs(self) -> tuple[str, ...]:
        """Robot jobs this cell controller starts."""
        return required_jobs(self.variant, self.n_slots, self.all_machines)


def _machine_signals(robot: str, m: str) -> dict[str, str]:
    """The signals of machine `m` the cell controller uses, by role."""
    return {"door_open": f"{m}.door_open", "mc_part": f"{m}.part_present",
            "clamp_closed": f"{m}.clamp_closed", "clamp_open": f"{m}.clamp_open",
            "ready": f"{m}.ready", "cycle_running": f"{m}.cycle_running",
            "cycle_complete": f"{m}.cycle_complete", "cycle_start": f"{m}.cycle_start",
            "clamp_req": f"{m}.clamp_req", "unclamp_req": f"{m}.unclamp_req",
            "in_zone": f"{robot}.in_zone.{m}"}


# Utilization category of the robot while the sequence waits at an interlock (see
# controllers.statemachine): at the conveyor it is starved, at the pallet blocked, at the machine
# idle (lecture notes: "machine cycle (robot idle)"); robot and gripper motion count as busy.
_STARVED = "starved"
_BLOCKED = "blocked"
_IDLE = "idle"
_BUSY = "busy"


class CellController:
    """Runs the single- or double-gripper sequence of `CellConfig` once per PLC scan."""

    def __init__(self, config: CellConfig) -> None:
        self.config = c = config
        r, cv, pal = c.robot, c.conveyor, c.pallet
        self.jobs = JobHandshake(r)
        self.pallet = PalletHandler(pal, c.n_slots, self.jobs, f"{c.name}.pallet_state")
        self.picks = self.loads = self.unloads = self.places = 0
        self._slot_in_use = 0
        self._waiting_written = ""
        self._slot_written = 0
        self._sig = {"part_present": f"{cv}.part_present", "parts_taken": f"{cv}.parts_taken"}
        # Signal names of each machine; `self._m` is the target's (the machine served now).
        self._machine_sig = tuple(_machine_signals(r, m) for m in c.all_machines)
        self.target = 0
        self._m = self._machine_sig[0]
        # The machine-side texts of conditions and actions: with several, of the target.
        self._doc_sig = _machine_signals(r, c.machine if len(c.all_machines) == 1 else "<machine>")
        self.target_signal = f"{c.name}.target_machine"
        self.state_signal = f"{c.name}.state"
        self.waiting_signal = f"{c.name}.waiting_for"
        self.count_signals = {k: f"{c.name}.{k}" for k in ("picks", "loads", "unloads", "places")}
        self.next_slot_signal = f"{c.name}.next_slot"
        conditions = self._conditions()
        self.faults = FaultSupervisor(r, c.all_machines, cv, c.grippers, c.variant, c.faults,
                                      self.jobs,
                                      tuple(n for n, x in conditions.items() if x.interlock),
                                      alarm_prefix=c.alarms)
        conditions.update({x.name: x for x in self.faults.conditions()})
        actions = self._actions()
        actions.update({x.name: x for x in self.faults.actions()})
        self.sm = StateMachine(table_for(c.variant, len(c.all_machines)), conditions, actions,
                               self.state_signal)
        self.faults.sm = self.sm
        # The shared zone at the pick: asked for from the states that start the pick, through
        # the pick and its retract (the arbiter holds the grant until the robot is out).
        self._zone_req = f"{c.zone}.req.{r}" if c.zone else ""
        self._zone_states = frozenset(
            {t.source for t in self.sm.table.transitions if "job.pick" in t.actions}
            | {t.target for t in self.sm.table.transitions if "job.pick" in t.actions}
            | set(PICK_STATES)) if c.zone else frozenset()
        self._zone_asked = False

    # --- signals -----------------------------------------------------------------------------
    def declare(self, image: SignalImage) -> None:
        """Declare the INT signals this controller owns."""
        image.declare(self.state_signal, "INT", self.sm.table.initial, "cell sequence state")
        image.declare(self.waiting_signal, "INT", "", "interlock the sequence waits at")
        for k, name in self.count_signals.items():
            image.declare(name, "INT", 0, f"parts counted by the cell controller: {k}")
        image.declare(self.next_slot_signal, "INT", 0, "pallet slot to place on next")
        image.declare(f"{self.config.name}.pallet_state", "INT", "in_use", "pallet handling")
        if self._sig["parts_taken"] not in image:   # robots sharing the conveyor share it
            image.declare(self._sig["parts_taken"], "INT", 0, "picks from the conveyor (counter)")
        if len(self.config.all_machines) > 1:
            image.declare(self.target_signal, "INT", self.config.machine,
                          "the machine the robot serves now (in turn)")
        self.faults.declare(image)

    def signals(self) -> tuple[str, ...]:
        """Every signal this controller reads or writes (checked against the image at build)."""
        c = self.config
        grip = tuple(f"{c.robot}.{g}.{s}" for g in c.grippers for s in ("close", "grasp_ok", "open"))
        machines = tuple(n for sig in self._machine_sig for n in sig.values())
        target = (self.target_signal,) if len(c.all_machines) > 1 else ()
        zone = (self._zone_req, f"{c.zone}.grant.{c.robot}") if c.zone else ()
        return (*self.jobs.signals(), *grip, *self._sig.values(), *machines, *zone,
                *self.pallet.signals(), self.state_signal, self.waiting_signal,
                *self.count_signals.values(), self.next_slot_signal, *target,
                *self.faults.signals())

    # --- scan --------------------------------------------------------------------------------
    def scan(self, t: float, image: SignalImage) -> None:
        """One PLC scan: robot handshake, pallet handling, then one step of the sequence."""
        self.jobs.update(image)
        self.pallet.scan(image)
        sm = self.sm
        event = self.faults.before(t, image)
        if event is not None:
            sm.send(event, image)  # one transition per scan: this one instead of a step
        else:
            sm.scan(image)
        self.faults.after(t, image)
        if self._zone_req:
            ask = sm.state in self._zone_states
            if ask != self._zone_asked:
                self._zone_asked = ask
                image[self._zone_req] = ask
        waiting = sm.waiting_for or ""
        if waiting != self._waiting_written:
            self._waiting_written = waiting
            image[self.waiting_signal] = waiting
        if self.pallet.next_slot != self._slot_written:
            self._slot_written = self.pallet.next_slot
            image[self.next_slot_signal] = self._slot_written

    @property
    def state(self) -> str:
        """Current state of the sequence."""
        return self.sm.state

    def describe(self) -> str:
        """The sequence table and the pallet table as text."""
        return self.sm.describe() + "\n\n" + self.pallet.sm.describe()

    def interlock_waits_s(self) -> dict[str, float]:
        """Seconds the sequence waited at each named interlock."""
        return self.sm.interlock_waits_s()

    def time_by_category(self) -> dict[str, float]:
        """Seconds the robot was busy, idle, blocked and starved (from the sequence)."""
        return self.sm.time_by_category()

    # --- conditions --------------------------------------------------------------------------
    def _conditions(self) -> dict[str, Condition]:
        c = self.config
        jobs = self.jobs
        s = {**self._sig, **self._doc_sig}

        def sig(name: str) -> Callable[[SignalImage], bool]:
            return lambda img: img[name] is True

        # Conditions on the target machine look its signal names up when they are tested.
        def m_sig(key: str) -> Callable[[SignalImage], bool]:
            return lambda img: img[self._m[key]] is True

        def m_not(key: str) -> Callable[[SignalImage], bool]:
            return lambda img: img[self._m[key]] is False

        def m_both(a: str, b: str) -> Callable[[SignalImage], bool]:
            return lambda img: img[self._m[a]] is True and img[self._m[b]] is True

        conds = [
            Condition("robot_ready", jobs.ready, "robot not busy and without fault", _BUSY),
            Condition("robot_done", jobs.done, "the robot job started last has finished", _BUSY),
            Condition("raw_part_present", sig(s["part_present"]),
                      f"{s['part_present']}: raw part at the pick position", _STARVED),
            Condition("machine_ready", m_both("door_open", "ready"),
                      f"{s['door_open']} and {s['ready']}: door open, machine idle (cycle "
                      "complete or empty)", _IDLE),
            Condition("cycle_complete", m_both("cycle_complete", "mc_part"),
                      f"{s['cycle_complete']} and {s['mc_part']}: finished part in the fixture",
                      _IDLE),
            Condition("fixture_empty", m_not("mc_part"),
                      f"not {s['mc_part']}: the fixture is empty", _IDLE),
            Condition("part_in_fixture", m_sig("mc_part"),
                      f"{s['mc_part']}: part seated in the fixture", _IDLE),
            Condition("part_clamped", m_both("mc_part", "clamp_closed"),
                      f"{s['mc_part']} and {s['clamp_closed']}", _IDLE),
            Condition("part_unclamped", m_sig("clamp_open"), f"{s['clamp_open']}", _IDLE),
            Condition("cycle_acknowledged", m_sig("cycle_running"),
                      f"{s['cycle_running']}: the machine took the cycle start", _IDLE),
            Condition("robot_clear", m_not("in_zone"),
                      f"not {s['in_zone']}: robot clear of the machine", _BUSY),
            Condition("pallet_present", sig(self.pallet.present_sig),
                      f"{self.pallet.present_sig}: a pallet is in place", _BLOCKED),
            Condition("slot_free", self.pallet.slot_free,
                      f"{c.pallet}.slot<k> off for the next slot k", _BLOCKED),
        ]
        if c.zone:
            grant = f"{c.zone}.grant.{c.robot}"
            conds.append(Condition("zone_granted", sig(grant),
                                   f"{grant}: the shared zone at the pick is this robot's",
                                   _BLOCKED))
        for g in c.grippers:
            conds.append(Condition(f"grasp_sensed.{g}", sig(f"{c.robot}.{g}.grasp_ok"),
                                   f"{c.robot}.{g}.grasp_ok: part held by gripper {g}", _BUSY))
            conds.append(Condition(f"gripper_open.{g}", sig(f"{c.robot}.{g}.open"),
                                   f"{c.robot}.{g}.open: gripper {g} at its open limit", _BUSY))
        return {x.name: x for x in conds}

    # --- actions -----------------------------------------------------------------------------
    def _actions(self) -> dict[str, Action]:
        c, s = self.config, self._doc_sig
        n = len(c.all_machines)

        def job(name: str) -> Callable[[SignalImage], None]:
            return lambda img: self.jobs.start(img, name)

        def m_job(base: str) -> Callable[[SignalImage], None]:   # the target machine's job
            return lambda img: self.jobs.start(img, machine_job(base, c.all_machines[self.target], n))

        def write(name: str, value: bool) -> Callable[[SignalImage], None]:
            def do(img: SignalImage) -> None:
                img[name] = value
            return do

        def m_write(key: str, value: bool) -> Callable[[SignalImage], None]:   # to the target
            def do(img: SignalImage) -> None:
                img[self._m[key]] = value
            return do

        pick_guards = ("robot_ready", "raw_part_present", "pick_plausible", "gripper_open.gA",
                       *(("zone_granted",) if c.zone else ()))
        acts = [
            Action("job.home", job("home"), ("robot_ready",)),
            Action("job.pick", job("pick"), pick_guards, "to the raw part"),
            Action("job.pick_retract", job("pick_retract"), ("robot_ready",)),
            Action("job.wait_machine", m_job("wait_machine"), ("robot_ready",),
                   "to the approach point in front of the door"),
            Action("job.load", self._job_load, ("robot_ready", "machine_ready", "fixture_empty"),
                   "into the machine to the fixture"),
            Action("job.load_retract", m_job("load_retract"), ("robot_ready",)),
            Action("job.unload", m_job("unload"), ("robot_ready", "machine_ready", "cycle_complete"),
                   "into the machine to the finished part"),
            Action("job.unload_retract", m_job("unload_retract"), ("robot_ready",)),
            Action("job.place", self._job_place, ("robot_ready", "pallet_present", "slot_free"),
                   "to the next pallet slot"),
            Action("job.place_retract", self._job_place_retract, ("robot_ready",)),
            Action("cycle_start", m_write("cycle_start", True), ("part_clamped", "robot_clear"),
                   f"{s['cycle_start']} on"),
            Action("cycle_start_off", m_write("cycle_start", False), (),
                   f"{s['cycle_start']} off"),
            Action("clamp_req", m_write("clamp_req", True), ("part_in_fixture",),
                   f"{s['clamp_req']} on"),
            Action("clamp_req_off", m_write("clamp_req", False), (), f"{s['clamp_req']} off"),
            Action("unclamp_req", m_write("unclamp_req", True),
                   (f"grasp_sensed.{c.unload_gripper}",), f"{s['unclamp_req']} on"),
            Action("unclamp_req_off", m_write("unclamp_req", False), (),
                   f"{s['unclamp_req']} off"),
            Action("next_machine", self._next_machine, (), "serve the next machine in turn"),
            Action("count.pick", self._count_pick, ()),
            Action("count.load", self._count("loads"), ()),
            Action("count.unload", self._count_unload, ()),
            Action("count.place", self._count_place, ()),
        ]
        for g in c.grippers:
            acts.append(Action(f"close.{g}", write(f"{c.robot}.{g}.close", True),
                               ("robot_done",), f"{c.robot}.{g}.close on"))
            acts.append(Action(f"open.{g}", write(f"{c.robot}.{g}.close", False),
                               ("robot_done",), f"{c.robot}.{g}.close off"))
        return {a.name: a for a in acts}

    def _job_load(self, image: SignalImage) -> None:
        self.faults.on_load_start()
        machines = self.config.all_machines
        self.jobs.start(image, machine_job("load", machines[self.target], len(machines)))

    def _next_machine(self, image: SignalImage) -> None:
        machines = self.config.all_machines
        self.target = (self.target + 1) % len(machines)
        self._m = self._machine_sig[self.target]
        image[self.target_signal] = machines[self.target]

    def serve(self, k: int, image: SignalImage | None = None) -> None:
        """Make machine `k` (its index in `config.all_machines`) the target; with `image`, mirror
        it in `<cell>.target_machine` (a cell of one machine has no such signal)."""
        machines = self.config.all_machines
        self.target = k
        self._m = self._machine_sig[k]
        if image is not None and len(machines) > 1:
            image[self.target_signal] = machines[k]

    def _count_unload(self, image: SignalImage) -> None:
        self.faults.on_unload(self.target)
        self.unloads += 1
        image[self.count_signals["unloads"]] = self.unloads

    def _job_place(self, image: SignalImage) -> None:
        self._slot_in_use = self.pallet.next_slot
        self.jobs.start(image, f"place.{self._slot_in_use}")

    def _job_place_retract(self, image: SignalImage) -> None:
        self.jobs.start(image, f"place_retract.{self._slot_in_use}")

    def _count(self, what: str) -> Callable[[SignalImage], None]:
        sig = self.count_signals[what]

        def do(img: SignalImage) -> None:
            n = getattr(self, what) + 1
            setattr(self, what, n)
            img[sig] = n
        return do

    def _count_pick(self, image: SignalImage) -> None:
        self.faults.on_pick()
        self.picks += 1
        image[self.count_signals["picks"]] = self.picks
        image[self._sig["parts_taken"]] = image[self._sig["parts_taken"]] + 1

    def _count_place(self, image: SignalImage) -> None:
        self.pallet.placed()
        self.places += 1
        image[self.count_signals["places"]] = self.places
