"""Compose a non-synchronous (power-and-free) in-line cell: transfer.kind = "non_synchronous".

scenario -> MjSpec (the floor, the carrier loop `cell.devices.carrier_loop` at the transfer's
place, each robot on its pedestal with its nozzle) -> the plant (`cell.sim.carrier_plant`) with
the loop's block and a seam gauge per station -> the controllers in scan order: the load
station, each station's stop (gate, lift-and-locate, program by tag), the two elevators, the
arbiters of shared zones, each station's controller (`controllers.inline_station`, started by
its stop's `work_start` and answering with its `done`), each station robot (`TaggedSeamRobot`:
its program by the tag). The cell is an `InlineCell` (run, report and recording as the other
in-line cells) whose `analytic` is the bottleneck station's mean time over the mix.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np

from cell.build.cellmap import site_pose
from cell.build.frames import yaw_quat
from cell.build.inline_model import (LineRobots, _robot, add_pedestal_robots, compile_line,
                                     line_spec, world_T_transfer)
from cell.build.program import robot_base
from cell.compose.cell import event_log, robot_limits
from cell.compose.inline import (InlineCell, StationParts, TransferBuild, _home,
                                 _tool_orientation, _zones, seam_path)
from cell.compose.robots import RobotGroup
from cell.report.nsync_report import nsync_transfer_section
from cell.devices import attach_device
from cell.devices import carrier_geometry as G
from cell.devices.carrier_loop import build_carrier_loop
from cell.errors import CellError, ScenarioError
from cell.kinematics.robot_kinds import kind_robot
from cell.scenario import Scenario
from cell.scenario.nsync_check import geometry, program_of
from cell.signals import SignalImage
from cell.sim.blocks.carrier_loop import GATE_TIME_S, CarrierLoopIO, PartLook
from cell.sim.blocks.carrier_seam_gauge import CarrierSeamGaugeIO
from cell.sim.carrier_plant import CarrierPlant
from cell.sim.loop import Simulation
from controllers.carrier_load import LoadConfig, LoadController
from controllers.carrier_station import StationStopConfig, StationStopController
from controllers.carrier_units import UnitConfig, UnitController
from controllers.inline_station import StationConfig, StationController
from controllers.scan import Controllers
from controllers.seam_robot import FixedPartFrame, StationProgram
from controllers.seam_robot_tagged import TaggedSeamRobot
from controllers.zone import ZoneArbiter

# A passing lug blocks a buffer-full beam for lug / speed; the PLC calls the buffer full after
# this many times that (a standing lug).
FULL_DEBOUNCE_LUGS = 3.0


def handling_time_s(scenario: Scenario) -> float:
    """Carrier exchange at a station, s: lift down, gate down, the next carrier up one pitch,
    gate up, lift up (the element times of the loop's devices)."""
    tf = scenario.transfer
    return 2 * tf.lift_time_s + 2 * GATE_TIME_S + tf.pitch_m / tf.speed_mps


def shares(scenario: Scenario) -> dict[str, float]:
    """The mix: each part type's share, normalised to 1."""
    total = sum(pt.share for pt in scenario.part_types)
    return {pt.name: pt.share / total for pt in scenario.part_types}


def bottleneck_estimate(handling_s: float) -> Any:
    """The line's analytic cycle from each station's mean time over the mix (s): Tc = the
    bottleneck's (buffers decouple the stations: each works at its own pace, the slowest sets
    the line's)."""
    def analytic(times: dict[str, float]) -> tuple[float, dict[str, float]]:
        breakdown = {f"{k}.mean_station_s": v for k, v in times.items()}
        breakdown["handling_s"] = handling_s
        return max(times.values()), breakdown
    return analytic


def _spec(scenario: Scenario, geo: G.LoopGeometry) -> mujoco.MjSpec:
    tf = scenario.transfer
    spec = line_spec(scenario)
    attach_device(spec, build_carrier_loop(geo), f"{tf.name}/", pos=(*tf.start_xy, 0.0),
                  quat=tuple(yaw_quat(np.radians(tf.yaw_deg))))
    add_pedestal_robots(spec, scenario)
    return spec


@dataclass
class CarrierLineMap(LineRobots):
    """Ids of the compiled line the plant, the recorder and the reports look up."""
    model: mujoco.MjModel
    robots: list[Any]
    part_geoms: np.ndarray          # each carrier's part box
    station_poses: list[np.ndarray]  # world_T_part of a located carrier's part (nominal type)
    nests: list[np.ndarray]
    machines: tuple = ()

    def working_points(self) -> np.ndarray:
        """World points the 3D view opens on: the robots' bases and the stations."""
        d = mujoco.MjData(self.model)
        mujoco.mj_kinematics(self.model, d)
        roots = [min(r.bodies) for r in self.robots]
        return np.vstack([d.xpos[roots], [T[:3, 3] for T in self.station_poses]])


def located_part_pose(scenario: Scenario, x_m: float, height_m: float) -> np.ndarray:
    """world_T_part of a part `height_m` high on a carrier located at x_m along the transfer."""
    tf = scenario.transfer
    local = np.eye(4)
    local[:3, 3] = (x_m, 0.0, tf.height_m + G.LIFT_CLEAR_M + G.PLATE_THICKNESS_M + height_m / 2)
    return world_T_transfer(scenario) @ local


@dataclass
class CarrierLineCell(InlineCell):
    """An in-line cell with non-synchronous transfer (see the module docstring)."""
    stops: tuple[StationStopController, ...] = ()
    load: LoadController | None = None
    units: tuple[UnitController, ...] = ()
    loop: CarrierLoopIO | None = None

    def type_times_s(self) -> dict[str, dict[str, float]]:
        """Planned program time per station and part type (robot motion from home), s."""
        out: dict[str, dict[str, float]] = {}
        for st in self.stations:
            robot = st.robot
            out[st.spec.name] = {t: (robot.program_duration_for(t) if t in robot.programs
                                     else 0.0) for t in shares(self.scenario)}
        return out

    def station_times_s(self) -> dict[str, float]:
        """Each station's mean time over the mix: its programs and a carrier exchange each, s."""
        mix, h = shares(self.scenario), handling_time_s(self.scenario)
        return {st: sum(mix[t] * (v + h) for t, v in times.items())
                for st, times in self.type_times_s().items()}


    def check_programs(self) -> list[str]:
        """`workcell check`'s line per station and part type: each program planned from home;
        ScenarioError naming the station's program when it cannot be planned."""
        out = []
        for k, st in enumerate(self.stations):
            robot = st.robot
            for kind in shares(self.scenario):
                if kind not in robot.programs:
                    out.append(f"  station {st.spec.name} ({robot.name}), part type {kind}: "
                               "no program (passes)")
                    continue
                seam_name = st.spec.programs.get(kind, st.spec.seam)
                keep = (robot.program, robot.frame)
                robot.select(kind)
                try:
                    robot.plan(0.0, robot.q_home)
                except CellError as exc:
                    key = f"programs.{kind}" if kind in st.spec.programs else "seam"
                    raise ScenarioError(f"{self.scenario.source}: stations[{k}].{key}: "
                                        f"{exc}") from None
                finally:
                    unreachable = robot.planned_unreachable
                    seam = robot.program.seam
                    robot.program, robot.frame = keep
                out.append(f"  station {st.spec.name} ({robot.name}), part type {kind}: seam "
                           f"{seam_name} {seam.length * 1000:.0f} mm at "
                           f"{st.spec.process_speed_mps * 1000:g} mm/s, {unreachable} seam "
                           "points out of reach")
        return out

    def describe_programs(self) -> tuple[list[str], str]:
        """Each station robot's program per part type with the planned time of every move,
        and the analytic estimate (what `workcell sequence` prints)."""
        rate = self.scenario.run.path_rate_hz
        out = []
        for st in self.stations:
            robot = st.robot
            rows = [f"robot {robot.name} at station {st.spec.name}: program by the tag's part type"]
            for kind in shares(self.scenario):
                if kind not in robot.programs:
                    rows.append(f"  part type {kind}: no program (the carrier passes)")
                    continue
                keep = (robot.program, robot.frame)
                robot.select(kind)
                try:
                    phases = robot.plan(0.0, robot.q_home)
                finally:
                    robot.program, robot.frame = keep
                seam = st.spec.programs.get(kind, st.spec.seam)
                rows.append(f"  part type {kind}: seam {seam}")
                total = 0.0
                for p in phases:
                    t = (len(p.q) - 1) / rate
                    total += t
                    rows.append(f"    {p.name:<12}  {'on' if p.process else '-':<7}  {t:6.3f}")
                rows.append(f"    station time (robot motion): {total:.3f} s")
            out.append("\n".join(rows))
        estimate, breakdown = self.analytic()
        parts = ", ".join(f"{k} {v:.2f}" for k, v in breakdown.items())
        tail = (f"analytic cycle Tc = the bottleneck's mean over the mix of (program + carrier "
                f"exchange) = {estimate:.2f} s ({parts})")
        return out, tail


def build_nsync_cell(scenario: Scenario, recorder: Any = None) -> CarrierLineCell:
    """Compose plant, programs and controllers of a non-synchronous in-line cell."""
    source = scenario.source or scenario.name
    tf = scenario.transfer
    geo = geometry(scenario)
    m = compile_line(_spec(scenario, geo), scenario, "the in-line cell")
    events, log = event_log(recorder)

    p = f"{tf.name}/"
    robot_maps = [_robot(m, r.name) for r in scenario.robots]
    part_geoms = np.array([m.geom(f"{p}part{k}").id for k in range(tf.carriers)])
    mix = shares(scenario)
    nominal = max(pt.size_m[2] for pt in scenario.part_types)
    poses = [located_part_pose(scenario, st.x_m, nominal) for st in scenario.stations]
    cmap = CarrierLineMap(m, robot_maps, part_geoms, poses, poses)
    homes = [_home(rs, m) for rs in scenario.robots]
    plant = CarrierPlant(m, log, np.concatenate(homes), cmap.robot_qpos, cmap.robot_act,
                         tf.carriers)
    data = mujoco.MjData(m)
    mujoco.mj_kinematics(m, data)
    looks = {pt.name: PartLook(tuple(pt.size_m), tuple(pt.rgba)) for pt in scenario.part_types}
    loop = CarrierLoopIO(tf.name, m, plant.d, plant.frame, geo=geo, prefix=p,
                         lift_time_s=tf.lift_time_s, looks=looks)
    plant.loop = loop
    plant.finish_x_m = scenario.stations[-1].x_m + tf.pitch_m
    seams = {s.name: seam_path(s) for s in scenario.seams}
    robots_by_name = {r.name: r for r in scenario.robots}
    home_of = dict(zip((r.name for r in scenario.robots), homes))
    heights = {pt.name: pt.size_m[2] for pt in scenario.part_types}
    planned = []
    for st, T in zip(scenario.stations, poses):
        rs = robots_by_name[st.robot]
        R = _tool_orientation(T, np.array(rs.base_xyz[:2]))
        by_type = {}
        for t in mix:
            seam = program_of(st, t)
            if seam:
                by_type[t] = (StationProgram(st.name, seams[seam], st.process_speed_mps,
                                             st.approach_m, R),
                              FixedPartFrame(located_part_pose(scenario, st.x_m, heights[t])))
        first = next(iter(by_type.values()), None)
        if first is None:
            first = (StationProgram(st.name, seams[st.seam] if st.seam in seams else
                                    next(iter(seams.values())), st.process_speed_mps,
                                    st.approach_m, R), FixedPartFrame(T))
        planned.append((st, first, by_type, rs))
    zones = _zones(scenario, [(st, first[0], first[1]) for st, first, _, _ in planned])
    stations: list[StationParts] = []
    stop_names = (*(s.name for s in scenario.stations), "end")
    end_cap = int((geo.stop("end").face_x_m - geo.stop(stop_names[-2]).face_x_m) // tf.pitch_m)
    caps = [tf.buffer_capacity + 1] * len(scenario.stations) + [end_cap]
    debounce = FULL_DEBOUNCE_LUGS * G.LUG_LENGTH_M / tf.speed_mps
    stops: list[StationStopController] = []
    for i, (st, first, by_type, rs) in enumerate(planned):
        rm = robot_maps[scenario.robots.index(rs)]
        tool = np.linalg.inv(site_pose(data, rm.flange_site)) @ site_pose(data, rm.tcp_site)
        dh = kind_robot(rs.kind, world_T_mount=robot_base(cmap, data, rs.name, rs.kind), tool=tool)
        own = {name: (lo, hi) for name, (cfg, lo, hi, _) in zones.items() if rs.name in cfg.robots}
        vmax, amax, _ = robot_limits(scenario, rs)
        robot = TaggedSeamRobot(rs.name, dh, vmax, amax, home_of[rs.name], first[0], first[1],
                                tcp_speed_mps=rs.tcp_speed_mps, tcp_accel_mps2=rs.tcp_accel_mps2,
                                path_rate_hz=scenario.run.path_rate_hz, zones=own,
                                programs=by_type, tag_signal=f"{tf.name}.{st.name}.tag")
        gauge = CarrierSeamGaugeIO(st.name, m, plant.d, tcp_site=rm.tcp_site,
                                   locate=lambda k=i: plant.part_at(k),
                                   tolerance_mm=st.tolerance_mm, parts=plant,
                                   seams=seams, program_signal=f"{tf.name}.{st.name}.program")
        work = {t: program_of(st, t) for t in mix if program_of(st, t)}
        stop = StationStopController(StationStopConfig(
            tf.name, st.name, stop_names[i + 1], caps[i + 1], stop_names[i + 1] != "end", work,
            debounce, start_signal=f"{tf.name}.{st.name}.work_start", done_signal=f"{st.name}.done"))
        stops.append(stop)
        ctrl = StationController(StationConfig(st.name, robot.name,
                                               f"{tf.name}.{st.name}.work_start",
                                               tuple(z for z in own)))
        stations.append(StationParts(st, i, robot, ctrl, gauge, first[1]))
    load = LoadController(LoadConfig(tf.name, tuple(mix.items()), stop_names[0], caps[0],
                                     tf.load_time_s, 0, scenario.run.seed,
                                     debounce))
    units = (UnitController(UnitConfig(tf.name, "end", "end", True, +1,
                                       f"{tf.name}.landing_occupied")),
             UnitController(UnitConfig(tf.name, "start", "return", False, -1,
                                       f"{tf.name}.entry_occupied")))
    plant.blocks = [loop, *(s.gauge for s in stations)]
    transfer = TransferBuild([loop], [load, *stops, *units], "", None, nsync_transfer_section,
                             bottleneck_estimate(handling_time_s(scenario)),
                             handling_time_s(scenario))
    controllers = Controllers([load, *stops, *units,
                               *(ZoneArbiter(cfg) for cfg, *_ in zones.values()),
                               *(s.controller for s in stations), *(s.robot for s in stations)])
    image = SignalImage()
    plant.declare(image)
    controllers.declare(image)
    controllers.check_signals(image)
    servo = RobotGroup([s.robot for s in stations])
    sim = Simulation(plant, image, servo, [controllers], scan_s=scenario.run.scan_s,
                     path_rate_hz=scenario.run.path_rate_hz, source=source,
                     watch=_watch(m, robot_maps), recorder=recorder, skip_quiescent=False)
    programs = [_Program(st.robot.robot, {"home": st.robot.q_home}) for st in stations]
    return CarrierLineCell(scenario, cmap, plant, image, controllers, sim, stations, transfer,
                           [cfg for cfg, *_ in zones.values()], events, programs,
                           stops=tuple(stops), load=load, units=units, loop=loop)


@dataclass(frozen=True)
class _Program:
    """A station robot's kinematics and home, as the recorder looks for them."""
    robot: Any
    points: dict[str, np.ndarray]


def _watch(m: mujoco.MjModel, robots: list[Any]) -> tuple[np.ndarray, dict[int, str]]:
    """Geom -> group for the contact check: each robot with its nozzle a group of its own."""
    mask = np.zeros(m.ngeom, dtype=np.int8)
    names = {1: "transfer"}
    for k, rm in enumerate(robots):
        names[3 + k] = "robot"
        root = min(rm.bodies)
        for g in range(m.ngeom):
            b = int(m.geom_bodyid[g])
            if b in rm.bodies and b != root:
                mask[g] = 3 + k
    for g in range(m.ngeom):
        if mask[g] == 0 and m.geom_bodyid[g] != 0:
            mask[g] = 1
    return mask, names
