"""Safety devices of the mobile cell, laid out around the whole floor track (the seventh axis).

The hazard zone of a robot on a track is everything its arm reaches from any track position: the
travel from the track's start to its end, widened by the arm's reach R (`robot_reach_m`: arm6's
chain, the longest tool and a held part) on every side, both ends included. The guarding is sized
from it and from the devices the robot serves (machines, pallets, the conveyor: they stand inside
the guard), not from the fixed cell's square defaults:
- a rectangular perimeter fence (cell.devices.fence, `depth_m`) whose posts' inner faces stand
  `FENCE_CLEARANCE_M` beyond that zone and those devices, sides along the world axes (the track
  runs along one of them); its side with the light curtain stands farther out where ISO 13855
  asks for more: at S = K T + C from the zone, T measured for the arm and the carriage
  (`track_stopping`);
- the interlocked gate on `gate_side` (the cell's entry) and the loading opening with its light
  curtain on `curtain_side` (the operator's access), each at its `*_offset_m` from the middle of
  its side, as in the fixed cell (cell.build.safety_layout);
- rows of floor mats (the warning zone) outside the fence along the sides the operator
  approaches: the curtain's side and the long side on the pallet's side of the track (where the
  operator swaps pallets), each row from corner to corner of its side, in equal mats of at most
  `MAT_MAX_LENGTH_M`, `MAT_DEPTH_M` deep; the mats of all rows are one mat system, one output.
`track_guarding` computes this from the compiled cell without the guarding (the machines' and
pallets' geoms, the robot's tool), `add_track_safety` adds it to the cell's spec.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import mujoco
import numpy as np

from cell.build.frames import yaw_quat
from cell.build.safety_layout import (CURTAIN, FENCE, OPERATOR, _NORMAL, _TANGENT, _cut_opening,
                                      _local_gap, _rot, curtain_geometry, fence_yaw_deg,
                                      robot_reach_m)
from cell.devices.fence import GATE_WIDTH_M, POST_SIDE_M, FenceGeometry, build_fence
from cell.devices.floor_mat import FloorMatGeometry, add_floor_mat
from cell.devices.light_curtain import POST_SIDE_M as CURTAIN_POST_M
from cell.devices.light_curtain import add_light_curtain
from cell.errors import ScenarioError
from cell.floor_area import fixed_geoms
from cell.safety_distance import (DistanceVerdict, StoppingTime, check_curtain_distance,
                                  minimum_distance_mm)
from cell.safety_stopping import arm6_worst_stop
from cell.safety_track_stopping import measure_track_stop
from cell.scenario import Scenario
from cell.trajectory import DEFAULT_RAMP_PER_S

if TYPE_CHECKING:   # cell.build.cellmap compiles the spec this module adds to
    from cell.build.cellmap import CellMap

# The fence's inner faces stand this far beyond the reach zone and the devices inside: room for
# the fence's own deflection and a hand's width, m (chosen; ISO 13857 reach over a 2 m fence
# is not modelled, as in the fixed cell).
FENCE_CLEARANCE_M = 0.20
# Mats: 0.80 m deep across the approach (ISO 13855 clause 7: at least 0.75 m cannot be stepped
# over), at most 1.5 m long (sizes sold for mat systems on one control unit), laid this far out
# from the posts' outer faces, m.
MAT_DEPTH_M = 0.80
MAT_MAX_LENGTH_M = 1.5
MAT_GAP_M = 0.02
# The curtain's side is laid this far beyond S (the check in cell.compose.safety measures the
# stop again in the whole cell's model), m.
S_MARGIN_M = 0.01
# The robot controller's category 2 stop ramps the path rate down in 1 / its ramp rate
# (controllers/robot.py, RobotController.braking_time_s), s.
BRAKING_TIME_S = 1.0 / DEFAULT_RAMP_PER_S
_CORNERS = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], dtype=float)


def mat_prefix(k: int) -> str:
    """Name prefix of the k-th mat (0-based): `mat1/`, `mat2/`, ..."""
    return f"mat{k + 1}/"


@dataclass(frozen=True)
class MatPlace:
    """One floor mat: centre (world x, y), length along its side, yaw of its length, deg."""
    xy: tuple[float, float]
    length_m: float
    yaw_deg: float


@dataclass(frozen=True)
class TrackGuarding:
    """The guarding of a track (world m): fence post centre lines, reach zone, mats."""
    centre_xy: tuple[float, float]
    half_xy_m: tuple[float, float]             # half the fence's extents along world x and y
    track_xy: tuple[tuple[float, float], tuple[float, float]]   # base at the travel's two ends
    reach_m: float
    mat_sides: tuple[str, ...]
    mats: tuple[MatPlace, ...]

    def half_normal_m(self, side: str) -> float:
        """Distance from the centre to the post centre line of `side`."""
        return self.half_xy_m[0 if side in ("-x", "+x") else 1]

    def half_along_m(self, side: str) -> float:
        """Half the length of `side` between its corner posts' centres."""
        return self.half_xy_m[1 if side in ("-x", "+x") else 0]

    @property
    def outer_half_m(self) -> float:
        """The largest world |x| or |y| the fence or a mat reaches (the floor drawn under), m."""
        reach = [abs(c) + h + POST_SIDE_M for c, h in zip(self.centre_xy, self.half_xy_m)]
        for mat in self.mats:
            reach += [abs(v) + max(mat.length_m, MAT_DEPTH_M) / 2.0 for v in mat.xy]
        return max(reach)


