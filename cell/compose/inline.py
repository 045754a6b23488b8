"""Compose an in-line cell from its scenario (layout = "in_line"): model, blocks, controllers.

scenario -> MjModel + InlineMap (cell.build.inline_model) -> the plant with its blocks (the
transfer's, a seam gauge per station) -> the controllers in scan order: the transfer's, the
arbiters of shared zones, each station's, each station robot's program, the line's. The
transfer is built by its kind's builder in `TRANSFERS` (the intermittent walking beam here); a
builder gives the transfer's blocks and controllers and the signal that tells a station a part
may be worked (`ready`). A station's robot gets its part frame as data (`PartFrame`: the nest's
fixed pose for a part registered by stops). Neighbouring stations whose robots' working paths
come within `ZONE_CLEARANCE_M` of each other along the line share a zone (controllers.zone).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import mujoco
import numpy as np

from cell.build.cellmap import site_pose
from cell.build.frames import rot_x, rot_z
from cell.build.inline_model import InlineMap, compile_inline, world_T_transfer
from cell.build.program import robot_base
from cell.compose.cell import event_log, robot_limits
from cell.compose.robots import RobotGroup
from cell.errors import CellError, ScenarioError
from cell.io_inline import nest_signal
from cell.report.stations import intermittent_figures
from cell.kinematics.robot_kinds import kind_robot
from cell.scenario import Scenario
from cell.scenario.inline_schema import SeamSpec, StationSpec
from cell.scenario.nsync_check import program_of
from cell.signals import SignalImage
from cell.sim.blocks.base import DeviceIO
from cell.sim.blocks.seam_gauge import SeamGaugeIO
from cell.sim.blocks.seam_gauge_typed import TypedSeamGaugeIO
from cell.sim.blocks.walking_beam import WalkingBeamIO, index_time_s
from cell.sim.inline_plant import InlinePlant
from cell.sim.loop import Simulation
from cell.trajectory.seam_path import SeamPath
from controllers.inline_line import LineConfig, LineController
from controllers.inline_station import StationConfig, StationController
from controllers.scan import Controllers
from controllers.seam_robot import FixedPartFrame, PartFrame, SeamRobot, StationProgram
from controllers.seam_robot_tagged import TaggedSeamRobot
from controllers.transfer_intermittent import IntermittentTransfer, TransferConfig
from controllers.zone import ZoneArbiter, ZoneConfig

# Two robots' working paths closer than this along the line share a zone: the tool and the
# forearm around the tcp (arm6's forearm and the nozzle, about 0.15 m each side; chosen).
ZONE_CLEARANCE_M = 0.15
# A zone's box reaches this far across the line either side of its centreline, and up to
# ZONE_TOP_M: the space over the parts where two arms can meet (home stands outside it).
ZONE_HALF_WIDTH_M = 0.35
ZONE_TOP_M = 2.0


@dataclass
class TransferBuild:
    """What a transfer kind's builder adds to the line.

    `blocks`: its plant blocks (read and written before the stations' gauges); `controllers`:
    its controllers, scanned first; `ready`: the signal that lets a station work the part at its
    nest; `line`: the line controller, scanned last (it sees every station's done); `figures`:
    the kind's own figures for the report's `transfer` section, from the run (cell, stations
    section); `analytic`: the line's analytic cycle and its breakdown from the stations' planned
    times (s); `index_time_s`: the transfer's own share of the cycle (s), 0 where it has none.
    """
    blocks: list[DeviceIO]
    controllers: list[Any]
    ready: str
    line: Any
    figures: Callable[[Any, dict[str, Any]], dict[str, Any]]
    analytic: Callable[[dict[str, float]], tuple[float, dict[str, float]]]
    index_time_s: float = 0.0


def _intermittent(scenario: Scenario, cmap: InlineMap, nests: tuple[str, ...],
                  plant: InlinePlant, stations: tuple[str, ...]) -> TransferBuild:
    """The walking beam, its controller and the indexing line's controller."""
    tf = scenario.transfer
    beam = WalkingBeamIO(cmap.transfer, cmap.model, plant.d, plant.frame, pitch_m=tf.pitch_m,
                         lift_m=tf.lift_m, speed_mps=tf.speed_mps, accel_mps2=tf.accel_mps2,
                         lift_speed_mps=tf.lift_speed_mps, nests=nests)
    index_s = index_time_s(tf.pitch_m, tf.lift_m, tf.speed_mps, tf.accel_mps2,
                           tf.lift_speed_mps)
    nest_of = {st.name: int(round(st.x_m / tf.pitch_m)) for st in scenario.stations}
    mix = tuple((pt.name, pt.share) for pt in scenario.part_types)
    line = LineController(LineConfig(tf.name, stations, nests[0], nests[-1], part_types=mix,
                                     seed=scenario.run.seed,
                                     station_nests=tuple(nest_of[s] for s in stations),
                                     nests=len(nests)))

    def analytic(times: dict[str, float]) -> tuple[float, dict[str, float]]:
        breakdown = {f"{k}.station_s": v for k, v in times.items()}
        breakdown["index_s"] = index_s
        return max(times.values()) + index_s, breakdown

    return TransferBuild([beam], [IntermittentTransfer(TransferConfig(tf.name))],
                         f"{tf.name}.in_position", line, intermittent_figures, analytic, index_s)


# The transfer kinds built, by `transfer.kind`: builder(scenario, cmap, nest signals, plant,
# station names in line order) -> TransferBuild.
TRANSFERS: dict[str, Callable[..., TransferBuild]] = {"intermittent": _intermittent}


@dataclass
class StationParts:
    """One station as composed: its spec, nest, robot program and controllers."""
    spec: StationSpec
    nest: int
    robot: SeamRobot
    controller: StationController
    gauge: SeamGaugeIO
    frame: PartFrame


@dataclass
class InlineCell:
    """Everything one run of an in-line cell needs (what cell.runner runs and reports)."""
    scenario: Scenario
    cmap: InlineMap
    plant: InlinePlant
    image: SignalImage
    controllers: Controllers
    sim: Simulation
    stations: list[StationParts]
    transfer: TransferBuild
    zones: list[ZoneConfig]
    events: list[dict[str, Any]] = field(default_factory=list)
    programs: list[Any] = field(default_factory=list)
    safety: None = None
    inline: bool = True

    @property
    def line(self) -> Any:
        """The line controller (the transfer kind's)."""
        return self.transfer.line

    @property
    def robots(self) -> list[SeamRobot]:
        return [s.robot for s in self.stations]

    @property
    def robot(self) -> SeamRobot:
        return self.stations[0].robot

    def station_times_s(self) -> dict[str, float]:
        """Each station's planned program time from home, s (the robot's motion)."""
        return {s.spec.name: s.robot.program_duration_s() for s in self.stations}

    def analytic(self) -> tuple[float, dict[str, float]]:
        """The transfer kind's analytic cycle from the stations' planned times (intermittent:
        Tc = max(station times) + index time, the lecture notes' synchronous line), s."""
        return self.transfer.analytic(self.station_times_s())


@dataclass(frozen=True)
class _Program:
    """A station robot's kinematics and home, as the recorder and the reports look for them."""
    robot: Any
    points: dict[str, np.ndarray]


def seam_path(spec: SeamSpec) -> SeamPath:
    """The seam's path from its scenario table."""
    return SeamPath(spec.start, [(s.kind, s.to, s.via if s.kind == "arc" else None)
                                 for s in spec.segments])


def _home(rs: Any, model: mujoco.MjModel) -> np.ndarray:
    """The robot's home: `home_deg`, else its model's home keyframe turned by `home_yaw_deg`."""
    if rs.home_deg:
        return np.radians(np.array(rs.home_deg, dtype=float))
    key = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_KEY, f"{rs.name}/home")
    q = np.array(model.key_qpos[key][:6]) if key >= 0 else np.zeros(6)
    q[0] = np.radians(rs.home_yaw_deg)
    return q


def _tool_orientation(nest_T: np.ndarray, base_xy: np.ndarray) -> np.ndarray:
    """part_R_tcp: the tool axis down into the part, its x axis pointing away from the robot's
    base (the wrist then works near J4 = J6 = 0)."""
    away = nest_T[:2, 3] - base_xy
    yaw_world = float(np.arctan2(away[1], away[0]))
    world_R = rot_z(yaw_world) @ rot_x(np.pi)
    return nest_T[:3, :3].T @ world_R


def _extent(pr: StationProgram, frame: PartFrame,
            transfer_T_world: np.ndarray) -> tuple[float, float]:
    """The span along the transfer of the station's working path (approach, seam, depart)."""
    up = pr.part_R_tcp[:, 2] * -pr.approach_m
    pts = np.vstack([pr.seam.samples(0.01), pr.seam.start + up, pr.seam.end + up])
    world = pts @ frame.at(0.0)[:3, :3].T + frame.at(0.0)[:3, 3]
    x = world @ transfer_T_world[:3, :3].T[:, 0] + transfer_T_world[0, 3]
    return float(x.min()), float(x.max())


def _zones(scenario: Scenario, stations: list[tuple[StationSpec, StationProgram, PartFrame]]
           ) -> dict[str, tuple[ZoneConfig, np.ndarray, np.ndarray, tuple[str, str]]]:
    """Shared zones of neighbouring stations whose working spans come within the clearance."""
    T = world_T_transfer(scenario)
    inv = np.linalg.inv(T)
    spans = sorted(((*_extent(pr, f, inv), st.name, st.robot) for st, pr, f in stations))
    out = {}
    for (a0, a1, sa, ra), (b0, b1, sb, rb) in zip(spans, spans[1:]):
        if b0 - a1 >= 2 * ZONE_CLEARANCE_M:
            continue
        name = f"zone_{sa}_{sb}"
        lo_x, hi_x = min(a0, b0) - ZONE_CLEARANCE_M, max(a1, b1) + ZONE_CLEARANCE_M
        if abs(np.sin(np.radians(scenario.transfer.yaw_deg))) > 1e-9 or \
                abs(np.cos(np.radians(scenario.transfer.yaw_deg)) - 1.0) > 1e-9:
            raise ScenarioError(f"{scenario.source}: transfer.yaw_deg: neighbouring stations "
                                f"{sa} and {sb} share a zone, which is laid out for a transfer "
                                "along the world x axis; expected 0")
        y0 = T[1, 3]
        lo = np.array([lo_x + T[0, 3], y0 - ZONE_HALF_WIDTH_M, 0.0])
        hi = np.array([hi_x + T[0, 3], y0 + ZONE_HALF_WIDTH_M, ZONE_TOP_M])
        out[name] = (ZoneConfig(name, (ra, rb)), lo, hi, (sa, sb))
    return out


def build_inline_cell(scenario: Scenario, recorder: Any = None) -> InlineCell:
    """Compose plant, programs and controllers of an in-line cell."""
    source = scenario.source or scenario.name
    if scenario.transfer.kind == "continuous":   # tracking stations, not nests: its own composition
        from cell.compose.continuous import build_continuous_cell
        return build_continuous_cell(scenario, recorder)
    if scenario.transfer.kind == "non_synchronous":    # carriers: cell.compose.inline_nsync
        from cell.compose.inline_nsync import build_nsync_cell
        return build_nsync_cell(scenario, recorder)
    builder = TRANSFERS.get(scenario.transfer.kind)
    if builder is None:
        raise ScenarioError(f"{source}: transfer.kind: '{scenario.transfer.kind}' is not built "
                            f"in this version; expected one of {', '.join(sorted(TRANSFERS))}")
    cmap = compile_inline(scenario)
    events, log = event_log(recorder)

    m = cmap.model
    data = mujoco.MjData(m)
    mujoco.mj_kinematics(m, data)
    robots_by_name = {r.name: r for r in scenario.robots}
    maps = {rm.name: rm for rm in cmap.robots}
    seams = {s.name: s for s in scenario.seams}
    tf = scenario.transfer
    homes = [_home(rs, m) for rs in scenario.robots]
    plant = InlinePlant(cmap, scenario, log, np.concatenate(homes))
    home_of = dict(zip((r.name for r in scenario.robots), homes))
    planned: list[tuple[StationSpec, StationProgram, PartFrame, int, Any]] = []
    for st in scenario.stations:
        rs = robots_by_name[st.robot]
        nest = int(round(st.x_m / tf.pitch_m))
        frame = FixedPartFrame(cmap.nests[nest])
        program = StationProgram(st.name, seam_path(seams[st.seam]), st.process_speed_mps,
                                 st.approach_m,
                                 _tool_orientation(cmap.nests[nest], np.array(rs.base_xyz[:2])))
        planned.append((st, program, frame, nest, rs))
    zones = _zones(scenario, [(st, pr, f) for st, pr, f, _, _ in planned])
    made: list[tuple[StationSpec, SeamRobot, PartFrame, int]] = []
    programs = []
    zone_of: dict[str, tuple[str, ...]] = {}
    for st, program, frame, nest, rs in planned:
        rm = maps[rs.name]
        tool = np.linalg.inv(site_pose(data, rm.flange_site)) @ site_pose(data, rm.tcp_site)
        dh = kind_robot(rs.kind, world_T_mount=robot_base(cmap, data, rs.name, rs.kind), tool=tool)
        own = {name: (lo, hi) for name, (cfg, lo, hi, _) in zones.items() if rs.name in cfg.robots}
        zone_of[st.name] = tuple(own)
        vmax, amax, _ = robot_limits(scenario, rs)
        kw = dict(tcp_speed_mps=rs.tcp_speed_mps, tcp_accel_mps2=rs.tcp_accel_mps2,
                  path_rate_hz=scenario.run.path_rate_hz, zones=own)
        if scenario.part_types:   # a mix: the program of the type the line tracks at the nest
            by_type = {pt.name: (dataclasses.replace(program, seam=seam_path(
                seams[program_of(st, pt.name)])), frame) for pt in scenario.part_types}
            robot = TaggedSeamRobot(rs.name, dh, vmax, amax, home_of[rs.name], program, frame,
                                    programs=by_type, tag_signal=f"{tf.name}.{st.name}.tag", **kw)
        else:
            robot = SeamRobot(rs.name, dh, vmax, amax, home_of[rs.name], program, frame, **kw)
        for kind in getattr(robot, "programs", {None: None}):
            try:   # every station's program (each type's) planned once: its approach in reach
                if kind is not None:
                    robot.select(kind)
                robot.plan(0.0, robot.q_home)
            except CellError as exc:
                k = [s.name for s in scenario.stations].index(st.name)
                key = f"programs.{kind}" if kind in st.programs else "seam"
                raise ScenarioError(f"{source}: stations[{k}].{key}: {exc}") from None
        robot.program, robot.frame = program, frame
        made.append((st, robot, frame, nest))
        programs.append(_Program(dh, {"home": home_of[rs.name]}))
    n_nests = len(cmap.nests)
    at_station = {nest: st.name for st, _, _, nest in made}
    nest_sigs = tuple(nest_signal(tf.name, k, at_station.get(k)) for k in range(n_nests))
    transfer = builder(scenario, cmap, nest_sigs, plant, tuple(st.name for st, *_ in made))
    stations: list[StationParts] = []
    for st, robot, frame, nest in made:
        rm = maps[robot.name]
        if scenario.part_types:
            gauge = TypedSeamGaugeIO(st.name, m, plant.d, tcp_site=rm.tcp_site,
                                     locate=lambda k=nest: plant.part_at(k),
                                     seams_by_type={t: pr.seam for t, (pr, _) in
                                                    robot.programs.items()},
                                     tag_signal=f"{tf.name}.{st.name}.tag",
                                     tolerance_mm=st.tolerance_mm, parts=plant)
        else:
            gauge = SeamGaugeIO(st.name, m, plant.d, tcp_site=rm.tcp_site,
                                locate=lambda k=nest: plant.part_at(k), seam=robot.program.seam,
                                tolerance_mm=st.tolerance_mm, parts=plant)
        ctrl = StationController(StationConfig(st.name, robot.name, transfer.ready,
                                               zone_of[st.name]))
        stations.append(StationParts(st, nest, robot, ctrl, gauge, frame))
    plant.blocks = [*transfer.blocks, *(s.gauge for s in stations)]
    # Scan order: the transfer, the zones' arbiters, the stations, their robots, the line
    # (controllers.inline_line: no scan lost between a station's done and the next index).
    controllers = Controllers([*transfer.controllers,
                               *(ZoneArbiter(cfg) for cfg, *_ in zones.values()),
                               *(s.controller for s in stations), *(s.robot for s in stations),
                               transfer.line])
    image = SignalImage()
    plant.declare(image)
    controllers.declare(image)
    controllers.check_signals(image)
    servo = RobotGroup([s.robot for s in stations])
    sim = Simulation(plant, image, servo, [controllers], scan_s=scenario.run.scan_s,
                     path_rate_hz=scenario.run.path_rate_hz, source=source,
                     watch=line_watch(cmap), recorder=recorder, skip_quiescent=False)
    kind = InlineCell
    if scenario.part_types:   # a mix of part types: cell.compose.inline_mix
        from cell.compose.inline_mix import MixInlineCell
        kind = MixInlineCell
    return kind(scenario, cmap, plant, image, controllers, sim, stations, transfer,
                [cfg for cfg, *_ in zones.values()], events, programs)


def line_watch(cmap: Any) -> tuple[np.ndarray, dict[int, str]]:
    """Geom -> group for the contact check of a line's map (an intermittent or a continuous
    one: `model`, `part_bodies`, `robots`, `transfer.bodies`): each robot with its nozzle (and
    carriage) a group of its own (named "robot"), the transfer, the parts."""
    m = cmap.model
    mask = np.zeros(m.ngeom, dtype=np.int8)
    names = {1: "transfer", 2: "part"}
    parts = {int(b) for b in cmap.part_bodies}
    group_of: dict[int, int] = {}
    for k, rm in enumerate(cmap.robots):
        g = 3 + k
        names[g] = "robot"
        root = min(rm.bodies)
        group_of.update({b: g for b in rm.bodies if b != root})
    for g in range(m.ngeom):
        b = int(m.geom_bodyid[g])
        if b in group_of:
            mask[g] = group_of[b]
        elif b in cmap.transfer.bodies:
            mask[g] = 1
        elif b in parts:
            mask[g] = 2
    return mask, names
