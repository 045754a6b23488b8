"""Compose a continuous in-line cell (layout = "in_line", transfer.kind = "continuous").

scenario -> MjModel + ContinuousMap (cell.build.continuous_model) -> the plant with its blocks
(the belt with its encoder and sync sensor, each moving-baseline robot's rail, a seam gauge per
station) and the tracking probes -> the controllers: a tracking station per station (scan
order = line order), each driving its robot's tracking servo (the servos run at the path rate
as one `RobotGroup`). The robots wait at home above their window's start distance, with the tool
pointing down into the part, its x axis away from the robot's base (as the intermittent line's).
Robots on a continuous line share no zone: each works only inside its own tracking window.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import mujoco
import numpy as np

from cell.build.cellmap import site_pose
from cell.build.continuous_model import RAIL_HOME_M, ContinuousMap, compile_continuous
from cell.build.program import robot_base
from cell.compose.cell import event_log
from cell.compose.inline import InlineCell, _tool_orientation, line_watch, seam_path
from cell.compose.robots import RobotGroup
from cell.errors import ScenarioError, UnreachableError
from cell.kinematics.robot_kinds import kind_robot
from cell.kinematics.track import TrackRobot
from cell.scenario import Scenario
from cell.scenario.inline_schema import StationSpec
from cell.signals import SignalImage
from cell.sim.blocks.rail import RailIO
from cell.sim.blocks.seam_gauge import SeamGaugeIO
from cell.sim.blocks.tracking_belt import TrackingBeltIO
from cell.sim.continuous_plant import ContinuousPlant
from cell.sim.loop import Simulation
from cell.sim.parts import Part
from cell.sim.tracking_probe import TrackingProbe
from controllers.belt_estimate import BeltEstimate
from controllers.scan import Controllers
from controllers.tracking_path import WorkPath
from controllers.tracking_servo import BeltFrame, TrackingServo
from controllers.tracking_station import TrackingStation
from controllers.tracking_window import TrackingWindow, analytic_line

# Home: the tcp this far above the approach point of a part at the window's start distance, m
# (chosen: clear of a part's top as it arrives under the tool).
HOME_RISE_M = 0.10
# Seam sampled this finely for the tracked path (its arcs as short chords), m.
SEAM_STEP_M = 0.002
# The arm's posture the home is solved near: elbow up, wrist down (arm6's J2, J3, J5, rad).
HOME_NEAR_Q = np.array([0.0, 0.3, 0.3, 0.0, 0.9, 0.0])


@dataclass
class TrackingStationParts:
    """One station as composed: its spec, tracking servo (the robot), controller, gauge, probe."""
    spec: StationSpec
    robot: TrackingServo
    controller: TrackingStation
    gauge: SeamGaugeIO
    probe: TrackingProbe
    nest: int = -1


@dataclass
class ContinuousTransfer:
    """The continuous transfer as the in-line cell sees a transfer kind (cell.compose.inline's
    TransferBuild): its plant block (the belt), no controllers of its own (the belt never stops,
    the loader is geared to it), no line controller, its report figures (cell.report.tracking)."""
    blocks: list[Any]
    controllers: list[Any]
    belt: TrackingBeltIO
    ready: str = ""
    line: Any = None
    index_time_s: float = 0.0

    def figures(self, cell: Any, stations: dict[str, Any]) -> dict[str, Any]:
        """The `transfer` section's continuous figures (`kind` is added by the report)."""
        from cell.report.tracking import continuous_transfer
        return {k: v for k, v in continuous_transfer(cell).items() if k != "kind"}


@dataclass
class ContinuousCell(InlineCell):
    """An in-line cell with a continuous transfer (what cell.runner runs and reports)."""
    continuous: bool = True
    rails: list[RailIO] = field(default_factory=list)

    def station_times_s(self) -> dict[str, float]:
        """Each station's planned cycle on a part at its window start (sync, work, return), s."""
        v = self.scenario.transfer.speed_mps
        return {s.spec.name: s.robot.cycle_s(s.spec.x_m + s.spec.window_start_m, v)
                for s in self.stations}

    def tracking_analytic(self) -> dict[str, Any]:
        """The line's estimate: speed / pitch parts per second, where it stops holding."""
        tf = self.scenario.transfer
        v = tf.speed_mps
        rows = {}
        for s in self.stations:
            u = s.spec.x_m + s.spec.window_start_m
            rows[s.spec.name] = (s.controller.window,
                                 lambda sp, r=s.robot, u=u: r.engaged_s(u, sp),
                                 lambda sp, r=s.robot, u=u: r.cycle_s(u, sp))
        return analytic_line(v, tf.pitch_m, rows)

    def analytic(self) -> tuple[float, dict[str, float]]:
        """One part per pitch of belt travel: Tc = pitch / speed, s (while every station's work
        fits its window; `transfer.analytic` says up to which speed)."""
        tf = self.scenario.transfer
        breakdown = {f"{k}.station_s": v for k, v in self.station_times_s().items()}
        breakdown["pitch_over_speed_s"] = tf.pitch_m / tf.speed_mps
        return tf.pitch_m / tf.speed_mps, breakdown