def _world_boxes(model: mujoco.MjModel, data: mujoco.MjData,
                 prefixes: tuple[str, ...]) -> list[np.ndarray]:
    """World (x_lo, y_lo, x_hi, y_hi) of each fixed geom of the bodies under `prefixes`."""
    out = []
    for g in fixed_geoms(model):
        if not model.body(int(model.geom_bodyid[g])).name.startswith(prefixes):
            continue
        c, h = model.geom_aabb[g, :3], model.geom_aabb[g, 3:]
        pts = data.geom_xpos[g] + (c + _CORNERS * h) @ data.geom_xmat[g].reshape(3, 3).T
        out.append(np.array([pts[:, 0].min(), pts[:, 1].min(), pts[:, 0].max(), pts[:, 1].max()]))
    return out


def _tool_offsets_m(model: mujoco.MjModel, data: mujoco.MjData, robot: str) -> list[float]:
    """Distance of each TCP site of the robot's gripper from its flange site, m."""
    flange = data.site_xpos[model.site(f"{robot}/flange").id]
    return [float(np.linalg.norm(data.site_xpos[s] - flange)) for s in range(model.nsite)
            if model.site(s).name.startswith(f"{robot}/g/tcp")]


def _side_of_pallet(scenario: Scenario, u: np.ndarray) -> str:
    """The long fence side on the pallet's side of the track (the track runs along u)."""
    rail = scenario.rail
    v = np.array([-u[1], u[0]])
    across = (np.asarray(scenario.pallet.xyz[:2]) - np.asarray(rail.start_xy)) @ v
    n = v if across >= 0.0 else -v
    return _side_named(n)


def _mat_row(side: str, centre: np.ndarray, h_n: float, h_t: float,
             corners: tuple[bool, bool]) -> list[MatPlace]:
    """Mats along `side` outside the fence, from corner post to corner post, and over the
    square outside each corner that `corners` (its -t end, its +t end) gives this row."""
    n, t = np.array(_NORMAL[side]), np.array(_TANGENT[side])
    out = POST_SIDE_M / 2.0 + MAT_GAP_M
    across = h_n + out + MAT_DEPTH_M / 2.0
    lo = -h_t - POST_SIDE_M / 2.0 - (out - POST_SIDE_M / 2.0 + MAT_DEPTH_M if corners[0] else 0.0)
    hi = h_t + POST_SIDE_M / 2.0 + (out - POST_SIDE_M / 2.0 + MAT_DEPTH_M if corners[1] else 0.0)
    k = max(1, math.ceil((hi - lo) / MAT_MAX_LENGTH_M - 1e-9))
    yaw = math.degrees(math.atan2(t[1], t[0]))
    return [MatPlace((float(p[0]), float(p[1])), (hi - lo) / k, yaw)
            for p in (centre + n * across + t * (lo + (i + 0.5) * (hi - lo) / k)
                      for i in range(k))]


