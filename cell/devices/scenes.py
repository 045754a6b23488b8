"""The `scene.xml` of the devices built in code: the builder's default model on a floor, lit.

The fence, the light curtain, the floor mat, the rail, the walking beam, the sealing nozzle, the
carrier loop and the tracking belt have one source, their MjSpec builder in
`cell/devices/` (the scenario sets their size, so an XML file could hold only one of them); their
`models/<device>/scene.xml` is written from it, to look at the device alone (`mujoco-studio`,
`python -m mujoco.viewer`). Rewrite them after changing a builder:

    python -m cell.devices.scenes
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from pathlib import Path

import mujoco

from cell.devices.carrier_loop import build_default_carrier_loop
from cell.devices.fence import build_fence
from cell.devices.floor_mat import build_floor_mat
from cell.devices.light_curtain import build_light_curtain
from cell.devices.nozzle import build_nozzle
from cell.devices.rail import build_rail
from cell.devices.tracking_belt import build_tracking_belt
from cell.devices.walking_beam import build_walking_beam
from cell.errors import ModelError
from cell.paths import MODELS_DIR

BUILT_IN_CODE: dict[str, Callable[[], mujoco.MjSpec]] = {
    "carrier_loop": build_default_carrier_loop,
    "fence": build_fence,
    "floor_mat": build_floor_mat,
    "light_curtain": build_light_curtain,
    "rail": build_rail,
    "walking_beam": build_walking_beam,
    "nozzle": build_nozzle,
    "tracking_belt": build_tracking_belt,
}
# The scene around a device, as in every models/<device>/scene.xml: 5 ms implicitfast steps, a
# directional light from above, a 10 m x 10 m floor.
SCENE_TIMESTEP_S = 0.005
FLOOR_HALF_SIZE_M = 5.0
FLOOR_RGBA = (0.8, 0.8, 0.8, 1.0)
LIGHT_HEIGHT_M = 4.0


def scene_spec(device: str) -> mujoco.MjSpec:
    """The device's default model (its builder's) with the floor and the light of a scene."""
    if device not in BUILT_IN_CODE:
        raise ModelError(f"{device}: not a device built in code; those are {sorted(BUILT_IN_CODE)}")
    spec = BUILT_IN_CODE[device]()
    spec.modelname = f"{device} scene"
    spec.option.timestep = SCENE_TIMESTEP_S
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.worldbody.add_light(pos=[0.0, 0.0, LIGHT_HEIGHT_M], dir=[0.0, 0.0, -1.0],
                             type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL)
    spec.worldbody.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE,
                            size=[FLOOR_HALF_SIZE_M, FLOOR_HALF_SIZE_M, 0.05],
                            rgba=list(FLOOR_RGBA))
    return spec


def scene_xml(device: str) -> str:
    """The text of models/<device>/scene.xml: a comment saying where it comes from, the model."""
    builder = BUILT_IN_CODE[device]
    header = (f"<!-- {device} alone on a floor, written by `python -m cell.devices.scenes` from "
              f"{builder.__module__}.{builder.__name__}() (the model is built in code: edit the "
              f"builder, not this file). -->\n")
    return header + scene_spec(device).to_xml()


def scene_path(device: str) -> Path:
    """Where the device's scene file lives."""
    return MODELS_DIR / device / "scene.xml"


def write_scenes() -> list[Path]:
    """Rewrite the scene.xml of every device built in code; the paths written."""
    written = []
    for device in BUILT_IN_CODE:
        path = scene_path(device)
        path.write_text(scene_xml(device))
        written.append(path)
    return written


if __name__ == "__main__":
    for written_path in write_scenes():
        print(written_path, file=sys.stdout)
