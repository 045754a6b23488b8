"""Safety devices in the cell's MjSpec: fence with gate, light curtain, floor mat, operator.

The fence is a square around `fence_centre_xy`, turned so that its gate is on `gate_side`; the
loading opening is cut into the side `curtain_side` (panels and posts across it removed, the
remaining panel ends kept) and the light curtain stands in the fence plane across it, beams along
the side. The floor mat and the operator (models/operator) are placed at their scenario positions.
`check_curtain` is the load-time ISO 13855 check of the curtain's distance from the hazard, with
the robot's stopping time measured in the MuJoCo model (cell.safety_stopping).
The curtain's rangefinder sensors are replaced by the same rays cast once per scan
(cell.sim.safety_beams): MuJoCo would evaluate them at every physics step.
"""

from __future__ import annotations

import math
import re

import mujoco
import numpy as np

from cell.build.frames import yaw_quat
from cell.devices import VISUAL_GROUP
from cell.devices.fence import FenceGeometry, build_fence
from cell.devices.floor_mat import FloorMatGeometry, add_floor_mat
from cell.devices.light_curtain import POST_SIDE_M as CURTAIN_POST_M
from cell.devices.light_curtain import LightCurtainGeometry, add_light_curtain
from cell.errors import ScenarioError
from cell.safety_distance import DistanceVerdict, StoppingTime, check_curtain_distance
from cell.safety_stopping import arm6_worst_stop
from cell.scenario import Scenario
from cell.scenario.safety_schema import SafetySpec

FENCE, CURTAIN, MAT, OPERATOR = "fence1/", "lc1/", "mat1/", "op1/"
# Contact-watch groups of the safety devices (cell.runner._watch adds them to its own).
WATCH_GROUPS: dict[int, str] = {5: "fence", 6: "operator", 7: "light_curtain", 8: "floor_mat"}
_PREFIX_GROUP = {FENCE: 5, OPERATOR: 6, CURTAIN: 7, MAT: 8}
# World directions of the sides' outward normals and of the coordinate along each side.
_NORMAL = {"-x": (-1.0, 0.0), "+x": (1.0, 0.0), "-y": (0.0, -1.0), "+y": (0.0, 1.0)}
_TANGENT = {"-x": (0.0, 1.0), "+x": (0.0, 1.0), "-y": (1.0, 0.0), "+y": (1.0, 0.0)}
# Fence yaw that turns its local gate side (-y) to the world side, deg.
_GATE_YAW = {"-y": 0.0, "+x": 90.0, "+y": 180.0, "-x": -90.0}
# Local fence sides by outward normal (cell.devices.fence names; -y is the gate side).
_LOCAL_SIDE = {(1, 0): "right", (0, 1): "back", (-1, 0): "left"}
MIN_PIECE_M = 0.005  # shorter panel remnants beside the opening are dropped, m
_MAT_ROW = re.compile(r"mat\d+/")   # the mats of a row (cell.build.safety_track_layout)


def _rot(yaw_deg: float) -> np.ndarray:
    c, s = math.cos(math.radians(yaw_deg)), math.sin(math.radians(yaw_deg))
    return np.array([[c, -s], [s, c]])


def fence_yaw_deg(safety: SafetySpec) -> float:
    """Yaw of the fence model that puts its gate on `gate_side`, deg."""
    return _GATE_YAW[safety.gate_side]


def opening_segment(safety: SafetySpec) -> tuple[np.ndarray, np.ndarray]:
    """World (x, y) of the curtain's emitter and receiver inner faces (ends of the field)."""
    h = safety.fence_side_m / 2.0
    c = np.asarray(safety.fence_centre_xy, dtype=float)
    n, t = np.array(_NORMAL[safety.curtain_side]), np.array(_TANGENT[safety.curtain_side])
    w = safety.curtain_width_m
    a = c + n * h + t * (safety.curtain_offset_m - w / 2.0)
    return a, a + t * w


def _check_sides(safety: SafetySpec) -> None:
    if safety.curtain_side == safety.gate_side:
        raise ScenarioError(f"safety.curtain_side = {safety.curtain_side!r}: expected another "
                            "side than safety.gate_side (the gate fills its side's middle)")
    reach = safety.fence_side_m / 2.0 - safety.curtain_width_m / 2.0 - 2.0 * CURTAIN_POST_M
    if abs(safety.curtain_offset_m) > reach:
        raise ScenarioError(f"safety.curtain_offset_m = {safety.curtain_offset_m}: expected within "
                            f"+-{reach:.3f} m so the opening fits on its side")


