"""Plans the moves of robot jobs into joint trajectories, from taught points and tool frames.

Each move starts where the previous one ends (the robot's setpoint), so a job is planned whole
at its start and any IK failure or singularity is found before the robot moves. A pose point is
solved by IK for the branch nearest the start of the move. Each planned move also carries the
highest TCP speed it reaches at full rate (over every tool of the robot and the flange), which
the controller uses to scale its path time for reduced speed (a robot on a floor track: and the
carriage's highest speed). Plans are cached: a cycle repeats
the same moves from the same setpoints. An optional `move_check` (the cell's payload check,
cell.trajectory.payload_check.PayloadCheck.fit) may slow each planned trajectory and reports its
torque load; `LoadLog` keeps the worst load per job and move of the jobs that ran.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from cell.errors import CellError, UnreachableError
from cell.kinematics.dh import DHRobot
from cell.kinematics.track import TrackRobot
from cell.trajectory import JointTrajectory, joint_move, linear_move, slew
from cell.trajectory.payload_check import MoveLoad
from controllers.robot_jobs import Job, Move

# Plans kept per controller (moves of a cycle x pallet slots, with room to spare).
_CACHE_SIZE = 512


class PlanningError(CellError):
    """A move of a job cannot be planned; the message names the job, the move and the cause."""


# A check of a planned trajectory: the trajectory to run (slowed if it must be) and its load.
MoveCheck = Callable[[JointTrajectory], tuple[JointTrajectory, MoveLoad]]


@dataclass(frozen=True)
class PlannedMove:
    """A move, its trajectory and the highest TCP speed (m/s) along it at full path rate;
    `load` is the move check's result (None without a check); `peak_track_speed_mps` the
    highest carriage speed of a robot on a floor track (its first joint), 0 for others."""

    move: Move
    trajectory: JointTrajectory
    peak_tcp_speed_mps: float
    load: MoveLoad | None = None
    peak_track_speed_mps: float = 0.0


@dataclass
class MoveLoadRecord:
    """The worst load seen for one move of one job: largest slow-down factor, smallest torque
    margin per joint (1 - |tau| / tau_rated), and whether every planning of it fitted."""

    move: str
    factor: float
    margin: np.ndarray
    fits: bool


@dataclass
class LoadLog:
    """Worst MoveLoad per (job, move number) of the jobs started, for the run's report."""

    records: dict[tuple[str, int], MoveLoadRecord] = field(default_factory=dict)

    def note(self, job: Job, plans: list[PlannedMove]) -> None:
        for i, planned in enumerate(plans):
            load = planned.load
            if load is None:
                continue
            key = (job.name, i + 1)
            rec = self.records.get(key)
            if rec is None:
                self.records[key] = MoveLoadRecord(str(planned.move), load.factor, load.margin, load.fits)
            else:
                rec.factor = max(rec.factor, load.factor)
                rec.margin = np.minimum(rec.margin, load.margin)
                rec.fits = rec.fits and load.fits