def _side_named(normal: np.ndarray) -> str:
    return {(-1, 0): "-x", (1, 0): "+x", (0, -1): "-y", (0, 1): "+y"}[
        (int(np.rint(normal[0])), int(np.rint(normal[1])))]


@functools.lru_cache(maxsize=8)
def _arm_stop_s(speed_fraction: float, braking_time_s: float) -> float:
    """arm6's longest main-axis stop (cell.safety_stopping), s; measured once per setting."""
    return arm6_worst_stop(speed_fraction=speed_fraction,
                           braking_time_s=braking_time_s).stopping_time_s


def track_stopping(scenario: Scenario, model: mujoco.MjModel,
                   braking_time_s: float = BRAKING_TIME_S) -> StoppingTime:
    """ISO 13855's T of the robot on the track: the longer of the arm's stop (arm6's main axes
    at the scenario's joint speed) and the carriage's with the arm on it (in `model`, the cell's),
    both ramped down in `braking_time_s`, plus the curtain's response and the controller's (its
    processing time, one scan and one path-update period, as for the fixed cell)."""
    from cell.build.cellmap import _rail_map, _robot_map   # it compiles what this module adds
    sf, run, rail = scenario.safety, scenario.run, scenario.rail
    rm = _rail_map(model, rail.name)
    robot = _robot_map(model, scenario.robot.name, scenario.robot.kind, scenario.gripper.kind,
                       0, rail.name)
    dof = int(model.jnt_dofadr[model.actuator_trnid[rm.act, 0]])
    track = measure_track_stop(model, rm.qpos_adr, dof, rm.act, robot.qpos, robot.act,
                               robot.home_q, robot.tcp_site, rail.speed_mps, rail.accel_mps2,
                               braking_time_s, rm.travel_m[1] - rm.travel_m[0])
    arm = _arm_stop_s(scenario.robot.joint_speed, braking_time_s)
    return StoppingTime(max(arm, track.stopping_time_s), sf.sensor_response_s,
                        sf.controller_response_s + run.scan_s + 1.0 / run.path_rate_hz)


def track_guarding(scenario: Scenario, model: mujoco.MjModel) -> TrackGuarding:
    """The guarding of the scenario's track, from `model` (the cell compiled without it, or
    with it: the guarding's own geoms do not count)."""
    rail, file = scenario.rail, scenario.source or scenario.name
    if abs(rail.yaw_deg / 90.0 - round(rail.yaw_deg / 90.0)) > 1e-9:
        raise ScenarioError(f"{file}: rail.yaw_deg: the fence of a mobile cell runs along the "
                            "world axes with its track; expected a multiple of 90 with [safety] "
                            f"enabled, got {rail.yaw_deg:g}")
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    half = 0.5 * math.sqrt(sum(float(v) ** 2 for v in scenario.part.size_m))
    reach = robot_reach_m(_tool_offsets_m(model, data, scenario.robot.name), half)
    u = np.rint([math.cos(math.radians(rail.yaw_deg)), math.sin(math.radians(rail.yaw_deg))])
    p0 = np.asarray(rail.start_xy, dtype=float)
    p1 = p0 + u * rail.length_m
    lo, hi = np.minimum(p0, p1) - reach, np.maximum(p0, p1) + reach
    inside = tuple(f"{d.name}/" for d in (*scenario.all_machines, *scenario.all_pallets,
                                          scenario.conveyor))
    for box in _world_boxes(model, data, inside):
        lo, hi = np.minimum(lo, box[:2]), np.maximum(hi, box[2:])
    lo = lo - FENCE_CLEARANCE_M - POST_SIDE_M / 2.0
    hi = hi + FENCE_CLEARANCE_M + POST_SIDE_M / 2.0
    # The curtain's side stands at least ISO 13855's S = K T + C from the reach zone.
    sf = scenario.safety
    s_m = minimum_distance_mm(sf.curtain_resolution_mm,
                              track_stopping(scenario, model).total_s) / 1000.0 + S_MARGIN_M
    n = np.array(_NORMAL[sf.curtain_side])
    i = 0 if sf.curtain_side in ("-x", "+x") else 1
    line = hi[i] if n[i] > 0 else lo[i]
    zone = (max(p0[i], p1[i]) + reach) if n[i] > 0 else (min(p0[i], p1[i]) - reach)
    short = s_m - abs(line - zone)
    if short > 0.0:
        if n[i] > 0:
            hi[i] += short
        else:
            lo[i] -= short
    centre, half_xy = (lo + hi) / 2.0, (hi - lo) / 2.0
    sides = tuple(dict.fromkeys((scenario.safety.curtain_side, _side_of_pallet(scenario, u))))
    mats, taken = [], set()     # a corner square outside the fence is the first row's
    for side in sides:
        i_n = 0 if side in ("-x", "+x") else 1
        t = np.array(_TANGENT[side])
        ends = tuple(frozenset((side, _side_named(sign * t))) for sign in (-1.0, 1.0))
        corners = (ends[0] not in taken, ends[1] not in taken)
        taken.update(ends)
        mats += _mat_row(side, centre, float(half_xy[i_n]), float(half_xy[1 - i_n]), corners)
    return TrackGuarding((float(centre[0]), float(centre[1])),
                         (float(half_xy[0]), float(half_xy[1])),
                         ((float(p0[0]), float(p0[1])), (float(p1[0]), float(p1[1]))), reach,
                         sides, tuple(mats))


