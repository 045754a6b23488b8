"""Perimeter fence with an interlocked operator gate (ISO 14120 guard, ISO 14119 gate switch).

Built in code for a square cell of a given side, or a rectangle (`depth_m`, the mobile cell's
fence around a floor track): root body `fence`, origin on the floor at the cell centre, panels on
the four sides x = +-side/2, y = +-depth/2 (depth = side for a square). The gate is on the -y side
(the layout turns the fence to put it where it wants), centred at x = `gate_offset_m`; it is a
child body `gate` hinged on its left post (hinge joint `gate`, positive angle = opening outward,
position actuator `gate`, jointpos sensor `gate_pos`). The plant derives `safety.gate_closed`
from `gate_pos` with `gate_closed()`; a visual emergency-stop button sits on the latch post.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from cell.devices import attach_device, new_device_spec
from cell.errors import ScenarioError

# Gate switch: the gate counts as closed while opened less than 2 degrees; at a 0.9 m gate the
# free edge has then moved 31 mm, less than the 0.9 m gap a person needs. ISO 14119 asks that the
# interlock detect the opening before the hazard can be reached; the angle is this model's, rad.
GATE_CLOSED_MAX_RAD = math.radians(2.0)
# Full opening of the gate, rad.
GATE_OPEN_RAD = math.radians(90.0)
# Guard dimensions: 2.0 m high mesh panels with a 0.15 m floor gap, as sold for robot cells; the
# layout checks the reach over and under them against ISO 13857 for its hazard heights, m.
HEIGHT_M = 2.0
FLOOR_GAP_M = 0.15
POST_SIDE_M = 0.06
PANEL_THICKNESS_M = 0.02
# Clear gate width for one person walking through, a common personnel-door width, m.
GATE_WIDTH_M = 0.9
GATE_CLEARANCE_M = 0.01
# Gate leaf: 15 kg steel frame with mesh; servo omega = 10 rad/s critically damped on
# I = m w^2 / 3 = 4 kg m^2: kp = I omega^2 = 400 N m/rad, damping 2 I omega = 80 N m s/rad.
GATE_MASS_KG = 15.0
GATE_KP_NM_RAD = 400.0
GATE_DAMPING_NMS_RAD = 80.0
MAX_PANEL_M = 1.5
PANEL_RGBA = (0.95, 0.8, 0.1, 0.35)
POST_RGBA = (0.95, 0.8, 0.1, 1.0)


@dataclass(frozen=True)
class FenceGeometry:
    """Square fence, post centre lines `side_m` apart, with a gate of `gate_width_m` on -y; a
    rectangle `side_m` along x (the gate's side) and `depth_m` along y when `depth_m` > 0."""

    side_m: float = 4.0
    height_m: float = HEIGHT_M
    floor_gap_m: float = FLOOR_GAP_M
    gate_width_m: float = GATE_WIDTH_M
    gate_offset_m: float = 0.0
    depth_m: float = 0.0

    @property
    def half_xy_m(self) -> tuple[float, float]:
        """Half the post centre lines' extents along local x and y, m."""
        return self.side_m / 2.0, (self.depth_m or self.side_m) / 2.0

    def __post_init__(self) -> None:
        if self.side_m < 2.0 * self.gate_width_m:
            raise ScenarioError(
                f"fence side_m = {self.side_m}: expected >= 2 x gate_width_m ({self.gate_width_m})"
            )
        reach = self.side_m / 2.0 - self.gate_width_m / 2.0 - POST_SIDE_M
        if abs(self.gate_offset_m) > reach:
            raise ScenarioError(
                f"fence gate_offset_m = {self.gate_offset_m}: expected within +-{reach:.3f} m "
                "so the gate fits on its side"
            )
        if not 0.0 <= self.floor_gap_m < self.height_m:
            raise ScenarioError(
                f"fence floor_gap_m = {self.floor_gap_m}, height_m = {self.height_m}: "
                "expected 0 <= floor gap < height"
            )
        if self.depth_m and self.depth_m < 2.0 * POST_SIDE_M:
            raise ScenarioError(f"fence depth_m = {self.depth_m}: expected 0 (a square) or "
                                f">= {2.0 * POST_SIDE_M} m")


def _posts_along(a: float, b: float) -> list[float]:
    """Post positions from a to b (both included) no more than MAX_PANEL_M apart, to a mm."""
    n = max(1, math.ceil((b - a) / MAX_PANEL_M - 1e-9))
    return [round(float(v), 3) for v in np.linspace(a, b, n + 1)]


def _side_posts(g: FenceGeometry) -> dict[str, list[float]]:
    """Post coordinates along each side (the gate side is split by the gate posts)."""
    h, hy = g.half_xy_m
    g0 = g.gate_offset_m - g.gate_width_m / 2.0 - POST_SIDE_M / 2.0
    g1 = g.gate_offset_m + g.gate_width_m / 2.0 + POST_SIDE_M / 2.0
    return {
        "front_left": _posts_along(-h, g0),
        "front_right": _posts_along(g1, h),
        "right": _posts_along(-hy, hy),
        "back": _posts_along(-h, h),
        "left": _posts_along(-hy, hy),
    }


def build_fence(geometry: FenceGeometry = FenceGeometry()) -> mujoco.MjSpec:
    """A standalone spec: root body `fence` with posts, panels, and the hinged `gate`."""
    spec = new_device_spec("fence")
    root = spec.worldbody.add_body(name="fence")
    collision = spec.find_default("collision")
    visual = spec.find_default("visual")
    h, hy = geometry.half_xy_m
    zc = (geometry.floor_gap_m + geometry.height_m) / 2.0
    hz = (geometry.height_m - geometry.floor_gap_m) / 2.0
    box = mujoco.mjtGeom.mjGEOM_BOX

    def solid(body: mujoco.MjsBody, name: str, pos: list[float], size: list[float],
              rgba: tuple[float, ...]) -> None:
        body.add_geom(default=collision, name=name, type=box, pos=pos, size=size, rgba=list(rgba))
        body.add_geom(default=visual, type=box, pos=pos, size=size, rgba=list(rgba))

    # (side name, point on the side from coordinate s, True if the side runs along x)
    sides = {
        "front_left": (lambda s: [s, -hy], True),
        "front_right": (lambda s: [s, -hy], True),
        "right": (lambda s: [h, s], False),
        "back": (lambda s: [s, hy], True),
        "left": (lambda s: [-h, s], False),
    }
    post_half = [POST_SIDE_M / 2.0, POST_SIDE_M / 2.0, geometry.height_m / 2.0]
    placed: set[tuple[float, float]] = set()
    for side, coords in _side_posts(geometry).items():
        at, along_x = sides[side]
        for s in coords:
            xy = tuple(round(v, 9) for v in at(s))
            if xy not in placed:
                placed.add(xy)
                solid(root, f"post{len(placed) - 1}", [*xy, geometry.height_m / 2.0], post_half,
                      POST_RGBA)
        for k, (s0, s1) in enumerate(zip(coords[:-1], coords[1:])):
            length = (s1 - s0) - POST_SIDE_M
            mid = at((s0 + s1) / 2.0)
            size = [length / 2.0, PANEL_THICKNESS_M / 2.0, hz] if along_x else \
                [PANEL_THICKNESS_M / 2.0, length / 2.0, hz]
            solid(root, f"panel_{side}{k}", [*mid, zc], size, PANEL_RGBA)

    # Gate leaf hinged at the inner face of the left gate post; axis -z opens it outward (-y).
    hinge_x = geometry.gate_offset_m - geometry.gate_width_m / 2.0
    gate = root.add_body(name="gate", pos=[hinge_x, -hy, 0.0])
    joint = gate.add_joint(name="gate", type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0.0, 0.0, -1.0])
    joint.range = [0.0, GATE_OPEN_RAD]
    joint.limited = mujoco.mjtLimited.mjLIMITED_TRUE
    joint.damping[0] = GATE_DAMPING_NMS_RAD
    leaf = geometry.gate_width_m - 2.0 * GATE_CLEARANCE_M
    leaf_size = [leaf / 2.0, PANEL_THICKNESS_M / 2.0, hz]
    leaf_pos = [GATE_CLEARANCE_M + leaf / 2.0, 0.0, zc]
    gate.add_geom(default=collision, name="gate", type=box, pos=leaf_pos, size=leaf_size,
                  mass=GATE_MASS_KG, rgba=list(POST_RGBA))
    gate.add_geom(default=visual, type=box, pos=leaf_pos, size=leaf_size, rgba=list(PANEL_RGBA))
    # The leaf's hinge-side edge sweeps through the hinge post's corner, as a real leaf's hinge
    # knuckle does: no contacts between the leaf and the fixed fence.
    spec.add_exclude(bodyname1="fence", bodyname2="gate")
    latch_x = geometry.gate_offset_m + geometry.gate_width_m / 2.0 + POST_SIDE_M / 2.0
    root.add_geom(
        default=visual, name="estop", type=mujoco.mjtGeom.mjGEOM_CYLINDER,
        pos=[latch_x, -hy - POST_SIDE_M / 2.0 - 0.01, 1.1], size=[0.02, 0.01, 0.0],
        zaxis=[0.0, 1.0, 0.0], rgba=[0.9, 0.05, 0.05, 1.0],
    )
    root.add_site(name="estop", pos=[latch_x, -hy - POST_SIDE_M / 2.0 - 0.02, 1.1],
                  size=[0.01, 0.01, 0.01])
    actuator = spec.add_actuator(name="gate", target="gate", trntype=mujoco.mjtTrn.mjTRN_JOINT)
    actuator.set_to_position(kp=GATE_KP_NM_RAD)
    actuator.ctrlrange = [0.0, GATE_OPEN_RAD]
    actuator.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
    sensor = spec.add_sensor(name="gate_pos", type=mujoco.mjtSensor.mjSENS_JOINTPOS)
    sensor.objtype = mujoco.mjtObj.mjOBJ_JOINT
    sensor.objname = "gate"
    return spec


def add_fence(
    spec: mujoco.MjSpec,
    prefix: str,
    geometry: FenceGeometry = FenceGeometry(),
    body: mujoco.MjsBody | mujoco.MjsFrame | None = None,
    pos: tuple[float, float, float] = (0.0, 0.0, 0.0),
    quat: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0),
) -> mujoco.MjsFrame:
    """Add a fence of `geometry` to `spec` in `body` (default world) with `prefix` on its names."""
    return attach_device(spec, build_fence(geometry), prefix, body, pos, quat)


def gate_closed(angle_rad: float, threshold_rad: float = GATE_CLOSED_MAX_RAD) -> bool:
    """The `safety.gate_closed` input from the gate angle (the gate switch)."""
    return angle_rad < threshold_rad