def _local_gap(safety: SafetySpec) -> tuple[str, float, float]:
    """The fence's local side holding the opening and the opening's span along it, m."""
    yaw = fence_yaw_deg(safety)
    back = _rot(-yaw)
    n = np.rint(back @ np.array(_NORMAL[safety.curtain_side])).astype(int)
    side = _LOCAL_SIDE[(int(n[0]), int(n[1]))]
    axis = np.array([1.0, 0.0]) if side == "back" else np.array([0.0, 1.0])
    sign = float(np.sign(axis @ (back @ np.array(_TANGENT[safety.curtain_side]))))
    half = safety.curtain_width_m / 2.0 + CURTAIN_POST_M
    ends = sorted((sign * (safety.curtain_offset_m - half), sign * (safety.curtain_offset_m + half)))
    return side, ends[0], ends[1]


def _cut_opening(spec: mujoco.MjSpec, side: str, s0: float, s1: float, h: float) -> None:
    """Remove the fence's posts and panels across (s0, s1) on `side`; keep the panel ends."""
    root = spec.body("fence")
    along = 0 if side == "back" else 1      # the index of the coordinate along the side
    across, line = (1, h) if side == "back" else (0, h if side == "right" else -h)
    visual, collision = spec.find_default("visual"), spec.find_default("collision")
    for g in list(root.geoms):
        p, size = np.array(g.pos), np.array(g.size)
        if g.type != mujoco.mjtGeom.mjGEOM_BOX or abs(p[across] - line) > 1e-6:
            continue
        lo, hi = p[along] - size[along], p[along] + size[along]
        if hi <= s0 or lo >= s1:
            continue
        is_visual = g.group == VISUAL_GROUP
        name, rgba = g.name, list(g.rgba)
        spec.delete(g)
        if name.startswith("post") or (not name and size[along] <= size[across] + 1e-9):
            continue  # a post (named, or its visual twin): gone with the opening
        for k, (a, b) in enumerate(((lo, s0), (s1, hi))):
            if b - a < MIN_PIECE_M:
                continue
            pos, half = p.copy(), size.copy()
            pos[along], half[along] = (a + b) / 2.0, (b - a) / 2.0
            root.add_geom(default=visual if is_visual else collision,
                          name="" if is_visual else f"{name}_{'ab'[k]}",
                          type=mujoco.mjtGeom.mjGEOM_BOX, pos=pos.tolist(), size=half.tolist(),
                          rgba=rgba)


def curtain_geometry(safety: SafetySpec) -> LightCurtainGeometry:
    """The curtain of the scenario (raises ScenarioError for an impossible one)."""
    return LightCurtainGeometry(width_m=safety.curtain_width_m, height_m=safety.curtain_height_m,
                                resolution_mm=safety.curtain_resolution_mm,
                                bottom_m=safety.curtain_bottom_m)


def add_safety(spec: mujoco.MjSpec, scenario: Scenario, operator: mujoco.MjSpec,
               rangefinders: bool = False) -> None:
    """Add fence, light curtain, floor mat and the operator model `operator` to the cell's spec.

    The curtain's rangefinder sensors are removed unless `rangefinders`: the plant casts the
    same rays once per scan (cell.sim.safety_beams) instead of MuJoCo at every step.
    """
    sf = scenario.safety
    _check_sides(sf)
    local_gate = sf.gate_offset_m * float(_rot(fence_yaw_deg(sf))[:, 0] @ np.array(_TANGENT[sf.gate_side]))
    fence = build_fence(FenceGeometry(side_m=sf.fence_side_m, height_m=sf.fence_height_m,
                                      gate_offset_m=local_gate))
    side, s0, s1 = _local_gap(sf)
    _cut_opening(fence, side, s0, s1, sf.fence_side_m / 2.0)
    cx, cy = sf.fence_centre_xy
    frame = spec.worldbody.add_frame(pos=[cx, cy, 0.0], quat=yaw_quat(math.radians(fence_yaw_deg(sf))))
    spec.attach(fence, prefix=FENCE, frame=frame)
    a, _ = opening_segment(sf)
    t = np.array(_TANGENT[sf.curtain_side])
    curtain_yaw = math.atan2(t[1], t[0]) - math.pi / 2.0   # the curtain's beams run along local +y
    geometry = curtain_geometry(sf)
    add_light_curtain(spec, CURTAIN, geometry, pos=(float(a[0]), float(a[1]), 0.0),
                      quat=tuple(yaw_quat(curtain_yaw)))
    if not rangefinders:
        for k in range(geometry.n_beams):
            spec.delete(spec.sensor(f"{CURTAIN}beam{k}"))
    length, width = sf.mat_size_m
    add_floor_mat(spec, MAT, FloorMatGeometry(length_m=length, width_m=width),
                  pos=(sf.mat_xy[0], sf.mat_xy[1], 0.0),
                  quat=tuple(yaw_quat(math.radians(sf.mat_yaw_deg))))
    # The operator's slide joints are world x and y: its model sits at the origin.
    spec.attach(operator, prefix=OPERATOR, frame=spec.worldbody.add_frame(pos=[0.0, 0.0, 0.0]))