def opening_segment(scenario: Scenario, g: TrackGuarding) -> tuple[np.ndarray, np.ndarray]:
    """World (x, y) of the curtain's emitter and receiver inner faces (ends of the field)."""
    sf = scenario.safety
    n, t = np.array(_NORMAL[sf.curtain_side]), np.array(_TANGENT[sf.curtain_side])
    a = (np.asarray(g.centre_xy) + n * g.half_normal_m(sf.curtain_side)
         + t * (sf.curtain_offset_m - sf.curtain_width_m / 2.0))
    return a, a + t * sf.curtain_width_m


def _check_sides(scenario: Scenario, g: TrackGuarding) -> None:
    sf, file = scenario.safety, scenario.source or scenario.name
    if sf.curtain_side == sf.gate_side:
        raise ScenarioError(f"{file}: safety.curtain_side: expected another side than "
                            f"safety.gate_side ('{sf.gate_side}': the gate fills its side's "
                            "middle)")
    for key, side, offset, width in (
            ("curtain_offset_m", sf.curtain_side, sf.curtain_offset_m,
             sf.curtain_width_m / 2.0 + 2.0 * CURTAIN_POST_M),
            ("gate_offset_m", sf.gate_side, sf.gate_offset_m, GATE_WIDTH_M / 2.0 + POST_SIDE_M)):
        room = g.half_along_m(side) - width
        if abs(offset) > room:
            raise ScenarioError(f"{file}: safety.{key}: expected within +-{room:.3f} m (the "
                                f"track's fence side {side} is {2 * g.half_along_m(side):.3f} m "
                                f"long), got {offset:g}")


def add_track_safety(spec: mujoco.MjSpec, scenario: Scenario, operator: mujoco.MjSpec,
                     rangefinders: bool = False) -> TrackGuarding:
    """Add the track's fence, light curtain, mats and the operator model to the cell's spec."""
    sf = scenario.safety
    g = track_guarding(scenario, spec.compile())
    _check_sides(scenario, g)
    yaw = fence_yaw_deg(sf)
    gate_x = sf.gate_side in ("-x", "+x")     # the gate's side runs along world y
    hx, hy = g.half_xy_m
    local_x, local_y = (hy, hx) if gate_x else (hx, hy)
    local_gate = sf.gate_offset_m * float(_rot(yaw)[:, 0] @ np.array(_TANGENT[sf.gate_side]))
    fence = build_fence(FenceGeometry(side_m=2 * local_x, depth_m=2 * local_y,
                                      height_m=sf.fence_height_m, gate_offset_m=local_gate))
    side, s0, s1 = _local_gap(sf)
    _cut_opening(fence, side, s0, s1, local_y if side == "back" else local_x)
    frame = spec.worldbody.add_frame(pos=[*g.centre_xy, 0.0], quat=yaw_quat(math.radians(yaw)))
    spec.attach(fence, prefix=FENCE, frame=frame)
    a, _ = opening_segment(scenario, g)
    t = np.array(_TANGENT[sf.curtain_side])
    geometry = curtain_geometry(sf)
    add_light_curtain(spec, CURTAIN, geometry, pos=(float(a[0]), float(a[1]), 0.0),
                      quat=tuple(yaw_quat(math.atan2(t[1], t[0]) - math.pi / 2.0)))
    if not rangefinders:
        for k in range(geometry.n_beams):
            spec.delete(spec.sensor(f"{CURTAIN}beam{k}"))
    for k, mat in enumerate(g.mats):
        add_floor_mat(spec, mat_prefix(k), FloorMatGeometry(length_m=mat.length_m,
                                                            width_m=MAT_DEPTH_M),
                      pos=(*mat.xy, 0.0), quat=tuple(yaw_quat(math.radians(mat.yaw_deg))))
    spec.attach(operator, prefix=OPERATOR, frame=spec.worldbody.add_frame(pos=[0.0, 0.0, 0.0]))
    return g


