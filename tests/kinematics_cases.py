"""Robots shared by the kinematics tests: the DH tables of cell.kinematics with a base and a tool
off the identity, so frame errors in either show up."""

from __future__ import annotations

from cell.kinematics import arm6_robot
from cell.kinematics.arm_types import (anthropomorphic_arm, cartesian_arm, cylindrical_arm, puma560,
                                       spherical_arm)
from cell.kinematics.transforms import rotx, roty, rotz, trans

BASE = trans(0.3, -0.2, 0.1) @ rotz(0.7) @ rotx(0.2)
TOOL = trans(0.01, 0.02, 0.15) @ roty(0.3)

ROBOTS = {
    "arm6": lambda: arm6_robot(base=BASE, tool=TOOL),
    "puma560": lambda: puma560(base=BASE, tool=TOOL),
    "cylindrical": lambda: cylindrical_arm().with_base(BASE).with_tool(TOOL),
    "spherical": lambda: spherical_arm().with_base(BASE).with_tool(TOOL),
    "cartesian": lambda: cartesian_arm().with_base(BASE).with_tool(TOOL),
    "anthropomorphic": lambda: anthropomorphic_arm().with_tool(TOOL),
}
