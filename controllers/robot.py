"""The robot job executor: runs named jobs of taught points and reports busy / done / fault.

Interface to the cell (signals prefixed by the robot's name, here r1):
  reads  r1.job (str), r1.start (rising edge starts the selected job), r1.speed_override
         (0..1), r1.reduced_speed (TCP speed <= 0.25 m/s, ISO 10218-1, and the carriage's of a
         robot on a floor track), r1.stop (controlled stop,
         IEC 60204-1 category 2: decelerate along the path and hold, power kept);
  writes r1.busy, r1.done (from job end until the next start), r1.fault, r1.fault_reason,
         r1.at_home, r1.in_zone.<zone> (flange or any TCP inside the zone's box, from FK of the
         measured joints).
`scan(t, image)` runs every PLC scan, `servo(t, q_measured) -> q_setpoint` every path-update
period. A job is planned whole at its start from the current setpoint (IK failure or singularity:
fault before any motion); during the job the path time advances at the override rate, slewed at
a bounded ramp (cell.trajectory.timescale). A move not in position within `timeout_s` of moving
time faults with "timeout". A move with interlocks (`Move.wait_for`, the rail's in a mobile cell)
is held at its start until a scan after it was reached shows them all on (controllers.robot_waits);
held longer than `timeout_s` it faults with "interlock". A start clears a fault. The controller
never touches MuJoCo.
Taught points are joint vectors (rad) or poses world_T_tcp of the job's tool; `tools` maps a tool
name to flange_T_tcp (frame n of the DH table to the tool centre point). An injected
`move_check` (the cell's payload check) may slow each planned move to keep its joint torques
within their ratings; `load_log` keeps the worst result per job and move of the jobs run.
"""

from __future__ import annotations

from typing import Any, Protocol

import numpy as np

from cell.errors import ScenarioError
from cell.io_decl import robot_signals
from cell.kinematics.dh import DHRobot
from cell.trajectory import DEFAULT_RAMP_PER_S, PathTimeScaler, validate_rate
from controllers.robot_jobs import Job, check_point, check_program
from controllers.robot_planner import LoadLog, MotionPlanner, MoveCheck, PlannedMove, PlanningError
from controllers.robot_waits import MoveInterlocks
from controllers.robot_zones import ZoneFlags, zone_boxes

# ISO 10218-1:2011, 5.6: reduced speed control, TCP speed at most 250 mm/s.
REDUCED_SPEED_MPS = 0.25
# Fraction of the reduced-speed limit that is commanded: room for servo tracking overshoot and
# for peaks between the path points at which the trajectory's TCP speed is sampled.
REDUCED_SPEED_MARGIN = 0.9
# A joint is in position (move complete) and at home within this of its setpoint, rad
# (0.06 deg: under 1 mm at the 0.95 m reach of arm6).
IN_POSITION_TOL_RAD = 0.001
# The zone flags are recomputed (FK) only when a measured joint has moved more than this since
# the last computation, rad: 1e-6 rad moves a point at 1.2 m (flange plus tool) by at most
# 6 x 1.2 um = 7 um, far below the zone boxes' resolution; a robot at rest costs no FK.
ZONE_Q_TOL_RAD = 1e-6


def _max_abs_diff(a: list[float], b: list[float]) -> float:
    """max_i |a_i - b_i| of two short lists of floats (the same IEEE operations as numpy's)."""
    return max(abs(x - y) for x, y in zip(a, b))


class SignalAccess(Protocol):
    """What the controller needs of a signal image (cell.signals.SignalImage, or a dict)."""

    def __getitem__(self, name: str) -> Any: ...

    def __setitem__(self, name: str, value: Any) -> None: ...


