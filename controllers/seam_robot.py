"""A station robot's program on an in-line cell: approach, trace the seam, depart, home.

Interface (signals prefixed by the robot's name, here r1; the process output by the station's):
  reads  r1.start (rising edge starts the program);
  writes r1.busy, r1.done (from the program's end until the next start), r1.fault,
         r1.fault_reason, r1.at_home, r1.state (the program's move, `PROGRAM_TABLE`),
         st1.process_on (while the tcp is on the seam),
         r1.in_zone.<zone> (the tcp or the flange inside the zone's box, from FK of the measured
         joints).
The program, planned whole at the start from the current setpoint: a joint move from home to the
approach point (the seam's start `approach_m` back along the tool axis), a straight line down
onto the seam, the seam itself at `process_speed_mps` (its arc length timed by a trapezoid, so
lines and arcs are traced at one speed with the tool's orientation fixed in the part frame),
a straight line up off the seam's end, a joint move home. Every Cartesian point is a pose of the
part frame at the time the tcp is due there, world_T_part(t) @ part_T_tcp(s): the part frame is
data (`PartFrame`): a part registered at its nest has a fixed one, a tracked part a moving one.
Joints at each path point by Pieper's closed form, the branch nearest the point before; a
point out of reach holds the last reachable joints (the tcp stops short of the seam; the seam
gauge finds the deviation) and is counted in `unreachable_points`. The controller never touches
MuJoCo.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from cell.errors import CellError, UnreachableError
from cell.io_inline import seam_robot_signals
from cell.kinematics.dh import DHRobot
from cell.kinematics.ik_pieper_path import ik_pieper_path
from cell.trajectory import joint_move
from cell.trajectory.seam_path import SeamPath
from cell.trajectory.trapezoid import TrapezoidalProfile
from controllers.table import State, Table, Transition, format_table

# In position at the end of the approach (before the process starts) and at home, rad.
IN_POSITION_TOL_RAD = 0.001
# Settling allowed at a fine point before the program faults, s.
SETTLE_TIMEOUT_S = 2.0


# The program's moves as a table (what `workcell sequence` prints and the timeline's robot lane
# reads): each phase runs on to the next when its last path point is sent, a fine point (the
# approach's end, home) when the measured joints are within IN_POSITION_TOL_RAD of it.
PROGRAM_TABLE = Table(
    name="station robot program",
    initial="home",
    states=(
        State("home", "idle", "at home, waiting for a start"),
        State("to_approach", "busy", "joint move to above the seam's start"),
        State("approach", "busy", "straight line down onto the seam's start (fine point)"),
        State("seam", "busy", "tracing the seam at the process speed, process on"),
        State("depart", "busy", "straight line up off the seam's end"),
        State("to_home", "busy", "joint move home (fine point)"),
        State("faulted", "blocked", "planning failed or a fine point not reached", final=True),
    ),
    transitions=(
        Transition("home", "to_approach", "start", (), ("plan_program",)),
        Transition("home", "faulted", "plan_failed", (), ()),
        Transition("to_approach", "approach", "path_sent", (), ()),
        Transition("approach", "seam", "in_position", (), ("process_on",)),
        Transition("approach", "faulted", "settle_timeout", (), ()),
        Transition("seam", "depart", "path_sent", (), ("process_off",)),
        Transition("depart", "to_home", "path_sent", (), ()),
        Transition("to_home", "home", "in_position", (), ("report_done",)),
        Transition("to_home", "faulted", "settle_timeout", (), ()),
    ),
    events=("start", "plan_failed", "path_sent", "in_position", "settle_timeout"),
)


class ProgramStates:
    """The program's table and its state signal, as a timeline lane reads a state machine."""

    def __init__(self, state_signal: str) -> None:
        self.table = PROGRAM_TABLE
        self.state_signal = state_signal
        self.conditions: dict[str, Any] = {}


class PartFrame(Protocol):
    """Where the part is: world_T_part at time t (s), from what the PLC knows."""

    def update(self, t: float, image: Any) -> None:
        """Read the signals the frame is estimated from (once per scan)."""

    def at(self, t: float) -> np.ndarray:
        """world_T_part (4x4) at time t, now or ahead (the program is planned ahead)."""


class FixedPartFrame:
    """A part registered at its nest by locating stops: its frame is the nest's."""

    def __init__(self, world_T_part: np.ndarray) -> None:
        self.world_T_part = np.asarray(world_T_part, dtype=float)

    def update(self, t: float, image: Any) -> None:
        """Nothing to read: the stops fix the part."""

    def at(self, t: float) -> np.ndarray:
        return self.world_T_part


