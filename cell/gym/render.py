"""Offscreen, headless frames of the cell: MuJoCo's own renderer in an EGL or OSMesa context.

The OpenGL context is chosen by `MUJOCO_GL` when it is set (`egl`, `osmesa`, `glfw`), else EGL,
which needs no display (Debian: libegl1, libegl-mesa0, libgl1-mesa-dri; Mesa's llvmpipe renders
on the CPU). `mujoco.Renderer` takes its context from `MUJOCO_GL` as read at `import mujoco`,
so it would need a display whenever MuJoCo was imported without the variable set; here the
context is made directly. The camera looks down on the cell from behind the robot's
left (`CAMERA_AZIMUTH_DEG`), steeply enough that the machines' enclosures hide neither the robot
nor the conveyor and the pallet. `segment` renders MuJoCo's segmentation: the geom seen at each
pixel.
"""

from __future__ import annotations

import os
from typing import Any

import mujoco
import numpy as np

from cell.errors import CellError

# Free camera: what it looks at (m, world), how far back (m), azimuth and elevation (deg).
CAMERA_LOOKAT_M = (0.0, 0.0, 0.5)
CAMERA_DISTANCE_M = 3.4
CAMERA_AZIMUTH_DEG = -135.0
CAMERA_ELEVATION_DEG = -55.0


def _gl_context(width: int, height: int) -> Any:
    backend = os.environ.get("MUJOCO_GL", "").lower().strip() or "egl"
    try:
        if backend == "egl":
            from mujoco.egl import GLContext
        elif backend == "osmesa":
            from mujoco.osmesa import GLContext
        else:
            from mujoco.glfw import GLContext
        ctx = GLContext(width, height)
    except Exception as exc:   # a missing library shows as ImportError, OSError or GL errors
        raise CellError(f"rendering: no OpenGL context with MUJOCO_GL={backend!r} ({exc}); "
                        "install Debian's libegl1 libegl-mesa0 libgl1-mesa-dri (EGL) or "
                        "libosmesa6 (MUJOCO_GL=osmesa)") from exc
    ctx.make_current()
    return ctx


class CellRenderer:
    """Renders `model` at `width` x `height` pixels into RGB arrays."""

    def __init__(self, model: mujoco.MjModel, width: int, height: int) -> None:
        vis = model.vis.global_
        if width > vis.offwidth or height > vis.offheight:
            raise CellError(f"rendering: {width}x{height} is larger than the model's offscreen "
                            f"buffer {vis.offwidth}x{vis.offheight}")
        self.width, self.height = width, height
        self._ctx = _gl_context(width, height)
        self._scene = mujoco.MjvScene(model, maxgeom=10000)
        self._con = mujoco.MjrContext(model, mujoco.mjtFontScale.mjFONTSCALE_150)
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN, self._con)
        self._opt = mujoco.MjvOption()
        self._pert = mujoco.MjvPerturb()
        self.camera = mujoco.MjvCamera()
        self.camera.lookat[:] = CAMERA_LOOKAT_M
        self.camera.distance = CAMERA_DISTANCE_M
        self.camera.azimuth = CAMERA_AZIMUTH_DEG
        self.camera.elevation = CAMERA_ELEVATION_DEG
        self._rect = mujoco.MjrRect(0, 0, width, height)

    def render(self, model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
        """The frame of `data` now, (height, width, 3) uint8, top row first."""
        self._ctx.make_current()
        mujoco.mjv_updateScene(model, data, self._opt, self._pert, self.camera,
                               mujoco.mjtCatBit.mjCAT_ALL, self._scene)
        mujoco.mjr_render(self._rect, self._scene, self._con)
        rgb = np.empty((self.height, self.width, 3), dtype=np.uint8)
        mujoco.mjr_readPixels(rgb, None, self._rect, self._con)
        return np.flipud(rgb).copy()

    def segment(self, model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
        """The geom id seen at each pixel of the frame of `data`, (height, width) int, -1 none."""
        flags = self._scene.flags
        flags[mujoco.mjtRndFlag.mjRND_SEGMENT] = flags[mujoco.mjtRndFlag.mjRND_IDCOLOR] = 1
        try:
            rgb = self.render(model, data).astype(np.int64)
        finally:
            flags[mujoco.mjtRndFlag.mjRND_SEGMENT] = flags[mujoco.mjtRndFlag.mjRND_IDCOLOR] = 0
        seg = rgb[..., 0] + rgb[..., 1] * 256 + rgb[..., 2] * 65536   # segid + 1; 0 background
        scene = self._scene
        lookup = np.full(scene.ngeom + 1, -1, dtype=np.int64)
        for g in scene.geoms[:scene.ngeom]:
            if g.segid >= 0 and g.objtype == mujoco.mjtObj.mjOBJ_GEOM:
                lookup[g.segid + 1] = g.objid
        return lookup[np.clip(seg, 0, scene.ngeom)]

    def close(self) -> None:
        """Free the GL resources."""
        self._con.free()
        self._ctx.free()