class MotionPlanner:
    """Turns moves into JointTrajectory objects for one robot and its tools."""

    def __init__(self, robot: DHRobot, vmax: np.ndarray, amax: np.ndarray,
                 points: dict[str, np.ndarray], tools: dict[str, np.ndarray],
                 tcp_speed_mps: float, tcp_accel_mps2: float, path_rate_hz: float,
                 move_check: MoveCheck | None = None) -> None:
        self.robot = robot
        self.move_check = move_check
        self.vmax = np.asarray(vmax, dtype=float)
        self.amax = np.asarray(amax, dtype=float)
        self.points = points
        self.tools = {k: np.asarray(v, dtype=float) for k, v in tools.items()}
        # Each tool is flange_T_tcp (frame n of the DH table): it replaces the robot's own tool.
        self.tool_robots = {k: robot.with_tool(T) for k, T in self.tools.items()}
        self.flange_robot = robot.with_tool(np.eye(4))
        self.tcp_speed_mps = float(tcp_speed_mps)
        self.tcp_accel_mps2 = float(tcp_accel_mps2)
        self.path_rate_hz = float(path_rate_hz)
        # The flange and every TCP, as offsets in the flange frame.
        self._tcp_offsets = np.vstack([np.zeros(3)] + [T[:3, 3] for T in self.tools.values()])
        self._cache: dict[tuple, PlannedMove] = {}
        self.on_track = isinstance(robot, TrackRobot)   # the first joint carries the whole arm

    def joint_target(self, point: str, tool: str, q_near: np.ndarray) -> np.ndarray:
        """Joint vector of a taught point: itself, or the IK branch of a pose nearest q_near."""
        value = self.points[point]
        if value.shape == (4, 4):
            sols = self.tool_robots[tool].ik(value, q_near=q_near)
            if not sols:
                raise UnreachableError(f"point {point!r} is outside the joint limits")
            return np.asarray(sols[0], dtype=float)
        if not self.robot.within_limits(value, tol=1e-9):
            raise UnreachableError(f"point {point!r} is outside the joint limits")
        return np.array(value, dtype=float)

    def pose(self, point: str, tool: str) -> np.ndarray:
        """world_T_tcp of a taught point for the tool."""
        value = self.points[point]
        return np.array(value) if value.shape == (4, 4) else self.tool_robots[tool].fk(value)

    def plan_move(self, move: Move, tool: str, q_from: np.ndarray) -> PlannedMove:
        """Plan one move from joint vector q_from (cached)."""
        q_from = np.asarray(q_from, dtype=float)
        key = (move, tool, q_from.tobytes())
        hit = self._cache.get(key)
        if hit is not None:
            return hit
        if move.kind == "linear":
            traj = linear_move(
                self.tool_robots[tool], q_from, self.pose(move.point, tool),
                self.tcp_speed_mps * move.speed, self.tcp_accel_mps2,
                vmax=self.vmax, amax=self.amax, rate_hz=self.path_rate_hz)
        elif move.kind == "track":   # the track alone to the point's position, the arm held
            target = q_from.copy()
            target[0] = self.joint_target(move.point, tool, q_from)[0]
            traj = joint_move(q_from, target, self.vmax, self.amax, speed=move.speed)
        else:
            target = self.joint_target(move.point, tool, q_from)
            motion = slew if move.kind == "slew" else joint_move
            traj = motion(q_from, target, self.vmax, self.amax, speed=move.speed)
        load = None
        if self.move_check is not None:
            traj, load = self.move_check(traj)
        planned = PlannedMove(move, traj, self.peak_tcp_speed(traj), load,
                              self.peak_track_speed(traj))
        if len(self._cache) >= _CACHE_SIZE:
            self._cache.pop(next(iter(self._cache)))
        self._cache[key] = planned
        return planned

    def plan_job(self, job: Job, q_from: np.ndarray) -> list[PlannedMove]:
        """Plan every move of a job in order; PlanningError names the move that fails."""
        plans: list[PlannedMove] = []
        q = np.asarray(q_from, dtype=float)
        for i, move in enumerate(job.moves):
            try:
                planned = self.plan_move(move, job.tool, q)
            except CellError as exc:
                raise PlanningError(
                    f"job {job.name!r} move {i + 1} ({move}): {type(exc).__name__}: {exc}") from exc
            plans.append(planned)
            q = planned.trajectory.q_end
        return plans

    def tcp_points(self, q: np.ndarray) -> np.ndarray:
        """World positions (m) of the flange and of every TCP at joints q, shape (1 + tools, 3)."""
        T = self.flange_robot.fk(q)
        return T[:3, 3] + self._tcp_offsets @ T[:3, :3].T

    def tcp_speeds(self, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """Linear speed (m/s) of the flange and of every TCP for joint rates qd: v + w x r."""
        T, J = self.flange_robot.fk_jacobian(q)
        v, w = J[:3] @ qd, J[3:] @ qd
        r = self._tcp_offsets @ T[:3, :3].T  # offsets in the world frame
        return np.linalg.norm(v + np.cross(w, r), axis=1)

    def peak_track_speed(self, traj: JointTrajectory) -> float:
        """Highest carriage speed (m/s) along a trajectory at full rate of a robot on a floor
        track (the track's joint rate, sampled at the path rate); 0 for a robot without one."""
        if not self.on_track or traj.duration <= 0.0:
            return 0.0
        _, _, qd, _ = traj.sample(self.path_rate_hz)
        return float(np.max(np.abs(qd[:, 0])))

    def peak_tcp_speed(self, traj: JointTrajectory) -> float:
        """Highest TCP speed (m/s) along a trajectory at full rate, sampled at the path rate."""
        if traj.duration <= 0.0:
            return 0.0
        _, q, qd, _ = traj.sample(self.path_rate_hz)
        # `tcp_speeds` at every sample at once: v + w x r with the same products.
        T, J = self.flange_robot.fk_jacobian_many(q)
        v = (J[:, :3] @ qd[:, :, None])[:, None, :, 0]            # (m, 1, 3)
        w = (J[:, 3:] @ qd[:, :, None])[:, None, :, 0]
        r = self._tcp_offsets @ np.swapaxes(T[:, :3, :3], 1, 2)    # (m, 1 + tools, 3), world
        return float(np.max(np.linalg.norm(v + np.cross(w, r), axis=2)))