@dataclass(frozen=True)
class _Program:
    """A station robot's kinematics and home, as the recorder and the reports look for them."""
    robot: Any
    points: dict[str, np.ndarray]


def tracked_part(plant: ContinuousPlant, servo: TrackingServo
                 ) -> Callable[[], tuple[Part, int] | None]:
    """Where the seam gauge finds the part it measures: the one the station's robot tracks."""
    def locate() -> tuple[Part, int] | None:
        part = plant.part_by_latch(servo.part) if servo.part >= 0 else None
        if part is None or part.where != "line":
            return None
        return part, plant.body_of(part)
    return locate


def _body_on_line(plant: ContinuousPlant) -> Callable[[int], int]:
    """The MuJoCo body of the part latched `i`-th while it is on the line, else -1."""
    def body(i: int) -> int:
        part = plant.part_by_latch(i)
        return plant.body_of(part) if part is not None and part.where == "line" else -1
    return body


def belt_frame(scenario: Scenario) -> BeltFrame:
    """The nominal part frame along the belt: centre on the belt's centre line, x along it."""
    from cell.build.inline_model import world_T_transfer
    T = world_T_transfer(scenario)
    tf = scenario.transfer
    origin = T[:3, 3] + np.array([0.0, 0.0, tf.height_m + float(scenario.part.size_m[2]) / 2])
    return BeltFrame(origin, T[:3, 0].copy(), T[:3, :3].copy())


def _robot_and_home(scenario: Scenario, cmap: ContinuousMap, data: mujoco.MjData, rs: Any,
                    k: int, home_T: np.ndarray) -> tuple[Any, np.ndarray]:
    """The robot's kinematics (a TrackRobot on its rail for the moving baseline) and its home
    joints: the closed-form solution at `home_T` nearest HOME_NEAR_Q."""
    rm = cmap.robots[k]
    tool = np.linalg.inv(site_pose(data, rm.flange_site)) @ site_pose(data, rm.tcp_site)
    dh = kind_robot(rs.kind, world_T_mount=robot_base(cmap, data, rs.name, rs.kind), tool=tool)
    near = HOME_NEAR_Q.copy()
    near[0] = np.arctan2(home_T[1, 3] - dh.base[1, 3], home_T[0, 3] - dh.base[0, 3]) \
        - np.arctan2(dh.base[1, 0], dh.base[0, 0])
    where = f"{scenario.source}: stations of robot {rs.name}: the home above the window start"
    if scenario.transfer.baseline == "moving":
        rail = cmap.rails[k]
        x_dir = data.xmat[rail.carriage_body].reshape(3, 3)[:, 0]
        dh = TrackRobot.on_track(dh, x_dir, rail.travel_m, name=f"{rs.kind}_on_{rail.name}")
        near = np.concatenate([[RAIL_HOME_M], near])
    try:
        sols = dh.ik(home_T, q_near=near)
    except UnreachableError as exc:
        raise ScenarioError(f"{where} is out of reach: {exc}") from None
    if not sols:
        raise ScenarioError(f"{where} is outside the joint limits")
    return dh, np.asarray(sols[0], dtype=float)


