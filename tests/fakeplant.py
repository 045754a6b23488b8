"""A fake plant made of signals, with simple timing, to test the controllers without MuJoCo.

Robot jobs take fixed times; the gripper takes `gripper_s` to open or close and senses a grasp
only if a part is where the gripper is; the door travels in `door_s`, the clamp in `clamp_s`; the
spindle runs down in `spindle_stop_s`; parts arrive on the conveyor by a schedule and reach the
pick position after `travel_s` of belt running (the next one `index_s` after the pick); the pallet
slots fill on release; a swap takes `swap_s`. The plant records every physical violation (door
closing on the robot, spindle on with the door open, a part dropped, ...) in `violations`.

Faults: `r1.stop` holds the running job (its clock stops); `miss_grasps` closes find no part
(a part askew); `drop(g)` makes gripper g lose its part (air loss: the part is in `dropped`);
`jammed` stops the belt from moving parts while `cv1.run` is on.

`FakeSafety` fakes the safety devices (light curtain, floor mat, gate, e-stop, reset button, the
SSM scanner, the drives' power) as plain state a test sets: a person on the mat, a beam broken,
the gate open, the e-stop pressed, a reset held, an operator distance; it counts the power cuts
the safety controller commands.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from cell.io_decl import (conveyor_signals, drive_power_signals, estop_signals, floor_mat_signals,
                          gate_signals, gripper_signals, light_curtain_signals, machine_signals,
                          pallet_signals, reset_button_signals, robot_signals,
                          safety_scanner_signals)
from cell.signals import SignalImage
from controllers.cell_controller import CellConfig
from controllers.sequences import required_jobs

JOB_TIMES_S: dict[str, float] = {
    "home": 1.0, "pick": 1.2, "pick_retract": 0.5, "wait_machine": 1.0, "load": 1.5,
    "load_retract": 0.6, "unload": 0.8, "unload_retract": 0.6, "place": 1.5,
    "place_retract": 0.5,
}


@dataclass
class FakeTimes:
    """Durations of the fake plant (s)."""

    jobs: dict[str, float] = field(default_factory=lambda: dict(JOB_TIMES_S))
    gripper_s: float = 0.2
    door_s: float = 1.0
    clamp_s: float = 0.2
    spindle_stop_s: float = 0.3
    travel_s: float = 2.0
    index_s: float = 0.3
    swap_s: float = 5.0


@dataclass
class Part:
    """A part: its id and whether it has been machined."""

    pid: int
    finished: bool = False
    machined_s: float = 0.0
    progress: float = 0.0  # 0..1 along the conveyor to the pick position


@dataclass
class _Gripper:
    closed_cmd: bool = False
    is_open: bool = True
    grasp: bool = False
    moving_until: float = -1.0
    holding: Part | None = None


class FakePlant:
    """The plant side of the signal image for one robot-centred cell (see module docstring)."""

    def __init__(self, cfg: CellConfig, times: FakeTimes, arrivals: list[float],
                 machining_time_s: float) -> None:
        self.cfg = cfg
        self.times = times
        self.arrivals = sorted(arrivals)
        self.machining_time_s = machining_time_s
        self.violations: list[str] = []
        self.jobs = set(required_jobs(cfg.variant, cfg.n_slots))
        self.next_arrival = 0
        self.queue: list[Part] = []
        self.at_pick: Part | None = None
        self.fixture: Part | None = None
        self.slots: list[Part | None] = [None] * cfg.n_slots
        self.pallet_present = True
        self.swap_until = -1.0
        self.pallets_done: list[list[Part]] = []
        self.door = 1.0  # 1 open, 0 closed
        self.clamp = 0.0  # 1 closed
        self.spindle_until = -1.0
        self.job = ""
        self.busy = False
        self.done = False
        self.job_end = 0.0
        self.location = "home"
        self.inside = False
        self.grippers = {g: _Gripper() for g in cfg.grippers}
        self._last_start = False
        self._last_swap = False
        self._t = 0.0
        self.miss_grasps = 0
        self.jammed = False
        self.dropped: list[Part] = []
        self.stopped_s = 0.0

    # --- signals -----------------------------------------------------------------------------
    def declare(self, img: SignalImage) -> None:
        """Declare every plant and robot-interface signal from the device types' declarations
        (cell.io_decl, the same the real plant's blocks use), then write the fake's starting
        state into its inputs (door and clamp open, pallet in place, grippers open)."""
        c = self.cfg
        r, m, cv, pal = c.robot, c.machine, c.conveyor, c.pallet
        decls = (robot_signals(r, (m,)) + conveyor_signals(cv) + machine_signals(m)
                 + pallet_signals(pal, c.n_slots))
        for g in c.grippers:
            decls += gripper_signals(r, g)
        for sig in decls:
            img.declare(sig.name, sig.kind, sig.initial, sig.doc)
        for name in (f"{m}.door_open", f"{m}.clamp_open", f"{pal}.present",
                     *(f"{r}.{g}.open" for g in c.grippers)):
            img[name] = True

    # --- physics -----------------------------------------------------------------------------
    def step(self, t: float, img: SignalImage) -> None:
        """Advance the plant to time `t` from the outputs of the last scan, write the inputs."""
        dt = t - self._t
        self._t = t
        c, tm = self.cfg, self.times
        r, m, cv, pal = c.robot, c.machine, c.conveyor, c.pallet
        self._robot(t, img, dt)
        for g, grip in self.grippers.items():
            self._gripper(t, g, grip, bool(img[f"{r}.{g}.close"]))
        # machine: door, clamp, spindle
        door_cmd, clamp_cmd = bool(img[f"{m}.door_cmd"]), bool(img[f"{m}.clamp_cmd"])
        self.door = _toward(self.door, 1.0 if door_cmd else 0.0, dt / tm.door_s)
        if self.door < 1.0 and self.inside:
            self._violate(t, "door not fully open with the robot in the machine")
        self.clamp = _toward(self.clamp, 1.0 if clamp_cmd else 0.0, dt / tm.clamp_s)
        if img[f"{m}.spindle_cmd"]:
            self.spindle_until = t + tm.spindle_stop_s
            if self.door > 0.0:
                self._violate(t, "spindle on with the door not closed")
        spinning = t < self.spindle_until
        if spinning and self.fixture is not None:
            if self.clamp < 1.0:
                self._violate(t, "spindle running with the part not clamped")
            self.fixture.machined_s += dt
            if self.fixture.machined_s >= self.machining_time_s - 1e-9:
                self.fixture.finished = True
        # conveyor
        while self.next_arrival < len(self.arrivals) and self.arrivals[self.next_arrival] <= t:
            self.queue.append(Part(self.next_arrival))
            self.next_arrival += 1
        if img[f"{cv}.run"] and not self.jammed and self.queue and self.at_pick is None:
            head = self.queue[0]
            head.progress += dt / tm.travel_s
            if head.progress >= 1.0 - 1e-9:
                self.at_pick = self.queue.pop(0)
        # pallet
        swap = bool(img[f"{pal}.swap"])
        if swap and not self._last_swap and self.pallet_present:
            self.pallets_done.append([p for p in self.slots if p is not None])
            self.slots = [None] * c.n_slots
            self.pallet_present = False
            self.swap_until = t + tm.swap_s
        self._last_swap = swap
        if not self.pallet_present and t >= self.swap_until - 1e-9:
            self.pallet_present = True
        # inputs
        img[f"{r}.busy"] = self.busy
        img[f"{r}.done"] = self.done
        img[f"{r}.at_home"] = self.location == "home" and not self.busy
        img[f"{r}.in_zone.{m}"] = self.inside
        for g, grip in self.grippers.items():
            img[f"{r}.{g}.grasp_ok"] = grip.grasp
            img[f"{r}.{g}.open"] = grip.is_open
        img[f"{cv}.part_present"] = self.at_pick is not None
        img[f"{m}.door_open"] = self.door >= 1.0
        img[f"{m}.door_closed"] = self.door <= 0.0
        img[f"{m}.clamp_closed"] = self.clamp >= 1.0
        img[f"{m}.clamp_open"] = self.clamp <= 0.0
        img[f"{m}.part_present"] = self.fixture is not None
        img[f"{m}.spindle_running"] = spinning
        img[f"{pal}.present"] = self.pallet_present
        for k, p in enumerate(self.slots):
            img[f"{pal}.slot{k}"] = self.pallet_present and p is not None

    def drop(self, g: str) -> Part | None:
        """Gripper `g` loses the part it holds (air loss); the part is out of the cell."""
        grip = self.grippers[g]
        p = grip.holding
        if p is not None:
            self.dropped.append(p)
            if p is self.fixture:
                self.fixture = None
        grip.holding = None
        grip.grasp = False
        return p

    def _robot(self, t: float, img: SignalImage, dt: float) -> None:
        r = self.cfg.robot
        if self.busy and img[f"{r}.stop"]:
            self.job_end += dt  # protective stop: the job holds
            self.stopped_s += dt
        start = bool(img[f"{r}.start"])
        if start and not self._last_start:
            job = str(img[f"{r}.job"])
            if self.busy:
                self._violate(t, f"job {job} started while busy")
            if job not in self.jobs:
                self._violate(t, f"unknown job {job}")
            # The fake has one machine: its jobs (`load.mc1`) are tracked by their base name.
            job = job.removesuffix(f".{self.cfg.machine}")
            for g, grip in self.grippers.items():
                if t < grip.moving_until:
                    self._violate(t, f"robot moves while gripper {g} actuates")
            if job in ("load", "unload"):
                if self.door < 1.0:
                    self._violate(t, f"job {job} into the machine with the door not open")
                self.inside = True
            self._leave_station(t, job)
            self.job, self.busy, self.done = job, True, False
            self.job_end = t + self.times.jobs[job.split(".")[0]]
        self._last_start = start
        if self.busy and t >= self.job_end - 1e-9:
            self.busy, self.done = False, True
            self.location = self.job
            if self.job in ("load_retract", "unload_retract"):
                self.inside = False
            if self.job == "load":
                grip = self.grippers["gA"]
                if grip.holding is not None:
                    if self.fixture is not None:
                        self._violate(t, "loaded into an occupied fixture")
                    self.fixture = grip.holding

    def _leave_station(self, t: float, job: str) -> None:
        """A job starting moves the robot away: what its grippers hold comes with it."""
        for g, grip in self.grippers.items():
            p = grip.holding
            if p is None:
                continue
            if p is self.at_pick:
                self.at_pick = None
                if self.queue and self.queue[0].progress >= 1.0 - 1e-9:
                    self.queue[0].progress = 1.0 - self.times.index_s / self.times.travel_s
            if p is self.fixture and job != "load":
                if self.clamp > 0.0:
                    self._violate(t, f"part pulled out of the clamp by gripper {g}")
                self.fixture = None

    def _station_part(self, g: str) -> Part | None:
        loc = self.location
        if self.busy:
            return None
        if loc == "pick" and g == "gA":
            return self.at_pick
        if loc == "unload" and g == self.cfg.unload_gripper:
            return self.fixture
        return None

    def _gripper(self, t: float, g: str, grip: _Gripper, close: bool) -> None:
        if close != grip.closed_cmd:
            grip.closed_cmd = close
            grip.moving_until = t + self.times.gripper_s
            grip.is_open = False
            grip.grasp = False
            if self.busy:
                self._violate(t, f"gripper {g} actuated while the robot moves")
            if not close and grip.holding is not None:
                self._release(t, g, grip)
        if t >= grip.moving_until - 1e-9 and grip.moving_until >= 0.0:
            grip.moving_until = -1.0
            if grip.closed_cmd and self.miss_grasps > 0 and self._station_part(g) is not None:
                self.miss_grasps -= 1  # closes beside the part: nothing sensed
            elif grip.closed_cmd:
                grip.holding = self._station_part(g)
                grip.grasp = grip.holding is not None
            else:
                grip.is_open = True

    def _release(self, t: float, g: str, grip: _Gripper) -> None:
        p, loc = grip.holding, self.location
        grip.holding = None
        assert p is not None
        if loc == "load" and g == "gA" and self.fixture is p:
            return
        if loc.startswith("place.") and g == self.cfg.unload_gripper:
            k = int(loc.split(".")[1])
            if not self.pallet_present:
                self._violate(t, f"part released over slot {k} with no pallet")
            elif self.slots[k] is not None:
                self._violate(t, f"part released onto occupied slot {k}")
            elif not p.finished:
                self._violate(t, f"raw part {p.pid} placed on the pallet")
            else:
                self.slots[k] = p
            return
        self._violate(t, f"part {p.pid} dropped by gripper {g} at {loc}")

    def _violate(self, t: float, what: str) -> None:
        self.violations.append(f"t={t:.2f}: {what}")

    # --- accounting --------------------------------------------------------------------------
    def parts_on_pallets(self) -> int:
        """Finished parts placed on pallets (current one and swapped out)."""
        return sum(p is not None for p in self.slots) + sum(len(x) for x in self.pallets_done)

    def parts_released(self) -> int:
        """Parts that have arrived on the conveyor."""
        return self.next_arrival


def _toward(x: float, target: float, step: float) -> float:
    if x < target:
        return min(target, x + step)
    return max(target, x - step)


@dataclass
class FakeSafety:
    """The safety devices as signals (see the module docstring); `ssm`: with the scanner."""

    ssm: bool = False
    curtain_broken: bool = False
    on_mat: bool = False
    gate_open: bool = False
    estop_pressed: bool = False
    reset_held: bool = False
    operator_distance_m: float = 1.0e9
    power_on: bool = True
    power_cuts: int = 0

    def declare(self, img: SignalImage) -> None:
        """Declare the safety devices' signals from their declarations (cell.io_decl)."""
        decls = (light_curtain_signals() + floor_mat_signals() + gate_signals() + estop_signals()
                 + reset_button_signals() + (safety_scanner_signals() if self.ssm else ())
                 + drive_power_signals())
        for sig in decls:
            img.declare(sig.name, sig.kind, sig.initial, sig.doc)

    def step(self, t: float, img: SignalImage) -> None:
        """Take the drives' power from the last scan's outputs, write the devices' inputs."""
        power = bool(img["safety.power_on"])
        self.power_cuts += self.power_on and not power
        self.power_on = power
        img["safety.curtain_clear"] = not self.curtain_broken
        img["safety.mat_pressed"] = self.on_mat
        img["safety.gate_closed"] = not self.gate_open
        img["safety.estop_ok"] = not self.estop_pressed
        img["safety.reset"] = self.reset_held
        if self.ssm:
            img["safety.operator_distance_m"] = self.operator_distance_m