@dataclass(frozen=True)
class SeamRobotConfig:
    """A station robot by name, and the station it works at."""
    name: str
    station: str


@dataclass(frozen=True)
class StationProgram:
    """What a station's robot does on each part (part frame, m, m/s)."""
    station: str
    seam: SeamPath
    process_speed_mps: float
    approach_m: float
    part_R_tcp: np.ndarray          # tool orientation in the part frame (z into the part)


@dataclass
class Phase:
    """One move of the program sampled at the path rate: joints (m, 6) from its start."""
    name: str
    q: np.ndarray
    process: bool = False           # process on while this phase runs
    fine: bool = False              # in position at its end before the next phase


def _poses(frames: list[np.ndarray] | np.ndarray, R: np.ndarray, p: np.ndarray) -> np.ndarray:
    """world_T_tcp (m, 4, 4) = world_T_part (m, 4, 4) @ [R, p_k]."""
    local = np.repeat(np.eye(4)[None], len(p), axis=0)
    local[:, :3, :3] = R
    local[:, :3, 3] = p
    return np.asarray(frames) @ local


class SeamRobot:
    """Runs one station's program from the signal image; see the module docstring."""

    def __init__(self, name: str, robot: DHRobot, vmax: object, amax: object,
                 q_home: object, program: StationProgram, frame: PartFrame, *,
                 tcp_speed_mps: float, tcp_accel_mps2: float, path_rate_hz: float,
                 zones: dict[str, tuple[np.ndarray, np.ndarray]] | None = None) -> None:
        self.name = name
        self.config = SeamRobotConfig(name, program.station)
        self.robot = robot
        self.vmax = np.broadcast_to(np.asarray(vmax, float), (robot.n,)).copy()
        self.amax = np.broadcast_to(np.asarray(amax, float), (robot.n,)).copy()
        self.q_home = np.asarray(q_home, dtype=float).copy()
        self.program = program
        self.frame = frame
        self.tcp_speed_mps = float(tcp_speed_mps)
        self.tcp_accel_mps2 = float(tcp_accel_mps2)
        self.rate_hz = float(path_rate_hz)
        self.zones = {k: (np.asarray(lo, float), np.asarray(hi, float))
                      for k, (lo, hi) in (zones or {}).items()}
        self.q_setpoint = self.q_home.copy()
        self.q_measured = self.q_home.copy()
        self.phases: list[Phase] = []
        self.phase_index = 0
        self.phase_t0 = 0.0
        self.settle_s = 0.0
        self.busy = self.done = self.fault = False
        self.fault_reason = ""
        self.process_on = False
        self.start_prev = False
        self.started_at: float | None = None
        self.t_last = 0.0
        self.busy_s = 0.0                   # time the program ran, s
        self.jobs_completed = 0
        self.unreachable_points = 0         # seam points out of reach, over every run
        self.planned_unreachable = 0        # ... of the last plan
        self.program_times_s: list[float] = []   # start to done of each program run, s
        p = name
        self._sig = (f"{p}.start", f"{p}.busy", f"{p}.done", f"{p}.fault", f"{p}.fault_reason",
                     f"{p}.at_home", f"{program.station}.process_on")
        self._sig_zone = tuple((z, f"{p}.in_zone.{z}") for z in self.zones)
        self.sm = ProgramStates(f"{p}.state")

    timeline_role = "robot"    # its lane in the timeline (cell.timeline)

    @property
    def state(self) -> str:
        """The program's state (`PROGRAM_TABLE`): home, a phase's name, or faulted."""
        if self.fault:
            return "faulted"
        return self.phases[self.phase_index].name if self.busy else "home"

    def describe(self) -> str:
        """The program's table as text (what `workcell sequence` prints)."""
        return format_table(PROGRAM_TABLE)

    # ------------------------------------------------------------------ signals
    def declare(self, image: Any) -> None:
        """Declare the robot's signals (the process output is the station's, declared there)."""
        for s in seam_robot_signals(self.name, tuple(self.zones)):
            image.declare(s.name, s.kind, s.initial, s.doc)

    def signals(self) -> tuple[str, ...]:
        """Every signal the robot reads or writes."""
        return (*self._sig, self.sm.state_signal, *(sig for _, sig in self._sig_zone))

    def scan(self, t: float, image: Any) -> None:
        """One PLC scan: a start edge plans and starts the program; outputs written."""
        s_start, s_busy, s_done, s_fault, s_reason, s_home, s_process = self._sig
        self.frame.update(t, image)
        start = bool(image[s_start])
        if start and not self.start_prev and not self.busy:
            self.start(t)
        self.start_prev = start
        image[s_busy] = self.busy
        image[s_done] = self.done
        image[s_fault] = self.fault
        image[s_reason] = self.fault_reason
        image[s_home] = self.at_home()
        image[s_process] = self.process_on
        image[self.sm.state_signal] = self.state
        if self._sig_zone:
            flags = self.in_zones()
            for zone, sig in self._sig_zone:
                image[sig] = flags[zone]

    # ------------------------------------------------------------------ planning
    def start(self, t: float) -> None:
        """Plan the program from the current setpoint at time t and start it (or fault)."""
        self.done = self.fault = False
        self.fault_reason = ""
        try:
            self.phases = self.plan(t, self.q_setpoint)
        except CellError as exc:
            self.fault, self.fault_reason = True, str(exc)
            return
        self.unreachable_points += self.planned_unreachable
        self.busy = True
        self.started_at = t
        self.phase_index = 0
        self.phase_t0 = t
        self.settle_s = 0.0

    def plan(self, t0: float, q0: np.ndarray) -> list[Phase]:
        """The program's phases from joints q0 at time t0 (see the module docstring)."""
        pr = self.program
        R = pr.part_R_tcp
        up = R[:, 2] * -pr.approach_m                # back along the tool axis, part frame
        seam = pr.seam
        above_start, above_end = seam.start + up, seam.end + up
        what = "the approach point above the seam's start"
        T_app = _poses([self.frame.at(t0)], R, above_start[None])[0]
        q_app = self._ik_one(T_app, self.q_home, what)
        # Where the part frame is when the joint move arrives (the same place for a part
        # registered at its nest; a moving part's frame is asked at the arrival time).
        t_arrive = t0 + (len(self._joint(q0, q_app)) - 1) / self.rate_hz
        T_app = _poses([self.frame.at(t_arrive)], R, above_start[None])[0]
        q_app = self._ik_one(T_app, q_app, what)
        to_app = self._joint(q0, q_app)
        t = t0 + (len(to_app) - 1) / self.rate_hz
        down, unreachable = self._line(t, above_start, seam.start, q_app, self.tcp_speed_mps)
        t += (len(down) - 1) / self.rate_hz
        trace, n = self._seam(t, down[-1])
        unreachable += n
        t += (len(trace) - 1) / self.rate_hz
        up_q, n = self._line(t, seam.end, above_end, trace[-1], self.tcp_speed_mps)
        unreachable += n
        home = self._joint(up_q[-1], self.q_home)
        self.planned_unreachable = unreachable
        return [Phase("to_approach", to_app), Phase("approach", down, fine=True),
                Phase("seam", trace, process=True), Phase("depart", up_q),
                Phase("to_home", home, fine=True)]

    def _joint(self, q0: np.ndarray, q1: np.ndarray) -> np.ndarray:
        traj = joint_move(q0, q1, self.vmax, self.amax)
        return traj.sample(self.rate_hz)[1]

    def _profile(self, length_m: float, speed_mps: float) -> np.ndarray:
        """Arc length at each path point of a rest-to-rest trapezoid over `length_m`."""
        prof = TrapezoidalProfile([0.0], [length_m], [speed_mps], [self.tcp_accel_mps2])
        return prof.sample(self.rate_hz)[1][:, 0]

    def _line(self, t0: float, a: np.ndarray, b: np.ndarray, q0: np.ndarray,
              speed_mps: float) -> tuple[np.ndarray, int]:
        s = self._profile(float(np.linalg.norm(b - a)), speed_mps)
        u = (b - a) / max(float(np.linalg.norm(b - a)), 1e-12)
        return self._path(t0, a + s[:, None] * u, q0)

    def _seam(self, t0: float, q0: np.ndarray) -> tuple[np.ndarray, int]:
        seam = self.program.seam
        s = self._profile(seam.length, self.program.process_speed_mps)
        return self._path(t0, seam.at(s)[0], q0)

    def _path(self, t0: float, p_part: np.ndarray, q0: np.ndarray) -> tuple[np.ndarray, int]:
        """Joints at each path point p_part (m, 3) of the part frame, the k-th due at
        t0 + k / rate; and how many points were out of reach."""
        times = t0 + np.arange(len(p_part)) / self.rate_hz
        frames = np.array([self.frame.at(float(t)) for t in times])
        poses = _poses(frames, self.program.part_R_tcp, p_part)
        q = ik_pieper_path(self.robot, poses, q0)
        if q is not None:
            return q, 0
        out = np.empty((len(poses), self.robot.n))
        out[0], unreachable = q0, 0
        for k in range(1, len(poses)):
            try:
                sols = self.robot.ik(poses[k], q_near=out[k - 1])
            except UnreachableError:
                sols = []
            if sols:
                out[k] = sols[0]
            else:
                out[k] = out[k - 1]   # out of reach: hold, the gauge sees the tcp stop short
                unreachable += 1
        return out, unreachable

    def _ik_one(self, T: np.ndarray, q_near: np.ndarray, what: str) -> np.ndarray:
        try:
            sols = self.robot.ik(T, q_near=q_near)
        except UnreachableError as exc:
            raise UnreachableError(f"{self.name}: {what} is out of reach: {exc}") from None
        if not sols:
            raise UnreachableError(f"{self.name}: {what} is outside the joint limits")
        return np.asarray(sols[0], dtype=float)

    # ------------------------------------------------------------------ servo
    def servo(self, t: float, q_measured: object) -> np.ndarray:
        """One path-update period: the setpoint of the running phase (rad)."""
        self.q_measured = np.asarray(q_measured, dtype=float)
        dt = t - self.t_last
        self.t_last = t
        if not self.busy:
            return self.q_setpoint.copy()
        self.busy_s += dt
        phase = self.phases[self.phase_index]
        k = int(round((t - self.phase_t0) * self.rate_hz))
        self.process_on = phase.process and k < len(phase.q) - 1
        if k < len(phase.q):
            self.q_setpoint = phase.q[k]
            return self.q_setpoint.copy()
        self.q_setpoint = phase.q[-1]
        if phase.fine and np.max(np.abs(self.q_measured - phase.q[-1])) > IN_POSITION_TOL_RAD:
            self.settle_s += dt
            if self.settle_s > SETTLE_TIMEOUT_S:
                self.busy, self.fault = False, True
                self.fault_reason = (f"{self.name}: not in position after {phase.name} within "
                                     f"{SETTLE_TIMEOUT_S:g} s")
            return self.q_setpoint.copy()
        self.phase_index += 1
        self.phase_t0 = t
        self.settle_s = 0.0
        if self.phase_index >= len(self.phases):
            self.busy, self.done = False, True
            self.jobs_completed += 1
            if self.started_at is not None:
                self.program_times_s.append(t - self.started_at)
            self.phases = []
            return self.q_setpoint.copy()
        return self._begin_phase()

    def _begin_phase(self) -> np.ndarray:
        """The first setpoint of the phase just begun."""
        phase = self.phases[self.phase_index]
        self.process_on = phase.process
        self.q_setpoint = phase.q[0]
        return self.q_setpoint.copy()

    def time_by_category(self) -> dict[str, float]:
        """Seconds the robot ran its program (busy) and stood at home (idle), to the last
        path update."""
        return {"busy": self.busy_s, "idle": max(0.0, self.t_last - self.busy_s),
                "blocked": 0.0, "starved": 0.0}

    @property
    def moving(self) -> bool:
        """Whether the program is running."""
        return self.busy

    # ------------------------------------------------------------------ status
    def at_home(self) -> bool:
        """Measured joints within the in-position tolerance of home."""
        return bool(np.max(np.abs(self.q_measured - self.q_home)) <= IN_POSITION_TOL_RAD)

    def in_zones(self) -> dict[str, bool]:
        """Per zone: the tcp or the flange inside its box (FK of the measured joints)."""
        frames = self.robot.fk_all(self.q_measured)
        points = [frames[-1][:3, 3], (frames[-1] @ self.robot.tool)[:3, 3]]
        return {z: any(bool(np.all(p >= lo) and np.all(p <= hi)) for p in points)
                for z, (lo, hi) in self.zones.items()}

    def program_duration_s(self, t0: float = 0.0) -> float:
        """Planned time of one program run from home (s): what the analytic estimate adds up."""
        phases = self.plan(t0, self.q_home)
        return sum((len(p.q) - 1) / self.rate_hz for p in phases)
