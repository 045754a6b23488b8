"""Drawn (class `visual`) and collision (class `collision`) shapes of the DH-table robots.

Every shape is placed from the DH table and the joint limits (lengths, strokes) and each link's
`radius_m`, in the body frame of its link (frame i-1 moved by joint i; see cell.build.dh_model).
A telescoping or sliding member is a tube on the moving link that runs back from the wrist
centre over the whole stroke, inside a fixed sleeve on the link before it. Returns the body
pairs whose contacts are excluded because the mechanism keeps them apart by construction
(a tube running through its column or turret, the wrist housings against the arm's end).
"""

from __future__ import annotations

import mujoco
import numpy as np

from cell.kinematics.robot_table import RobotTable

RGBA = {  # chosen paint: body colour, grey castings, steel flange
    "paint": (0.15, 0.45, 0.75, 1.0),
    "grey": (0.25, 0.25, 0.27, 1.0),
    "steel": (0.70, 0.71, 0.73, 1.0),
}
BASE_HEIGHT_M = 0.10        # fixed base plate of the polar and cylindrical robots (chosen)
SLEEVE_GAP_M = 0.06         # a sliding tube's sleeve ends this short of its shortest extension
TUBE_OVERLAP_M = 0.05       # a sliding tube stays this far inside its sleeve at full stroke
GANTRY_LEG_MARGIN_M = 0.25  # gantry legs stand this far outside the X and Y strokes
CAP, CYL, BOX = mujoco.mjtGeom.mjGEOM_CAPSULE, mujoco.mjtGeom.mjGEOM_CYLINDER, mujoco.mjtGeom.mjGEOM_BOX


def _pair(body, visual, collision, name: str, shape, material: str, **where) -> None:
    """A visual geom and a collision geom of the same shape (collision with no material)."""
    body.add_geom(name=f"{name}_visual", default=visual, type=shape, material=material, **where)
    body.add_geom(name=f"{name}_collision", default=collision, type=shape, **where)


def _ft(a, b) -> list[float]:
    return [float(v) for v in (*a, *b)]


def _wrist(table: RobotTable, bodies, visual, collision) -> None:
    """Wrist housings on links 4 and 5 at the wrist centre, the flange on link 6."""
    k = table.kind
    r4, r5, r6 = table.radii[3], table.radii[4], table.radii[5]
    _pair(bodies[4], visual, collision, "wrist_roll", CYL, f"{k}_grey",
          fromto=_ft([0, 0, -0.04], [0, 0, 0.0]), size=[r4, 0, 0])
    _pair(bodies[5], visual, collision, "wrist_bend", CYL, f"{k}_paint",
          fromto=_ft([0, 0, -0.05], [0, 0, 0.05]), size=[r5, 0, 0])
    d6 = table.links[5].d
    _pair(bodies[6], visual, collision, "flange", CYL, f"{k}_steel",
          fromto=_ft([0, 0, d6 * 0.4], [0, 0, d6]), size=[r6, 0, 0])


def _tube(table: RobotTable, bodies, visual, collision, joint: int, name: str) -> None:
    """The sliding tube of prismatic `joint` (1-based) and the sleeve on the link before it."""
    k = table.kind
    lo, hi = table.qlim[joint - 1]
    r = table.radii[joint - 1]
    length = hi - lo + TUBE_OVERLAP_M
    _pair(bodies[joint], visual, collision, name, CAP, f"{k}_steel",
          fromto=_ft([0, 0, -length], [0, 0, -SLEEVE_GAP_M]), size=[r, 0, 0])
    axis = table.links[joint - 2].transform(0.0)[:3, 2] if joint > 1 else np.array([0, 0, 1.0])
    sleeve_end = axis * max(lo - SLEEVE_GAP_M - 2 * r - 0.025, 0.02)   # clear of the wrist
    _pair(bodies[joint - 1], visual, collision, f"{name}_sleeve", CAP, f"{k}_paint",
          fromto=_ft([0, 0, 0], sleeve_end), size=[r + 0.015, 0, 0])