class RobotController:
    """Runs named jobs of one robot from the signal image; see the module docstring."""

    waits_named_by_input = True   # its interlock waits are keyed by input name (controllers.scan)

    def __init__(self, name: str, robot: DHRobot, vmax: object, amax: object,
                 points: dict[str, object], jobs: dict[str, Job],
                 tools: dict[str, object] | None = None, tcp_speed_mps: float = 1.0,
                 tcp_accel_mps2: float = 4.0, path_rate_hz: float = 250.0, home: str = "home",
                 zones: dict[str, tuple[object, object]] | None = None, timeout_s: float = 30.0,
                 in_position_tol_rad: float = IN_POSITION_TOL_RAD,
                 override_ramp_per_s: float = DEFAULT_RAMP_PER_S,
                 q_initial: object | None = None, move_check: MoveCheck | None = None) -> None:
        self.name = name
        self.robot = robot
        n = robot.n
        self.points = {k: check_point(k, v, n) for k, v in points.items()}
        self.jobs = dict(jobs)
        # flange_T_tcp per tool; without tools the robot's own tool frame is tool "gA".
        self.tools = {k: np.asarray(v, dtype=float) for k, v in (tools or {"gA": robot.tool}).items()}
        check_program(self.points, self.jobs, self.tools, home)
        self.home = home
        self.interlocks = MoveInterlocks(mv for job in self.jobs.values() for mv in job.moves)
        self.zones = zone_boxes(zones)
        if not timeout_s > 0.0:
            raise ScenarioError(f"{name}: timeout_s must be > 0, got {timeout_s!r}")
        self.timeout_s = float(timeout_s)
        self.tol = float(in_position_tol_rad)
        self.path_rate_hz = validate_rate(path_rate_hz)
        self.planner = MotionPlanner(robot, np.broadcast_to(np.asarray(vmax, float), (n,)),
                                     np.broadcast_to(np.asarray(amax, float), (n,)), self.points,
                                     self.tools, tcp_speed_mps, tcp_accel_mps2, self.path_rate_hz,
                                     move_check)
        self.load_log = LoadLog()  # worst torque load per job and move run (with a move_check)
        first_tool = next(iter(self.tools))
        self.q_home = self.planner.joint_target(home, first_tool, np.zeros(n))
        self.q_setpoint = (self.q_home.copy() if q_initial is None
                           else np.asarray(q_initial, dtype=float).copy())
        self.qd_setpoint = np.zeros(n)
        self.q_measured = self.q_setpoint.copy()
        self.scaler = PathTimeScaler(override_ramp_per_s)
        # Inputs latched at each scan.
        self.job_selected = ""
        self.start_prev = False
        self._log_mark = 0  # index into a SignalImage's change log already looked at
        self.speed_override = 1.0
        self.reduced_speed = False
        self.stop = False
        # Job state and outputs.
        self.job: Job | None = None
        self.plans: list[PlannedMove] = []
        self.move_index = 0
        self.move_elapsed_s = 0.0
        self.busy = False
        self.done = False
        self.fault = False
        self.fault_reason = ""
        self.t_last: float | None = None
        self.jobs_completed = 0
        p = name
        self._sig_in = (f"{p}.job", f"{p}.speed_override", f"{p}.reduced_speed", f"{p}.stop",
                        f"{p}.start")
        self._sig_out = (f"{p}.busy", f"{p}.done", f"{p}.fault", f"{p}.fault_reason",
                         f"{p}.at_home")
        self._sig_zone = tuple((z, f"{p}.in_zone.{z}") for z in self.zones)
        # Recompute zone and home flags when a joint moved more than this (0: on any change).
        self.status_q_tol_rad = ZONE_Q_TOL_RAD
        self._zone_flags = ZoneFlags(self.zones, robot, self.planner.tcp_points,
                                     self.planner._tcp_offsets)
        self._q_home_list = self.q_home.tolist()
        self._home_q: list[float] | None = None     # joints the cached at_home flag is for
        self._home_flag = False

    # --------------------------------------------------------------------------- signals
    def signal_declarations(self) -> list[tuple[str, str, object, str]]:
        """(name, kind, initial, doc) of every signal the controller reads or writes: the robot's
        job interface as declared once for the device type (cell.io_decl.robot_signals)."""
        return [tuple(sig) for sig in robot_signals(self.name, tuple(self.zones))]

    def signals(self) -> tuple[str, ...]:
        """Names of every signal the controller reads or writes (checked against the image): its
        own and the inputs its moves wait for (declared by their devices)."""
        return tuple(name for name, *_ in self.signal_declarations()) + self.interlocks.signals

    def declare(self, image: object) -> None:
        """Declare the controller's signals in a SignalImage."""
        for name, kind, initial, doc in self.signal_declarations():
            image.declare(name, kind, initial, doc)  # type: ignore[attr-defined]

    def scan(self, t: float, image: SignalAccess) -> None:
        """One PLC scan: read the robot's inputs, act on a start edge, write its outputs."""
        s_job, s_override, s_reduced, s_stop, s_start = self._sig_in
        self.job_selected = str(image[s_job])
        self.speed_override = min(1.0, max(0.0, float(image[s_override])))
        self.reduced_speed = bool(image[s_reduced])
        self.stop = bool(image[s_stop])
        if self.interlocks.signals:
            self.interlocks.read(image)
        start = bool(image[s_start])
        if self._fell_since_last_scan(image):
            self.start_prev = False  # dropped and raised again between two scans: a new edge
        edge = start and not self.start_prev
        self.start_prev = start
        if edge and not self.busy and not self.plans:  # not while braking after a fault
            # The acknowledgement, visible in the change log even if the job ends at once.
            image[self._sig_out[0]] = True
            image[self._sig_out[1]] = False
            self.start_job(self.job_selected)
        self._write_outputs(image)

    def _fell_since_last_scan(self, image: SignalAccess) -> bool:
        """Whether the change log of a SignalImage shows `start` written False since the last scan."""
        changes = getattr(image, "changes", None)
        if changes is None:
            return False
        n = len(changes)
        if n == self._log_mark:
            return False
        start_sig = self._sig_in[4]
        fell = any(rec[1] == start_sig and not rec[2] for rec in changes[self._log_mark:n])
        self._log_mark = n
        return fell

    def _write_outputs(self, image: SignalAccess) -> None:
        s_busy, s_done, s_fault, s_reason, s_home = self._sig_out
        image[s_busy] = self.busy
        image[s_done] = self.done
        image[s_fault] = self.fault
        image[s_reason] = self.fault_reason
        image[s_home] = self.at_home()
        if self._sig_zone:
            flags = self.in_zones()
            for zone, sig in self._sig_zone:
                image[sig] = flags[zone]

    # --------------------------------------------------------------------------- jobs
    def start_job(self, job_name: str) -> None:
        """Plan and start a job from the current setpoint, or fault with the reason."""
        self.done = False
        self.fault = False
        self.fault_reason = ""
        job = self.jobs.get(job_name)
        if job is None:
            known = ", ".join(sorted(self.jobs)) or "none"
            self._set_fault(f"unknown job {job_name!r}; jobs: {known}")
            return
        try:
            self.plans = self.planner.plan_job(job, self.q_setpoint)
        except PlanningError as exc:
            self._set_fault(str(exc))
            return
        self.load_log.note(job, self.plans)
        self.job = job
        self.move_index = 0
        self.busy = True
        self._begin_move()

    def _begin_move(self) -> None:
        self.move_elapsed_s = 0.0
        if self.move_index >= len(self.plans):
            self.interlocks.begin(None)
            self._finish_job()
            return
        self.interlocks.begin(self.plans[self.move_index].move)
        # Every move starts at rest (q'(0) = 0), so the rate may start at its target at once.
        self.scaler.reset(0.0, self._target_rate())

    def _finish_job(self) -> None:
        self.busy = False
        self.done = True
        self.job = None
        self.plans = []
        self.qd_setpoint = np.zeros(self.robot.n)
        self.jobs_completed += 1

    def _set_fault(self, reason: str) -> None:
        self.fault = True
        self.fault_reason = reason
        self.busy = False
        self.done = False

    def _target_rate(self) -> float:
        """Path rate the scaler heads for: 0 on stop or fault, else the override and speed caps."""
        if self.stop or self.fault:
            return 0.0
        rate = self.speed_override
        if self.reduced_speed and self.move_index < len(self.plans):
            plan = self.plans[self.move_index]
            # the TCP's speed and, on a floor track, the carriage's (the arm's base) capped
            for peak in (plan.peak_tcp_speed_mps, plan.peak_track_speed_mps):
                if peak > 0.0:
                    rate = min(rate, REDUCED_SPEED_MPS * REDUCED_SPEED_MARGIN / peak)
        return rate

    # --------------------------------------------------------------------------- servo
    def servo(self, t: float, q_measured: object) -> np.ndarray:
        """One path-update period: advance the active move, return the joint setpoint (rad)."""
        self.q_measured = np.asarray(q_measured, dtype=float)
        dt = 0.0 if self.t_last is None else float(t) - self.t_last
        self.t_last = float(t)
        if self.plans and self.move_index < len(self.plans) and not self.fault \
                and self.interlocks.held(self.plans[self.move_index].move, dt):
            return self._hold_at_interlock()
        if self.plans and self.move_index < len(self.plans):
            traj = self.plans[self.move_index].trajectory
            target = self._target_rate()
            self.scaler.step(dt, target, traj.duration)
            q, qd = self.scaler.q_qd(traj)
            self.q_setpoint, self.qd_setpoint = q, qd
            if target > 0.0 or self.scaler.rate > 0.0:
                self.move_elapsed_s += dt  # a held stop is not moving time
            if self.fault:
                if self.scaler.rate == 0.0:
                    self.plans = []  # decelerated to a hold; the next start plans afresh
            elif self.scaler.s >= traj.duration and self._in_position(traj.q_end):
                self.move_index += 1
                self._begin_move()
            elif self.move_elapsed_s > self.timeout_s:
                move = self.plans[self.move_index].move
                job = self.job.name if self.job is not None else "?"
                self._set_fault(
                    f"timeout: job {job!r} move {self.move_index + 1} ({move}) not in "
                    f"position within {self.tol:g} rad after {self.timeout_s:g} s")
        return self.q_setpoint.copy()

    def _hold_at_interlock(self) -> np.ndarray:
        """The move waits at its start (at rest): the path rate starts from its target when it
        goes; held too long, a fault (the arm has not moved, so nothing to brake)."""
        self.scaler.reset(0.0, self._target_rate())
        if self.interlocks.held_s > self.timeout_s:
            move = self.plans[self.move_index].move
            job = self.job.name if self.job is not None else "?"
            self._set_fault(f"interlock: job {job!r} move {self.move_index + 1} ({move}) waited "
                            f"for {self.interlocks.first_off(move)} longer than "
                            f"{self.timeout_s:g} s")
            self.plans = []
        return self.q_setpoint.copy()

    def interlock_waits_s(self) -> dict[str, float]:
        """Seconds the moves were held at each input they wait for (the report's interlock
        waits, named by the input: `tr1.in_position`)."""
        return dict(self.interlocks.waits_s)

    def _in_position(self, q_target: np.ndarray) -> bool:
        return bool(np.max(np.abs(self.q_measured - q_target)) <= self.tol)

    # --------------------------------------------------------------------------- status
    def at_home(self) -> bool:
        """Measured joints within the in-position tolerance of the home point (recomputed when a
        joint has moved more than `status_q_tol_rad` since the last check)."""
        q = self.q_measured.tolist()   # six Python floats: cheaper than numpy on six elements
        last = self._home_q
        if last is None or _max_abs_diff(q, last) > self.status_q_tol_rad:
            self._home_q = q
            self._home_flag = _max_abs_diff(q, self._q_home_list) <= self.tol
        return self._home_flag

    def in_zones(self) -> dict[str, bool]:
        """For each zone, whether the flange or any TCP (FK of the measured joints) is inside;
        FK runs only when a flag could have changed (controllers.robot_zones)."""
        return self._zone_flags.flags(self.q_measured, self.status_q_tol_rad)

    @property
    def zone_bound(self) -> bool:
        """Whether FK is skipped while no point can have reached a zone face (False for a
        robot with a slide without limits); settable, False forcing FK on every change."""
        return self._zone_flags.bound

    @zone_bound.setter
    def zone_bound(self, value: bool) -> None:
        self._zone_flags.bound = bool(value)

    @property
    def moving(self) -> bool:
        """A trajectory is active (running, held by a stop, or braking after a fault)."""
        return bool(self.plans)

    @property
    def braking_time_s(self) -> float:
        """Time (s) of a category 2 stop from full path rate: the override ramp."""
        return 1.0 / self.scaler.ramp_per_s

    def plan_job_duration(self, job: Job | str, q_start: object | None = None) -> float:
        """Motion time (s) of a job planned from q_start (default: home): its element time."""
        j = self.jobs[job] if isinstance(job, str) else job
        q = self.q_home if q_start is None else np.asarray(q_start, dtype=float)
        return float(sum(p.trajectory.duration for p in self.planner.plan_job(j, q)))

    def plan_sequence(self, job_names: list[str] | tuple[str, ...],
                      q_start: object | None = None) -> list[float]:
        """Motion time (s) of each job in turn, each planned from where the previous one ends."""
        q = self.q_home if q_start is None else np.asarray(q_start, dtype=float)
        times = []
        for name in job_names:
            plans = self.planner.plan_job(self.jobs[name], q)
            times.append(float(sum(p.trajectory.duration for p in plans)))
            if plans:
                q = plans[-1].trajectory.q_end
        return times

    def describe(self) -> str:
        """The robot's program as text: taught points, then each job with its moves and times."""
        lines = [f"robot {self.name}: {self.robot.n} joints, home {self.home!r}, tools "
                 f"{', '.join(self.tools)}, path rate {self.path_rate_hz:g} Hz"]
        for name, value in self.points.items():
            if value.shape == (4, 4):
                xyz = ", ".join(f"{v:.3f}" for v in value[:3, 3])
                lines.append(f"  point {name}: pose, TCP at ({xyz}) m")
            else:
                deg = ", ".join(f"{v:.1f}" for v in np.degrees(value))
                lines.append(f"  point {name}: joints ({deg}) deg")
        q = self.q_home
        for job in self.jobs.values():
            try:
                plans = self.planner.plan_job(job, q)
                times = [f"{p.move} {p.trajectory.duration:.2f} s" for p in plans]
                total = f"{sum(p.trajectory.duration for p in plans):.2f} s from home"
            except PlanningError as exc:
                times, total = [str(m) for m in job.moves], f"not plannable from home: {exc}"
            lines.append(f"  job {job.name} (tool {job.tool}): {total}")
            lines += [f"    {i + 1}. {text}" for i, text in enumerate(times)]
        return "\n".join(lines)
