"""Light curtain (type 4 AOPD, IEC 61496-2) built in code: a row of rangefinder beams.

Local frame of the root body `light_curtain`: origin on the floor at the emitter's inner face,
beams along +y to the receiver's inner face at y = width, beam k at z = bottom + k d (d = the
resolution, i.e. the beam pitch: a ray of zero width spaced d apart always hits an object of
diameter >= d that crosses the protective field, which is what the detection capability d means).
A beam is broken when something in the simulation (any geom, visual or collision) lies on it:
its rangefinder reads less than the clear distance (the width) or nothing at all.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from cell.devices import VISUAL_GROUP, attach_device, new_device_spec
from cell.errors import ScenarioError

# Detection capabilities sold for AOPDs and covered by ISO 13855:2010 clause 6 (finger 14 mm,
# hand 30 mm / 40 mm, arm and body above 40 mm), mm.
RESOLUTION_MIN_MM = 14.0
RESOLUTION_MAX_MM = 600.0
# A beam reads "clear" within this distance of the receiver face, m (one ray, no noise: a margin
# only against round-off; the thinnest geom a curtain must see is a 14 mm finger).
BEAM_TOLERANCE_M = 0.002
# Housing cross-section of emitter and receiver posts, m (typical 30 mm x 30 mm aluminium profile).
POST_SIDE_M = 0.03
POST_RGBA = (0.95, 0.75, 0.1, 1.0)
# Rangefinder output selector (MuJoCo 4 sensor intprm[0]; 1 = distance only, as the MJCF default).
RANGEFINDER_DATA_DISTANCE = 1


@dataclass(frozen=True)
class LightCurtainGeometry:
    """Width (emitter to receiver), protective height, resolution d and lowest-beam height."""

    width_m: float = 1.0
    height_m: float = 1.5
    resolution_mm: float = 30.0
    bottom_m: float = 0.1

    def __post_init__(self) -> None:
        if not RESOLUTION_MIN_MM <= self.resolution_mm <= RESOLUTION_MAX_MM:
            raise ScenarioError(
                f"light curtain resolution_mm = {self.resolution_mm}: expected "
                f"{RESOLUTION_MIN_MM:g}..{RESOLUTION_MAX_MM:g} mm"
            )
        if self.width_m <= 0.0 or self.height_m < self.resolution_mm / 1000.0:
            raise ScenarioError(
                f"light curtain width_m = {self.width_m}, height_m = {self.height_m}: expected "
                f"width > 0 and height >= one resolution ({self.resolution_mm / 1000.0} m)"
            )
        if self.bottom_m < 0.0:
            raise ScenarioError(f"light curtain bottom_m = {self.bottom_m}: expected >= 0")

    @property
    def pitch_m(self) -> float:
        """Beam spacing, m (equal to the resolution d)."""
        return self.resolution_mm / 1000.0

    @property
    def n_beams(self) -> int:
        """Beams that fit in the protective height at the pitch, both ends included."""
        return int(math.floor(self.height_m / self.pitch_m + 1e-9)) + 1

    @property
    def beam_heights_m(self) -> np.ndarray:
        """Height of each beam above the floor, m, lowest first."""
        return self.bottom_m + self.pitch_m * np.arange(self.n_beams)

    @property
    def top_m(self) -> float:
        """Height of the highest beam, m."""
        return float(self.beam_heights_m[-1])


def build_light_curtain(geometry: LightCurtainGeometry = LightCurtainGeometry()) -> mujoco.MjSpec:
    """A standalone spec: root body `light_curtain`, sites and rangefinders `beam0..beam{n-1}`."""
    spec = new_device_spec("light_curtain")
    root = spec.worldbody.add_body(name="light_curtain")
    half = POST_SIDE_M / 2.0
    post_top = geometry.top_m + geometry.pitch_m
    post_size = [half, half, post_top / 2.0]
    visual = spec.find_default("visual")
    collision = spec.find_default("collision")
    # Emitter: rays start on its inner face; it is in the sites' own body, which the rangefinder
    # excludes, so only the receiver and intruding bodies are seen.
    for cls, name in ((collision, "emitter"), (visual, "emitter_visual")):
        root.add_geom(
            default=cls, name=name, type=mujoco.mjtGeom.mjGEOM_BOX, size=post_size,
            pos=[0.0, -half, post_top / 2.0], rgba=list(POST_RGBA),
        )
    receiver = root.add_body(name="receiver", pos=[0.0, geometry.width_m, 0.0])
    for cls, name in ((collision, "receiver"), (visual, "receiver_visual")):
        receiver.add_geom(
            default=cls, name=name, type=mujoco.mjtGeom.mjGEOM_BOX, size=post_size,
            pos=[0.0, half, post_top / 2.0], rgba=list(POST_RGBA),
        )
    for k, z in enumerate(geometry.beam_heights_m):
        root.add_site(
            name=f"beam{k}", pos=[0.0, 0.0, float(z)], zaxis=[0.0, 1.0, 0.0],
            size=[0.004, 0.004, 0.004], rgba=[1.0, 0.1, 0.1, 0.5], group=VISUAL_GROUP,
        )
        sensor = spec.add_sensor(name=f"beam{k}", type=mujoco.mjtSensor.mjSENS_RANGEFINDER)
        sensor.objtype = mujoco.mjtObj.mjOBJ_SITE
        sensor.objname = f"beam{k}"
        sensor.intprm[0] = RANGEFINDER_DATA_DISTANCE
    return spec


def add_light_curtain(
    spec: mujoco.MjSpec,
    prefix: str,
    geometry: LightCurtainGeometry = LightCurtainGeometry(),
    body: mujoco.MjsBody | mujoco.MjsFrame | None = None,
    pos: tuple[float, float, float] = (0.0, 0.0, 0.0),
    quat: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0),
) -> mujoco.MjsFrame:
    """Add a curtain of `geometry` to `spec` in `body` (default world) with `prefix` on its names."""
    return attach_device(spec, build_light_curtain(geometry), prefix, body, pos, quat)


def broken_beams(
    readings_m: np.ndarray, width_m: float, tolerance_m: float = BEAM_TOLERANCE_M
) -> np.ndarray:
    """Per beam: True when broken (reading short of the receiver, or no return at all: -1)."""
    readings = np.asarray(readings_m, dtype=float)
    return (readings < width_m - tolerance_m) | (readings < 0.0)


def curtain_clear(
    readings_m: np.ndarray, width_m: float, tolerance_m: float = BEAM_TOLERANCE_M
) -> bool:
    """The `safety.curtain_clear` input: no beam broken."""
    return not bool(np.any(broken_beams(readings_m, width_m, tolerance_m)))