def _cylindrical(table: RobotTable, bodies, visual, collision) -> list[tuple[str, str]]:
    k, L = table.kind, table.links
    r1 = table.radii[0]
    _pair(bodies[0], visual, collision, "base", CYL, f"{k}_grey",
          fromto=_ft([0, 0, 0], [0, 0, BASE_HEIGHT_M]), size=[r1 + 0.06, 0, 0])
    top = L[0].d + table.qlim[1][1] + 0.12
    _pair(bodies[1], visual, collision, "column", CYL, f"{k}_paint",
          fromto=_ft([0, 0, BASE_HEIGHT_M], [0, 0, top]), size=[r1, 0, 0])
    _pair(bodies[2], visual, collision, "carriage", BOX, f"{k}_grey",
          pos=[0, 0, 0], size=[r1 + 0.03, r1 + 0.03, 0.09])
    _tube(table, bodies, visual, collision, 3, "arm")
    _wrist(table, bodies, visual, collision)
    return [(k, "link1"), ("link1", "link3"), ("link3", "link5"), ("link4", "link6")]


def _polar(table: RobotTable, bodies, visual, collision) -> list[tuple[str, str]]:
    k, L = table.kind, table.links
    r1, r2 = table.radii[0], table.radii[1]
    _pair(bodies[0], visual, collision, "base", CYL, f"{k}_grey",
          fromto=_ft([0, 0, 0], [0, 0, BASE_HEIGHT_M]), size=[r1 + 0.06, 0, 0])
    pivot = L[0].d
    _pair(bodies[1], visual, collision, "turret", CYL, f"{k}_paint",
          fromto=_ft([0, 0, BASE_HEIGHT_M], [0, 0, pivot - r2 - 0.03]), size=[r1, 0, 0])
    axis = L[0].transform(0.0)[:3, 2]                # the pivot axis in the turret's frame
    centre = np.array([0, 0, pivot])
    _pair(bodies[1], visual, collision, "fork", CYL, f"{k}_grey",
          fromto=_ft(centre - 0.13 * axis, centre + 0.13 * axis), size=[0.05, 0, 0])
    _pair(bodies[2], visual, collision, "hub", CYL, f"{k}_paint",
          fromto=_ft([0, 0, -0.08], [0, 0, 0.08]), size=[r2 + 0.02, 0, 0])
    _tube(table, bodies, visual, collision, 3, "arm")
    _wrist(table, bodies, visual, collision)
    return [(k, "link1"), ("link1", "link3"), ("link3", "link5"), ("link4", "link6")]


def _cartesian(table: RobotTable, bodies, visual, collision) -> list[tuple[str, str]]:
    k = table.kind
    height = float(table.mount_T_frame0[2, 3])
    lx = table.qlim[0][1] + GANTRY_LEG_MARGIN_M
    ly = table.qlim[1][1] + GANTRY_LEG_MARGIN_M
    for sx in (-1, 1):
        for sy in (-1, 1):
            _pair(bodies[0], visual, collision, f"leg_{'pm'[sx > 0]}{'pm'[sy > 0]}", BOX,
                  f"{k}_grey", pos=[sx * lx, sy * ly, height / 2], size=[0.05, 0.05, height / 2])
        _pair(bodies[0], visual, collision, f"rail_{'pm'[sx > 0]}", BOX, f"{k}_paint",
              pos=[0, sx * ly, height + 0.05], size=[lx + 0.05, 0.05, 0.05])
    # Link 1's body frame is frame 0: x along world y (the bridge), y up, z along the rails.
    _pair(bodies[1], visual, collision, "bridge", BOX, f"{k}_paint",
          pos=[0, 0.11, 0], size=[ly, table.radii[0], table.radii[0]])
    r2 = table.radii[1]
    _pair(bodies[2], visual, collision, "carriage", BOX, f"{k}_grey",
          pos=[0, 0, 0], size=[r2, r2, r2])
    hi = table.qlim[2][1]
    _pair(bodies[3], visual, collision, "ram", CAP, f"{k}_steel",
          fromto=_ft([0, 0, -hi], [0, 0, -SLEEVE_GAP_M]), size=[table.radii[2], 0, 0])
    _wrist(table, bodies, visual, collision)
    return [(k, "link1"), (k, "link2"), ("link1", "link3"), ("link3", "link5"), ("link4", "link6")]


_SHAPES = {"cylindrical": _cylindrical, "polar": _polar, "cartesian": _cartesian}


def add_shapes(table: RobotTable, bodies: list, visual, collision) -> list[tuple[str, str]]:
    """Add the configuration's shapes to `bodies` (root, link1..link6); the excluded body pairs."""
    return _SHAPES[table.kind](table, bodies, visual, collision)