def build_continuous_cell(scenario: Scenario, recorder: Any = None) -> ContinuousCell:
    """Compose plant, servos and station controllers of a continuous in-line cell."""
    source = scenario.source or scenario.name
    cmap = compile_continuous(scenario)
    events, log = event_log(recorder)

    m = cmap.model
    data = mujoco.MjData(m)
    mujoco.mj_kinematics(m, data)
    tf, run = scenario.transfer, scenario.run
    frame = belt_frame(scenario)
    estimate = BeltEstimate(tf.encoder_resolution_m)
    robots = {r.name: (k, r) for k, r in enumerate(scenario.robots)}
    seams = {s.name: s for s in scenario.seams}
    half_x = float(scenario.part.size_m[0]) / 2
    u_latch = tf.sync_sensor_m - half_x + 0.5 * tf.speed_mps * run.scan_s
    made: dict[str, tuple[StationSpec, TrackingServo, TrackingStation]] = {}
    homes: dict[str, np.ndarray] = {}
    programs = []
    for i, st in enumerate(scenario.stations):
        k, rs = robots[st.robot]
        seam = seam_path(seams[st.seam])
        path = WorkPath(seam.samples(SEAM_STEP_M), approach_m=st.approach_m,
                        process_speed_mps=st.process_speed_mps,
                        approach_speed_mps=rs.tcp_speed_mps, accel_mps2=rs.tcp_accel_mps2)
        u0 = st.x_m + st.window_start_m
        part_R_tcp = _tool_orientation(frame.world_T_part(st.x_m), np.array(rs.base_xyz[:2]))
        home_T = np.eye(4)
        home_T[:3, :3] = frame.R @ part_R_tcp
        home_T[:3, 3] = frame.world_p(u0, path.approach_point) + np.array([0, 0, HOME_RISE_M])
        dh, q_home = _robot_and_home(scenario, cmap, data, rs, k, home_T)
        servo = TrackingServo(rs.name, dh, q_home, path, frame, estimate, part_R_tcp=part_R_tcp,
                              tcp_speed_mps=rs.tcp_speed_mps, path_rate_hz=run.path_rate_hz,
                              baseline=tf.baseline, rail_speed_mps=tf.rail_speed_mps)
        window = TrackingWindow(st.window_start_m, st.window_max_start_m, st.window_end_m)
        ctrl = TrackingStation(st.name, tf.name, st.x_m, window, servo, estimate, u_latch,
                               owns_estimate=(i == 0))
        made[st.name] = (st, servo, ctrl)
        homes[rs.name] = q_home
        programs.append(_Program(dh, {"home": q_home}))
    plant = ContinuousPlant(cmap, scenario, log,
                            np.concatenate([homes[r.name] for r in scenario.robots]))
    belt_geom = cmap.transfer.belt_geom
    belt = TrackingBeltIO(tf.name, m, plant.d, belt_geoms=(belt_geom,), speed_mps=tf.speed_mps,
                          encoder_resolution_m=tf.encoder_resolution_m,
                          world_x_dir=frame.x_dir,
                          eye_origin=data.site_xpos[cmap.transfer.sync_site].copy(),
                          half_width_m=float(m.geom_size[belt_geom][1]))
    plant.belt = belt
    rails = [RailIO(r, m, plant.d, plant.frame, {}) for r in cmap.rails]
    stations: list[TrackingStationParts] = []
    for st, servo, ctrl in made.values():
        rm = cmap.robots[robots[st.robot][0]]
        gauge = SeamGaugeIO(st.name, m, plant.d, tcp_site=rm.tcp_site,
                            locate=tracked_part(plant, servo), seam=seam_path(seams[st.seam]),
                            tolerance_mm=st.tolerance_mm, parts=plant)
        probe = TrackingProbe(m, plant.d, rm.tcp_site, servo, _body_on_line(plant),
                              tf.sync_tolerance_mm / 1000.0)
        stations.append(TrackingStationParts(st, servo, ctrl, gauge, probe))
    plant.blocks = [belt, *rails, *(s.gauge for s in stations)]
    seen: dict[str, int] = {s.spec.name: 0 for s in stations}

    def missed() -> list[tuple[int, str, str]]:
        """The parts the stations missed since the last scan: (latch index, station, cause)."""
        out = []
        for s in stations:
            log = s.controller.missed_log
            out += [(p, s.spec.name, cause) for p, cause in log[seen[s.spec.name]:]]
            seen[s.spec.name] = len(log)
        return out

    plant.missed = missed
    controllers = Controllers([s.controller for s in stations])
    image = SignalImage()
    plant.declare(image)
    controllers.declare(image)
    controllers.check_signals(image)
    servo_group = RobotGroup(servos_in_robot_order(stations, scenario))
    sim = Simulation(plant, image, servo_group, [controllers], scan_s=run.scan_s,
                     path_rate_hz=run.path_rate_hz, source=source, watch=line_watch(cmap),
                     recorder=recorder, io_blocks=[s.probe for s in stations],
                     skip_quiescent=False)
    transfer = ContinuousTransfer([belt], [], belt)
    return ContinuousCell(scenario=scenario, cmap=cmap, plant=plant, image=image,
                          controllers=controllers, sim=sim, stations=stations, transfer=transfer,
                          zones=[], events=events, programs=programs, rails=rails)


def servos_in_robot_order(stations: list[TrackingStationParts],
                          scenario: Scenario) -> list[TrackingServo]:
    """The stations' servos ordered as their robots are in the scenario (the plant's joints)."""
    by_robot = {s.robot.name: s.robot for s in stations}
    return [by_robot[r.name] for r in scenario.robots]
