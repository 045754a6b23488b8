"""The floor a layout takes: the bounding rectangle, on the floor, of every geom of the compiled
cell model that stands fixed to the world.

The rectangle is axis-aligned in the world frame and holds MuJoCo's own bounding box of each geom
(`geom_aabb`, placed by the geom's pose after `mj_kinematics` at the given joint positions, the
robot at home at the start of a run) projected on the floor. It counts the geoms of every body
whose root body is fixed to the world (the robot on its pedestal, conveyor, machines, pallet, and
the fence, light curtain and floor mat of a cell with safety devices); it leaves out the floor
plane (unbounded), the parts (free bodies, parked in a store outside the cell until released) and
the operator (a body on its own slides that walks in from outside). A robot's reach beyond its
home pose is not counted: where the cell has a fence, the fence bounds it.
"""

from __future__ import annotations

from typing import NamedTuple

import mujoco
import numpy as np
from numpy.typing import ArrayLike

# The eight corners of a unit box about its centre, to place a geom's bounding box in the world.
_CORNERS = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], dtype=float)


class FloorRectangle(NamedTuple):
    """The layout's bounding rectangle on the floor, world frame, m."""
    x_lo_m: float
    y_lo_m: float
    x_hi_m: float
    y_hi_m: float

    @property
    def x_m(self) -> float:
        return self.x_hi_m - self.x_lo_m

    @property
    def y_m(self) -> float:
        return self.y_hi_m - self.y_lo_m

    @property
    def area_m2(self) -> float:
        return self.x_m * self.y_m


def fixed_geoms(model: mujoco.MjModel) -> list[int]:
    """Geoms of bodies whose root body has no joint (fixed to the world), planes left out."""
    out = []
    for g in range(model.ngeom):
        if model.geom_type[g] == mujoco.mjtGeom.mjGEOM_PLANE:
            continue
        root = int(model.body_rootid[model.geom_bodyid[g]])
        if root == 0 or model.body_jntnum[root] == 0:
            out.append(g)
    return out


def floor_rectangle(model: mujoco.MjModel, qpos: ArrayLike | None = None) -> FloorRectangle:
    """The bounding rectangle on the floor of the fixed geoms at joint positions `qpos`
    (default: the model's reference configuration)."""
    data = mujoco.MjData(model)
    if qpos is not None:
        data.qpos[:] = np.asarray(qpos, dtype=float)
    mujoco.mj_kinematics(model, data)
    lo, hi = np.full(2, np.inf), np.full(2, -np.inf)
    for g in fixed_geoms(model):
        centre, half = model.geom_aabb[g, :3], model.geom_aabb[g, 3:]
        world = (centre + _CORNERS * half) @ data.geom_xmat[g].reshape(3, 3).T + data.geom_xpos[g]
        lo = np.minimum(lo, world[:, :2].min(axis=0))
        hi = np.maximum(hi, world[:, :2].max(axis=0))
    return FloorRectangle(float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1]))
