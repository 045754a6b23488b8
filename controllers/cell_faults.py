"""Fault detection of the cell controller: wait timeouts, plausibility checks, lost grasps.

Runs inside `CellController.scan`, before and after its sequence step, on the signal image only:
- every interlock the sequence waits at has a timeout; a wait longer than that raises the alarm
  `<interlock>_timeout` (e.g. `alarm.raw_part_present_timeout`), cleared when the wait ends. The
  clock pauses while the robot is stopped (`r1.stop`) or another fault alarm explains the wait,
  so one cause raises one alarm (alarm flood suppression, as in ISA-18.2);
- plausibility checks compare sensors with what the cell did (each true for `debounce_s` before
  it alarms): the photo-eye still sees a part after the robot lifted it although the belt has
  not run since (`pick_eye_stuck`); both clamp switches on (`clamp_switches_both_on`); clamp
  closed with no part in the fixture (`clamp_closed_without_part`); a part sensed in the fixture
  after the robot took it out (`fixture_part_after_unload`). A stuck photo-eye also blocks the
  next pick (condition `pick_plausible`), so the robot never grasps at a phantom part;
- a grasp lost while carrying (grasp sensed after closing, then lost outside the fixture) sends
  the event `part_dropped` (see `controllers.sequences` for the recovery);
- the machine's fault (`mc1.alarm`) and the robot's (`r1.fault`) are mirrored as alarms. With
  several machines the machine alarms and clamp checks cover each (the detail names it), and
  `fixture_part_after_unload` watches the machine unloaded last.
A fault is reset by a rising edge of `safety.reset` when that signal exists, else automatically
`auto_recover_s` after the fault state was entered.
"""

from __future__ import annotations

from collections.abc import Callable
from cell.signals import SignalImage
from controllers.alarms import Alarms
from controllers.fault_config import FaultConfig
from controllers.job_handshake import JobHandshake
from controllers.sequences import DROP_EVENT, FAULT_STATE_NAMES, machine_job
from controllers.statemachine import Action, Condition, StateMachine

# Recovery back-outs: the robot leaves the station a job ended at by that job's retract.
RETRACT_OF: dict[str, str] = {"pick": "pick_retract", "load": "load_retract",
                              "unload": "unload_retract"}

PRIMARY_ALARMS: dict[str, str] = {
    "part_dropped": "part lost in transfer: protective stop until reset",
    "grasp_failed": "no part sensed after closing the gripper, every retry used",
    "machine_fault": "the machine is in fault (lamp red)",
    "machine_timeout": "the machine waited too long at one of its own interlocks",
    "robot_fault": "the robot controller stopped on a fault",
    "pick_eye_stuck": "photo-eye on after the part was lifted, belt not run since",
    "clamp_switches_both_on": "clamp open and clamp closed switches both on",
    "clamp_closed_without_part": "clamp closed switch on with no part in the fixture",
    "fixture_part_after_unload": "part sensed in the fixture after the robot unloaded it",
}

_MACHINE_SIDE = ("machine_ready", "cycle_complete", "cycle_acknowledged", "fixture_empty",
                 "part_in_fixture", "part_clamped", "part_unclamped")
# The waits each alarm explains: the sequence waiting there while the alarm is on is lost time.
EXPLAINS: dict[str, tuple[str, ...]] = {
    "machine_fault": _MACHINE_SIDE, "machine_timeout": _MACHINE_SIDE,
    "robot_fault": ("robot_ready", "robot_done"),
    "pick_eye_stuck": ("pick_plausible", "raw_part_present"),
    "clamp_switches_both_on": _MACHINE_SIDE, "clamp_closed_without_part": _MACHINE_SIDE,
    "fixture_part_after_unload": _MACHINE_SIDE,
}