def watch_groups(model: mujoco.MjModel) -> dict[int, int]:
    """Geom id -> contact-watch group (WATCH_GROUPS) of every safety device geom (the mats of
    a mobile cell's rows, `mat2/` ..., with the first)."""
    out: dict[int, int] = {}
    for g in range(model.ngeom):
        body = model.body(int(model.geom_bodyid[g])).name
        for prefix, group in _PREFIX_GROUP.items():
            if body.startswith(prefix):
                out[g] = group
        if _MAT_ROW.match(body):
            out[g] = _PREFIX_GROUP[MAT]
    return out


def mat_prefixes(model: mujoco.MjModel) -> list[str]:
    """The name prefixes of the cell's floor mats (`mat1/`, and `mat2/` ... of a mat row), in
    their numbering, from their touch sensors."""
    found = [model.sensor(k).name[:-len("mat")] for k in range(model.nsensor)
             if _MAT_ROW.match(model.sensor(k).name) and model.sensor(k).name.endswith("/mat")]
    return sorted(found, key=lambda p: int(p[len("mat"):-1]))


def robot_reach_m(tool_offsets_m: list[float], part_half_diagonal_m: float) -> float:
    """Upper bound of the horizontal distance from J1's axis that the robot reaches, m.

    arm6 (models/arm6/dh.toml): a1 + a2 + |(a3, d4)| + d6 (triangle inequality along the chain),
    plus the longest tool offset and a held part's half diagonal.
    """
    from cell.kinematics.arm6 import load_arm6
    links = load_arm6().links
    a1, a2, a3, d4, d6 = links[0].a, links[1].a, links[2].a, links[3].d, links[5].d
    return a1 + a2 + math.hypot(a3, d4) + d6 + max(tool_offsets_m, default=0.0) + part_half_diagonal_m


def layout_hazard_distance_m(scenario: Scenario, reach_m: float) -> float:
    """Distance from the curtain's field (the opening segment) to the robot's reach circle, m."""
    a, b = opening_segment(scenario.safety)
    p = np.asarray(scenario.robot.base_xyz[:2], dtype=float)
    ab = b - a
    u = float(np.clip((p - a) @ ab / (ab @ ab), 0.0, 1.0))
    return float(np.linalg.norm(a + u * ab - p)) - reach_m


def check_curtain(scenario: Scenario, braking_time_s: float, reach_m: float,
                  log=None) -> DistanceVerdict:
    """ISO 13855 check of the light curtain; raises ScenarioError when too close and severe.

    T = the robot's category 2 stopping time measured in the arm6 model (main axes J1-J3 at the
    scenario's joint speed, ramped down in the robot controller's braking time) + the curtain's
    response time + the controller's: its processing time plus the simulated cell's input
    sampling (one scan) and path-update period.
    """
    sf, run = scenario.safety, scenario.run
    stop = arm6_worst_stop(speed_fraction=scenario.robot.joint_speed, braking_time_s=braking_time_s)
    controller = sf.controller_response_s + run.scan_s + 1.0 / run.path_rate_hz
    stopping = StoppingTime(stop.stopping_time_s, sf.sensor_response_s, controller)
    distance = sf.hazard_distance_m or layout_hazard_distance_m(scenario, reach_m)
    name = f"{scenario.source or scenario.name}: safety light curtain {CURTAIN.rstrip('/')}"
    verdict = check_curtain_distance(name, distance * 1000.0, sf.curtain_resolution_mm, stopping,
                                     sf.iso13855_severity)
    verdict.raise_if_error()
    if log is not None:
        log(0.0, "INFO" if verdict.ok else "WARN", "iso13855", verdict.message)
    return verdict
