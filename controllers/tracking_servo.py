"""Conveyor tracking servo: the robot's joint setpoints from the part's LATCHED position and the
encoder, by closed-form IK at every path update. The part's true pose is never read.

world_T_tcp(t) = world_T_part(u_part(t)) part_T_tcp(t), with u_part(t) = u_latch + encoder travel
since the latch (controllers.belt_estimate) and world_T_part the belt's nominal part frame at
that position (`BeltFrame`). One part's work runs in phases (states):
  idle    hold home;
  sync    from home onto the moving approach point: p = (1 - b) p_home + b p_approach(t), with
          b(x) = 10x^3 - 15x^4 + 6x^5 over T_sync = max(MIN_BLEND_S, 1.875 D / v_tcp) (1.875 D/T
          is the blend's peak speed over the distance D), so position and velocity meet the
          part's at its end;
  work    the station's WorkPath in the part frame (approach, seam with process on, depart);
  return  from the moving depart point back home, the same blend the other way;
  stopped holding the last setpoint (window alarm, or the path left the reach: `fault`).
Baselines: "stationary", the arm alone tracks; "moving", the robot is a TrackRobot on a rail
parallel to the belt whose carriage follows the part, s(t) = s_home + b (u_part(t) - u_0) while
syncing and s_home + (u_part(t) - u_0) while working, so the arm works in a frame that moves
with the part; joint 0 of the setpoint is then the carriage position (m).
A position servo trails its setpoint by its lag T (arm6: 14 ms, models/arm6/README.md "Servo
gains"; the rail: kv / kp = 25 ms, cell.devices.rail), so each axis is commanded at t + T plus
half a path-update period.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from cell.errors import CellError
from cell.kinematics.dh import DHRobot
from controllers.belt_estimate import BeltEstimate
from controllers.tracking_path import WorkPath

IDLE, SYNC, WORK, RETURN, STOPPED = "idle", "sync", "work", "return", "stopped"
PHASES = (IDLE, SYNC, WORK, RETURN, STOPPED)
# Shortest blend onto or off the part, s (chosen: keeps the blend's acceleration moderate).
MIN_BLEND_S = 0.4
# Peak speed of the quintic blend over distance D in time T is 1.875 D / T.
QUINTIC_PEAK = 1.875
# Servo lags of the position servos (s): arm6 (models/arm6/README.md "Servo gains": T = 14 ms on
# every joint) and the rail's carriage (cell.devices.rail: kv / kp = 1.5e4 / 6e5 = 25 ms).
ARM_LAG_S = 0.014
RAIL_LAG_S = 0.025
STATIONARY, MOVING = "stationary", "moving"


def blend(x: float) -> float:
    """Quintic 0 -> 1 with zero slope and curvature at both ends, x clamped to [0, 1]."""
    x = min(max(x, 0.0), 1.0)
    return x * x * x * (10.0 + x * (-15.0 + 6.0 * x))


@dataclass(frozen=True)
class BeltFrame:
    """The nominal part frame along the belt: world_T_part(u) = [R, origin + u x_dir]."""

    origin: NDArray[np.float64]     # world point of belt coordinate 0, at the part origin height
    x_dir: NDArray[np.float64]      # unit, the transfer's +x
    R: NDArray[np.float64]          # world_R_part of a part lying square on the belt

    def world_T_part(self, u_m: float) -> NDArray[np.float64]:
        T = np.eye(4)
        T[:3, :3] = self.R
        T[:3, 3] = self.origin + u_m * self.x_dir
        return T

    def world_p(self, u_m: float, part_p: NDArray[np.float64]) -> NDArray[np.float64]:
        """A point given in the part frame, in the world, for a part at `u_m`."""
        return self.origin + u_m * self.x_dir + self.R @ part_p


class TrackingServo:
    """One station's robot tracking parts on the belt (module docstring)."""

    def __init__(self, name: str, robot: DHRobot, q_home: ArrayLike, path: WorkPath,
                 belt: BeltFrame, estimate: BeltEstimate, *, part_R_tcp: ArrayLike,
                 tcp_speed_mps: float, path_rate_hz: float, baseline: str = STATIONARY,
                 rail_speed_mps: float = 1.0) -> None:
        self.name = name
        self.robot = robot
        self.q_home = np.asarray(q_home, dtype=float).copy()
        self.path, self.belt, self.estimate = path, belt, estimate
        self.part_R_tcp = np.asarray(part_R_tcp, dtype=float)
        self.R_tcp = belt.R @ self.part_R_tcp
        self.tcp_speed_mps = float(tcp_speed_mps)
        self.rail_speed_mps = float(rail_speed_mps)
        self.baseline = baseline
        self.moving_baseline = baseline == MOVING
        half = 0.5 / float(path_rate_hz)
        self.lead_s, self.rail_lead_s = ARM_LAG_S + half, RAIL_LAG_S + half
        if self.moving_baseline:
            self._arm0 = robot.arm_at(0.0)            # type: ignore[attr-defined]
            self._dir = robot.travel_dir              # type: ignore[attr-defined]
            self.s_home = float(self.q_home[0])
        self.p_home = robot.fk(self.q_home)[:3, 3].copy()
        self.q_setpoint = self.q_home.copy()
        self.phase = IDLE
        self.part = -1
        self.fault_reason = ""
        self.sync_s = self.return_s = 0.0
        self.t_engage_s = 0.0     # start of the current part's plan (sync start), s
        self._count0 = 0          # encoder count at the part's latch
        self._u_latch = 0.0       # part position at the latch, m
        self._u0 = 0.0            # part position at the sync start, m
        self.cycle_times_s: list[float] = []   # sync start to back home, per part worked

    # ------------------------------------------------------------------ the part, from the encoder
    def part_u_m(self, t: float) -> float:
        """The tracked part's belt position at `t` (s): latched position plus travel since."""
        return self._u_latch + self.estimate.travel_since_m(self._count0, t)

    def _home_p(self, s: float) -> NDArray[np.float64]:
        if self.moving_baseline:
            return self.p_home + (s - self.s_home) * self._dir
        return self.p_home

    def sync_time_s(self, u_m: float, speed_mps: float) -> float:
        """Blend time onto a part at `u_m` now (the part moves on while the robot comes)."""
        t = MIN_BLEND_S
        for _ in range(4):   # the approach point where the blend ends depends on its length
            u_end = u_m if self.moving_baseline else u_m + speed_mps * t
            d = float(np.linalg.norm(self.belt.world_p(u_end, self.path.approach_point)
                                     - self.p_home))
            t = max(MIN_BLEND_S, QUINTIC_PEAK * d / self.tcp_speed_mps)
        return t

    def return_time_s(self, u_depart_m: float, rail_m: float) -> float:
        """Blend time from the depart point of a part at `u_depart_m` back home; `rail_m` the
        carriage's distance from home then (0 for a stationary baseline)."""
        p = self.belt.world_p(u_depart_m, self.path.depart_point)
        home = self._home_p(self.s_home + rail_m) if self.moving_baseline else self.p_home
        d = float(np.linalg.norm(p - home))
        t = max(MIN_BLEND_S, QUINTIC_PEAK * d / self.tcp_speed_mps)
        if self.moving_baseline:
            t = max(t, QUINTIC_PEAK * abs(rail_m) / self.rail_speed_mps)
        return t

    def engaged_s(self, u_m: float, speed_mps: float) -> float:
        """Time the robot spends on a part started at `u_m`: sync then work, s."""
        return self.sync_time_s(u_m, speed_mps) + self.path.duration_s

    def cycle_s(self, u_m: float, speed_mps: float) -> float:
        """Sync, work and return for a part started at `u_m`, s."""
        engaged = self.engaged_s(u_m, speed_mps)
        travel = speed_mps * engaged
        rail = travel if self.moving_baseline else 0.0
        return engaged + self.return_time_s(u_m + travel, rail)

    # ------------------------------------------------------------------ commands (station)
    def engage(self, t: float, part: int, u_latch_m: float, count_latch: int) -> None:
        """Start tracking part `part` (its latch index), latched at `u_latch_m` when the encoder
        read `count_latch`."""
        self.part, self._u_latch, self._count0 = part, float(u_latch_m), int(count_latch)
        self.t_engage_s = float(t)
        self._u0 = self.part_u_m(t)
        v = self.estimate.speed_mps
        self.sync_s = self.sync_time_s(self._u0, v)
        travel = v * (self.sync_s + self.path.duration_s)     # the part's, until the depart
        self.return_s = self.return_time_s(self._u0 + travel,
                                           travel if self.moving_baseline else 0.0)
        self.phase = SYNC
        self.fault_reason = ""

    def stop(self, reason: str) -> None:
        """Stop and hold (window alarm): the setpoint stays where it is."""
        self.phase = STOPPED
        self.fault_reason = reason

    @property
    def fault(self) -> bool:
        return self.phase == STOPPED

    @property
    def engaged(self) -> bool:
        """On the part: syncing or working (the end-of-work-area limit applies)."""
        return self.phase in (SYNC, WORK)

    @property
    def moving(self) -> bool:
        return self.phase in (SYNC, WORK, RETURN)

    # ------------------------------------------------------------------ the plan
    def _phase_at(self, tp: float) -> str:
        if tp < self.sync_s:
            return SYNC
        if tp < self.sync_s + self.path.duration_s:
            return WORK
        return RETURN

    def _rail_at(self, tp: float, u: float) -> float:
        """Carriage position planned at plan time `tp` with the part at `u`."""
        du = u - self._u0
        if tp < self.sync_s:
            return self.s_home + blend(tp / self.sync_s) * du
        tw = tp - self.sync_s - self.path.duration_s
        if tw < 0.0:
            return self.s_home + du
        return self.s_home + (1.0 - blend(tw / self.return_s)) * du

    def reference_point(self, t: float) -> NDArray[np.float64]:
        """part_p_tcp the plan holds at `t` for the part (the approach point while syncing)."""
        tp = t - self.t_engage_s - self.sync_s
        if tp < 0.0:
            return self.path.approach_point
        return self.path.point(tp)

    def process_on(self, t: float) -> bool:
        return self.phase == WORK and self.path.process_on(t - self.t_engage_s - self.sync_s)

    def _target(self, tp: float, u: float, s: float) -> NDArray[np.float64]:
        """world_p_tcp planned at plan time `tp`, part at `u`, carriage at `s`."""
        home = self._home_p(s)
        if tp < self.sync_s:
            b = blend(tp / self.sync_s)
            return (1.0 - b) * home + b * self.belt.world_p(u, self.path.approach_point)
        tw = tp - self.sync_s
        if tw < self.path.duration_s:
            return self.belt.world_p(u, self.path.point(tw))
        b = blend((tw - self.path.duration_s) / self.return_s)
        return (1.0 - b) * self.belt.world_p(u, self.path.depart_point) + b * home

    def _setpoint(self, tp_arm: float, u_arm: float, tp_rail: float, u_rail: float,
                  q_near: NDArray[np.float64]) -> NDArray[np.float64]:
        """Joints for the plan at plan time `tp_arm` with the part at `u_arm` (and, for the
        carriage, at `tp_rail`, `u_rail`): the closed-form solution nearest `q_near`."""
        T = np.eye(4)
        T[:3, :3] = self.R_tcp
        if self.moving_baseline:
            s_arm = self._rail_at(tp_arm, u_arm)
            T[:3, 3] = self._target(tp_arm, u_arm, s_arm) - s_arm * self._dir
            q_arm = self._arm0.ik(T, q_near=q_near[1:])[0]
            return np.concatenate([[self._rail_at(tp_rail, u_rail)], q_arm])
        T[:3, 3] = self._target(tp_arm, u_arm, 0.0)
        return self.robot.ik(T, q_near=q_near)[0]

    def dry_run(self, u_m: float, speed_mps: float, rate_hz: float) -> tuple[int, int, float]:
        """The whole plan for a part started at `u_m` on a belt at `speed_mps`, solved offline
        at `rate_hz` (no servo lag, no encoder): (points, points out of reach, the first one's
        plan time or -1). The servo's own state is left as it was."""
        saved = (self.sync_s, self.return_s, self._u0)
        self._u0 = u_m
        self.sync_s = self.sync_time_s(u_m, speed_mps)
        travel = speed_mps * (self.sync_s + self.path.duration_s)
        self.return_s = self.return_time_s(u_m + travel, travel if self.moving_baseline else 0.0)
        total = self.sync_s + self.path.duration_s + self.return_s
        n = int(total * rate_hz) + 1
        q, bad, first = self.q_home.copy(), 0, -1.0
        try:
            for k in range(n):
                tp = k / rate_hz
                u = u_m + speed_mps * tp
                try:
                    q = self._setpoint(tp, u, tp, u, q)
                except (CellError, IndexError):
                    bad += 1
                    first = tp if first < 0.0 else first
        finally:
            self.sync_s, self.return_s, self._u0 = saved
        return n, bad, first

    # ------------------------------------------------------------------ servo
    def servo(self, t: float, q_measured: object) -> NDArray[np.float64]:
        """One path update: the joint setpoint (rad; m for the carriage)."""
        if self.phase in (IDLE, STOPPED):
            return self.q_setpoint.copy()
        tp = t - self.t_engage_s
        phase = self._phase_at(tp)
        if phase == RETURN and tp >= self.sync_s + self.path.duration_s + self.return_s:
            self.cycle_times_s.append(tp)
            self.phase, self.part = IDLE, -1
            self.q_setpoint = self.q_home.copy()
            return self.q_setpoint.copy()
        self.phase = phase
        try:
            self.q_setpoint = self._setpoint(tp + self.lead_s, self.part_u_m(t + self.lead_s),
                                             tp + self.rail_lead_s,
                                             self.part_u_m(t + self.rail_lead_s), self.q_setpoint)
        except (CellError, IndexError) as exc:
            self.stop(f"{self.name}: tracked path out of reach ({exc})")
        return self.q_setpoint.copy()

def tcp_down(yaw_rad: float = 0.0) -> NDArray[np.float64]:
    """part_R_tcp of a torch pointing down the part's -z, its x along the part's x turned by yaw."""
    c, s = math.cos(yaw_rad), math.sin(yaw_rad)
    return np.array([[c, s, 0.0], [s, -c, 0.0], [0.0, 0.0, -1.0]])