class FaultSupervisor:
    """Alarms, timeouts, plausibility and drop detection for one `CellController`."""

    def __init__(self, robot: str, machines: tuple[str, ...], conveyor: str,
                 grippers: tuple[str, ...], variant: str, cfg: FaultConfig, jobs: JobHandshake,
                 interlocks: tuple[str, ...], alarm_prefix: str = "alarm") -> None:
        self.cfg = cfg
        self.jobs = jobs
        self.grippers = grippers
        self.sm: StateMachine | None = None
        self.machines = tuple(machines)
        self.sig = {"stop": f"{robot}.stop", "robot_fault": f"{robot}.fault",
                    "robot_reason": f"{robot}.fault_reason",
                    "eye": f"{conveyor}.part_present", "run": f"{conveyor}.run"}
        # Each machine's signals; `_unload_at`: the machine unloaded last (its fixture is empty).
        # (alarm, wait alarm, part present, clamp open, clamp closed) of each machine
        self.machine_sig = tuple((f"{m}.alarm", f"{m}.wait_alarm", f"{m}.part_present",
                                  f"{m}.clamp_open", f"{m}.clamp_closed") for m in self.machines)
        self._unload_at = 0
        self._unload_retract = tuple(machine_job("unload_retract", m, len(machines))
                                     for m in machines)
        self.close_sig = {g: f"{robot}.{g}.close" for g in grippers}
        self.grasp_sig = {g: f"{robot}.{g}.grasp_ok" for g in grippers}
        self.open_sig = {g: f"{robot}.{g}.open" for g in grippers}
        # Grippers whose part sits in the fixture in a state: a lost grasp there is no drop.
        load_g, unload_g = "gA", ("gB" if variant == "double" else "gA")
        self.seated: dict[str, frozenset[str]] = {g: frozenset() for g in grippers}
        self.seated[load_g] = self.seated[load_g] | {"clamping", "releasing_in_fixture"}
        self.seated[unload_g] = self.seated[unload_g] | {"grasping_finished", "unclamping"}
        self.timeout_of = {n: cfg.timeout_s(n) for n in interlocks}
        names = dict(PRIMARY_ALARMS)
        names.update({f"{n}_timeout": f"waited longer than {s:g} s at interlock {n}"
                      for n, s in self.timeout_of.items() if s is not None})
        self.alarms = Alarms(names, alarm_prefix)
        self.retries = 0
        self.retries_total = 0
        self.drops = 0
        self.lost: list[str] = []
        self.drop_job = ""
        self.stop_active = False
        # (t_start, t_end or None while open, cause): `episodes` in a fault-recovery state;
        # `halted` recovering or waiting at an interlock an active alarm explains (`EXPLAINS`,
        # or the interlock's own timeout): the time production lost to faults.
        self.episodes: list[tuple[float, float | None, str]] = []
        self.halted: list[tuple[float, float | None, str]] = []
        self._latched = {g: False for g in grippers}
        self._belt_ran = True
        self._picks = 0
        self._unloaded = False
        self._since: dict[str, float | None] = {}
        self._reset_seen = False
        self._reset_last = False
        self._has_reset: bool | None = None
        self._wait: str | None = None
        self._paused_s = 0.0
        self._t_last = 0.0

    # --- wiring ------------------------------------------------------------------------------
    def declare(self, image: SignalImage) -> None:
        """Declare the alarm signals and the machine's fault output this supervisor reads."""
        self.alarms.declare(image)
        image.declare(self.stop_request_sig, "INT", False,
                      "the cell asks for a protective stop (the safety controller ORs it in)")

    def signals(self) -> tuple[str, ...]:
        """Every signal read or written (safety.reset / safety.state only if present)."""
        machines = tuple(n for sig in self.machine_sig for n in sig)
        return (*self.sig.values(), *machines, *self.alarms.signals())

    def conditions(self) -> list[Condition]:
        """Conditions the fault transitions of the sequence tables use."""
        cfg = self.cfg

        def missed(g: str) -> Callable[[SignalImage], bool]:
            return lambda img: (img[self.grasp_sig[g]] is False and self._sm.time_in_state(img.t)
                                >= cfg.grasp_timeout_s)

        eye = self.sig["eye"]
        conds = [
            Condition("grasp_retry_left", lambda img: self.retries < cfg.grasp_retries,
                      f"fewer than {cfg.grasp_retries} grasp retries used", interlock=False),
            Condition("no_grasp_retry_left", lambda img: self.retries >= cfg.grasp_retries,
                      "every grasp retry used", interlock=False),
            Condition("fault_reset", self._fault_reset,
                      f"{cfg.reset_signal} pressed, or {cfg.auto_recover_s:g} s without it",
                      interlock=False),
            Condition("station_retract_needed", lambda img: bool(self.retract_job()),
                      "the interrupted job ended at a station (fixture, slot, pick)",
                      interlock=False),
            Condition("no_station_retract", lambda img: not self.retract_job(),
                      "the interrupted job ended clear of every station", interlock=False),
            Condition("lost_gripper_open",
                      lambda img: all(img[self.open_sig[g]] is True for g in self.lost),
                      "the gripper that lost its part is at its open limit", "busy"),
            Condition("pick_plausible", lambda img: not (img[eye] is True and self._stuck_eye()),
                      f"{eye} is plausible: the belt ran since the last pick", "starved"),
        ]
        conds += [Condition(f"grasp_missed.{g}", missed(g),
                            f"{self.grasp_sig[g]} off {cfg.grasp_timeout_s:g} s after closing",
                            interlock=False) for g in self.grippers]
        return conds

    def actions(self) -> list[Action]:
        """Actions of the fault transitions."""
        def alarm(name: str, on: bool) -> Callable[[SignalImage], None]:
            def do(img: SignalImage) -> None:
                if on:
                    self.alarms.raise_(img, img.t, name, self._detail(name, img))
                else:
                    self.alarms.clear(img, img.t, name)
                    if name == "grasp_failed":
                        self.retries = 0  # a reset gives the grasp its retries again
            return do

        acts = [Action("stop_on", self._stop_on, (), f"{self.sig['stop']} on (protective stop)"),
                Action("stop_off", self._stop_off, (), f"{self.sig['stop']} off"),
                Action("count.retry", self._count_retry, ()),
                Action("open.lost", self._open_lost, ("robot_done",),
                       "open the gripper that lost its part"),
                Action("job.drop_retract", self._job_retract, ("robot_ready",),
                       "back out of the station the interrupted job ended at")]
        for name in ("grasp_failed", "part_dropped"):
            sig = self.alarms.signal(name)
            acts.append(Action(f"alarm_on.{name}", alarm(name, True), (), f"{sig} on"))
            acts.append(Action(f"alarm_off.{name}", alarm(name, False), (), f"{sig} off"))
        return acts

    @property
    def _sm(self) -> StateMachine:
        assert self.sm is not None, "FaultSupervisor.sm is set by the cell controller"
        return self.sm

    # --- events from the sequence ------------------------------------------------------------
    def on_pick(self) -> None:
        """A part was taken from the conveyor (grasp sensed)."""
        self.retries = 0
        self._picks += 1
        self._belt_ran = False

    def on_unload(self, machine: int = 0) -> None:
        """The robot holds the finished part and takes it out of machine `machine`'s fixture."""
        self._unloaded = True
        self._unload_at = machine

    def on_load_start(self) -> None:
        """A part is being put into the fixture."""
        self._unloaded = False

    def retract_job(self) -> str:
        """The job that backs the robot out of where the interrupted job ended ('' for none)."""
        job = self.drop_job
        if job.startswith("place."):
            return "place_retract." + job.split(".", 1)[1]
        base, dot, machine = job.partition(".")   # `load.mc2` with several machines
        retract = RETRACT_OF.get(base, "")
        return f"{retract}.{machine}" if retract and dot else retract

    # --- scan --------------------------------------------------------------------------------
    def before(self, t: float, image: SignalImage) -> str | None:
        """Before the sequence step: reset edge, lost grasps; the event to send, if any."""
        sm = self._sm
        if self._has_reset is None:
            self._has_reset = self.cfg.reset_signal in image
        if self._has_reset:
            reset = image[self.cfg.reset_signal] is True
            if reset and not self._reset_last and sm.state in FAULT_STATE_NAMES:
                self._reset_seen = True
            self._reset_last = reset
        if image[self.sig["run"]] is True:
            self._belt_ran = True
        lost = []
        for g in self.grippers:
            if image[self.close_sig[g]] is not True:
                self._latched[g] = False
            elif image[self.grasp_sig[g]] is True:
                self._latched[g] = True
            elif self._latched[g] and sm.state not in self.seated[g]:
                lost.append(g)
        if lost and sm.state not in FAULT_STATE_NAMES:
            self.lost = lost
            self.drop_job = self.jobs.job
            self.drops += 1
            for g in lost:
                self._latched[g] = False
            return DROP_EVENT
        return None

    def after(self, t: float, image: SignalImage) -> None:
        """After the sequence step: stop output, alarms, plausibility, timeouts, episodes."""
        sm, s, a = self._sm, self.sig, self.alarms
        dt = max(0.0, t - self._t_last)
        self._t_last = t
        if self.stop_active:
            image[s["stop"]] = True  # over the safety controller's False of this scan
        self._machine_alarms(image, t)
        if image[s["robot_fault"]] is True:
            a.raise_(image, t, "robot_fault", str(image[s["robot_reason"]]))
        else:
            a.clear(image, t, "robot_fault")
        eye = image[s["eye"]] is True
        self._check(image, t, "pick_eye_stuck", eye and self._stuck_eye()
                    and self._job_over("pick_retract", image))
        self._machine_checks(image, t)
        self._timeouts(image, t, sm, dt)
        in_fault = sm.state in FAULT_STATE_NAMES
        _track(self.episodes, in_fault, t, sm.state)
        w = sm.waiting_for
        causes = ([n for n in a.active_names() if self._explains(n, w)]
                  if w is not None and a.active() else [])
        _track(self.halted, in_fault or bool(causes), t, ",".join(causes) or sm.state)
        if not in_fault:
            self._reset_seen = False

    # --- the machines ------------------------------------------------------------------------
    def _machine_alarms(self, image: SignalImage, t: float) -> None:
        """`machine_fault` / `machine_timeout` follow any machine's inputs (detail: which)."""
        a = self.alarms
        faulted = waiting = False
        for alarm, wait, _, _, _ in self.machine_sig:
            faulted = faulted or image[alarm] is True
            waiting = waiting or image[wait] != ""
        if faulted:   # the detail text is built only while the alarm is on
            named = ", ".join(m for m, sig in zip(self.machines, self.machine_sig)
                              if image[sig[0]] is True)
            a.raise_(image, t, "machine_fault", f"{named}: machine fault input on"
                     if len(self.machines) > 1 else "machine fault input on")
        else:
            a.clear(image, t, "machine_fault")
        if waiting:
            a.raise_(image, t, "machine_timeout", "; ".join(
                f"{sig[1]}: {image[sig[1]]}" for sig in self.machine_sig if image[sig[1]] != ""))
        else:
            a.clear(image, t, "machine_timeout")

    def _machine_checks(self, image: SignalImage, t: float) -> None:
        """The clamp checks over every machine; the fixture check at the machine unloaded last."""
        both = without = False
        for _, _, part, cl_open, cl_closed in self.machine_sig:
            closed = image[cl_closed] is True
            both = both or (closed and image[cl_open] is True)
            without = without or (closed and image[part] is not True)
        self._check(image, t, "clamp_switches_both_on", both)
        self._check(image, t, "clamp_closed_without_part", without)
        k = self._unload_at
        self._check(image, t, "fixture_part_after_unload",
                    image[self.machine_sig[k][2]] is True and self._unloaded
                    and self._job_over(self._unload_retract[k], image))

    # --- helpers -----------------------------------------------------------------------------
    def _timeouts(self, image: SignalImage, t: float, sm: StateMachine, dt: float) -> None:
        w = sm.waiting_for
        if w != self._wait:
            if self._wait is not None and self.timeout_of.get(self._wait) is not None:
                self.alarms.clear(image, t, f"{self._wait}_timeout")
            self._wait, self._paused_s = w, 0.0
        if w is None:
            return
        limit = self.timeout_of.get(w)
        if limit is None:
            return
        primary = self.alarms.active() and any(self.alarms.active(n) for n in PRIMARY_ALARMS)
        if primary or image[self.sig["stop"]] is True or sm.state in FAULT_STATE_NAMES:
            self._paused_s += dt
        elif sm.time_waiting(t) - self._paused_s >= limit:
            self.alarms.raise_(image, t, f"{w}_timeout",
                               f"{sm.state}: waited {limit:g} s at {w}")

    @staticmethod
    def _explains(alarm: str, wait: str) -> bool:
        return alarm == f"{wait}_timeout" or wait in EXPLAINS.get(alarm, ())

    def _check(self, image: SignalImage, t: float, name: str, bad: bool) -> None:
        """A plausibility check: alarm when `bad` has held `debounce_s`, clear when it ends."""
        if not bad:
            self._since[name] = None
            self.alarms.clear(image, t, name)
            return
        t0 = self._since.get(name)
        if t0 is None:
            self._since[name] = t0 = t
        if t - t0 >= self.cfg.debounce_s - 1e-9:
            self.alarms.raise_(image, t, name, self._detail(name, image))

    def _stuck_eye(self) -> bool:
        return self._picks > 0 and not self._belt_ran

    def _job_over(self, job: str, image: SignalImage) -> bool:
        """The robot job `job` is no longer running (done, or another job started since)."""
        return not (self.jobs.job == job and not self.jobs.done(image))

    def _fault_reset(self, image: SignalImage) -> bool:
        if self._has_reset:
            return self._reset_seen
        return self._sm.time_in_state(image.t) >= self.cfg.auto_recover_s

    def _detail(self, name: str, image: SignalImage) -> str:
        if name == "part_dropped":
            return (f"grasp lost by {', '.join(self.lost)} during job {self.drop_job!r} "
                    f"({self._sm.state})")
        if name == "grasp_failed":
            return f"no grasp after {self.retries} retries"
        if name == "pick_eye_stuck":
            return f"{self.sig['eye']} on, {self.sig['run']} off since pick {self._picks}"
        return self.alarms.docs[name]

    @property
    def stop_request_sig(self) -> str:
        """The cell's stop request: the safety controller, which owns `<robot>.stop`, ORs it in."""
        return f"{self.sig['stop']}_request"

    def _stop_on(self, image: SignalImage) -> None:
        self.stop_active = True
        image[self.stop_request_sig] = True
        if self.cfg.safety_state_signal not in image:   # no safety controller: stop directly
            image[self.sig["stop"]] = True

    def _stop_off(self, image: SignalImage) -> None:
        self.stop_active = False
        image[self.stop_request_sig] = False
        if self.cfg.safety_state_signal not in image:
            image[self.sig["stop"]] = False

    def _count_retry(self, image: SignalImage) -> None:
        self.retries += 1
        self.retries_total += 1

    def _open_lost(self, image: SignalImage) -> None:
        for g in self.lost:
            image[self.close_sig[g]] = False

    def _job_retract(self, image: SignalImage) -> None:
        self.jobs.start(image, self.retract_job())


def _track(spans: list[tuple[float, float | None, str]], on: bool, t: float, cause: str) -> None:
    """Open an interval at `t` when `on` starts, close it when `on` ends."""
    open_ = bool(spans) and spans[-1][1] is None
    if on and not open_:
        spans.append((t, None, cause))
    elif not on and open_:
        t0, _, c = spans[-1]
        spans[-1] = (t0, t, c)
