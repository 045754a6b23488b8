"""Pressure-sensitive floor mat (EN ISO 13856-1) built in code: a thin plate with a touch sensor.

Root body `floor_mat`, origin on the floor at the mat centre, length along local x, width along y.
The plate rides on a short slide joint `mat` (z) resting on its lower limit, so it is a body with a
degree of freedom: contacts with the operator's feet are generated whatever the operator is
(a dynamic body or a mocap body; MuJoCo generates no contacts between two bodies without degrees
of freedom). The touch sensor `mat` sums the normal force of the contacts on the plate's top
surface (site `mat` covers the upper skin only, not the floor contacts under the plate).
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco

from cell.devices import VISUAL_GROUP, attach_device, new_device_spec
from cell.errors import ScenarioError

# EN ISO 13856-1:2013 scope: mats detect persons over 35 kg, and children over 20 kg where
# specified. 200 N is just above 20 kg x 9.81 = 196 N: a child standing still is detected, a
# dropped tool (< 20 kg) is not, N.
MAT_PRESSED_N = 200.0
# ISO 13855 clause 7: a mat at least 750 mm deep in the approach direction cannot be stepped over.
MIN_DEPTH_M = 0.75
# Commercial safety mats are 10-25 mm thick; 12 mm rubber plate, kg/m^3 (natural rubber).
THICKNESS_M = 0.012
RUBBER_DENSITY_KG_M3 = 1200.0
# Travel of the plate on its slide joint, m: the plate rests on the lower limit, 1 mm below the
# nominal position, i.e. bottom face on the floor.
TRAVEL_M = 0.001
MAT_RGBA = (0.95, 0.85, 0.1, 1.0)


@dataclass(frozen=True)
class FloorMatGeometry:
    """Mat plate size: length along local x, width along y, thickness, m."""

    length_m: float = 1.2
    width_m: float = 0.8
    thickness_m: float = THICKNESS_M

    def __post_init__(self) -> None:
        if min(self.length_m, self.width_m) < MIN_DEPTH_M:
            raise ScenarioError(
                f"floor mat {self.length_m} x {self.width_m} m: expected both sides >= "
                f"{MIN_DEPTH_M} m (ISO 13855 clause 7: a narrower mat can be stepped over)"
            )
        if not 0.005 <= self.thickness_m <= 0.05:
            raise ScenarioError(f"floor mat thickness_m = {self.thickness_m}: expected 0.005..0.05")


def build_floor_mat(geometry: FloorMatGeometry = FloorMatGeometry()) -> mujoco.MjSpec:
    """A standalone spec: root body `floor_mat`, slide joint `mat`, site and touch sensor `mat`."""
    spec = new_device_spec("floor_mat")
    root = spec.worldbody.add_body(name="floor_mat")
    plate = root.add_body(name="plate", pos=[0.0, 0.0, TRAVEL_M])
    joint = plate.add_joint(name="mat", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[0.0, 0.0, 1.0])
    joint.range = [-TRAVEL_M, TRAVEL_M]
    joint.limited = mujoco.mjtLimited.mjLIMITED_TRUE
    joint.damping[0] = 50.0  # N s/m: settles the plate on its limit within a few steps
    t = geometry.thickness_m
    half = [geometry.length_m / 2.0, geometry.width_m / 2.0, t / 2.0]
    mass = RUBBER_DENSITY_KG_M3 * geometry.length_m * geometry.width_m * t
    plate.add_geom(
        default=spec.find_default("collision"), name="plate", type=mujoco.mjtGeom.mjGEOM_BOX,
        size=half, pos=[0.0, 0.0, t / 2.0], mass=mass, rgba=list(MAT_RGBA),
    )
    plate.add_geom(
        default=spec.find_default("visual"), name="plate_visual", type=mujoco.mjtGeom.mjGEOM_BOX,
        size=half, pos=[0.0, 0.0, t / 2.0], rgba=list(MAT_RGBA),
    )
    # The sensing volume: from mid-thickness to half a thickness above the top face.
    plate.add_site(
        name="mat", type=mujoco.mjtGeom.mjGEOM_BOX, pos=[0.0, 0.0, t],
        size=[half[0], half[1], t / 2.0], group=VISUAL_GROUP, rgba=[1.0, 0.3, 0.0, 0.2],
    )
    sensor = spec.add_sensor(name="mat", type=mujoco.mjtSensor.mjSENS_TOUCH)
    sensor.objtype = mujoco.mjtObj.mjOBJ_SITE
    sensor.objname = "mat"
    return spec


def add_floor_mat(
    spec: mujoco.MjSpec,
    prefix: str,
    geometry: FloorMatGeometry = FloorMatGeometry(),
    body: mujoco.MjsBody | mujoco.MjsFrame | None = None,
    pos: tuple[float, float, float] = (0.0, 0.0, 0.0),
    quat: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0),
) -> mujoco.MjsFrame:
    """Add a mat of `geometry` to `spec` in `body` (default world) with `prefix` on its names."""
    return attach_device(spec, build_floor_mat(geometry), prefix, body, pos, quat)


def mat_pressed(force_n: float, threshold_n: float = MAT_PRESSED_N) -> bool:
    """The `safety.mat_pressed` input: the touch force exceeds the threshold (EN ISO 13856-1)."""
    return force_n > threshold_n
