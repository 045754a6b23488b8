"""Sealing nozzle: the process tool of an in-line station's robot, built in code.

Root body `nozzle` (origin at the robot's flange, z along the tool axis): a mounting flange disc
and a tapered nozzle (two cylinders) 0.16 m long; site `tcp` at the process point, the nozzle's
tip plus the bead's standoff, z pointing out of the tool (the seam is traced with the tcp on it).
"""

from __future__ import annotations

import mujoco

from cell.devices import new_device_spec

__all__ = ["NOZZLE_LENGTH_M", "STANDOFF_M", "build_nozzle"]

NOZZLE_LENGTH_M = 0.16      # flange to nozzle tip (chosen, a sealing gun's order of size)
STANDOFF_M = 0.004          # tip above the bead line, m (sealing beads: 2-6 mm standoff)
NOZZLE_MASS_KG = 1.2        # gun body and nozzle, chosen


def build_nozzle() -> mujoco.MjSpec:
    """The nozzle device; attach it at the robot's flange site."""
    spec = new_device_spec("nozzle")
    collision, visual = spec.find_default("collision"), spec.find_default("visual")
    cyl = mujoco.mjtGeom.mjGEOM_CYLINDER
    body = spec.worldbody.add_body(name="nozzle", gravcomp=1.0)
    gun = dict(pos=[0.0, 0.0, 0.05], size=[0.035, 0.05, 0.0], rgba=[0.3, 0.3, 0.35, 1.0])
    body.add_geom(default=collision, name="gun", type=cyl, mass=NOZZLE_MASS_KG * 0.9, **gun)
    body.add_geom(default=visual, type=cyl, **gun)
    tip_half = (NOZZLE_LENGTH_M - 0.10) / 2
    tip = dict(pos=[0.0, 0.0, 0.10 + tip_half], size=[0.006, tip_half, 0.0],
               rgba=[0.8, 0.8, 0.82, 1.0])
    body.add_geom(default=collision, name="tip", type=cyl, mass=NOZZLE_MASS_KG * 0.1, **tip)
    body.add_geom(default=visual, type=cyl, **tip)
    body.add_site(name="tcp", pos=[0.0, 0.0, NOZZLE_LENGTH_M + STANDOFF_M], size=[0.004, 0, 0],
                  rgba=[1.0, 0.2, 0.2, 1.0])
    return spec