def _point_segment_m(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    ab = b - a
    u = float(np.clip((p - a) @ ab / (ab @ ab), 0.0, 1.0)) if ab @ ab > 0.0 else 0.0
    return float(np.linalg.norm(a + u * ab - p))


def segment_gap_m(a: np.ndarray, b: np.ndarray, p0: np.ndarray, p1: np.ndarray) -> float:
    """Distance between the floor segments a-b and p0-p1 that do not cross, m."""
    return min(_point_segment_m(a, p0, p1), _point_segment_m(b, p0, p1),
               _point_segment_m(p0, a, b), _point_segment_m(p1, a, b))


def track_hazard_distance_m(scenario: Scenario, g: TrackGuarding) -> float:
    """Distance from the curtain's field to the reach zone of the whole travel, m: between the
    opening segment and the track segment (they do not cross: the fence is outside the zone),
    less the reach."""
    a, b = opening_segment(scenario, g)
    p0, p1 = (np.asarray(p, dtype=float) for p in g.track_xy)
    return segment_gap_m(a, b, p0, p1) - g.reach_m


def built_hazard_distance_m(scenario: Scenario, model: mujoco.MjModel) -> float:
    """The same distance in the compiled cell: from the curtain's field as built (its beams'
    emitter face, site `lc1/beam0`, and the receiver face a field width along its side) to the
    travel's ends (the rail's `start` and `end` sites), less the reach of the robot's tool."""
    sf, rail = scenario.safety, scenario.rail
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    a = data.site_xpos[model.site(f"{CURTAIN}beam0").id][:2].copy()
    b = a + np.array(_TANGENT[sf.curtain_side]) * sf.curtain_width_m
    p0, p1 = (data.site_xpos[model.site(f"{rail.name}/{s}").id][:2].copy()
              for s in ("start", "end"))
    half = 0.5 * math.sqrt(sum(float(v) ** 2 for v in scenario.part.size_m))
    reach = robot_reach_m(_tool_offsets_m(model, data, scenario.robot.name), half)
    return segment_gap_m(a, b, p0, p1) - reach


def check_track_curtain(scenario: Scenario, cmap: CellMap, braking_time_s: float,
                        log=None) -> DistanceVerdict:
    """ISO 13855 check of the track's light curtain (as cell.build.safety_layout.check_curtain
    for the fixed cell): the distance from its field to the reach zone of the whole travel
    against S = K T + C with T of `track_stopping` measured in the cell's own model; raises
    ScenarioError when too close and severe."""
    sf, rail = scenario.safety, scenario.rail
    stopping = track_stopping(scenario, cmap.model, braking_time_s)
    distance = sf.hazard_distance_m or built_hazard_distance_m(scenario, cmap.model)
    name = (f"{scenario.source or scenario.name}: safety light curtain {CURTAIN.rstrip('/')} "
            f"of track {rail.name}")
    verdict = check_curtain_distance(name, distance * 1000.0, sf.curtain_resolution_mm, stopping,
                                     sf.iso13855_severity)
    verdict.raise_if_error()
    if log is not None:
        log(0.0, "INFO" if verdict.ok else "WARN", "iso13855", verdict.message)
    return verdict
