"""The robot configurations of the notes by name: `arm6` (the jointed arm), `polar`, `cylindrical`,
`cartesian`, each from its one DH table in models/<kind>/dh.toml.

`kind_spec(kind)` gives the links and limits in SI units (rad or m per joint), `kind_robot(kind,
world_T_mount, tool)` the DHRobot (its base is the mounting frame times the table's
mount_T_frame0; identity for all but the gantry).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike, NDArray

from cell.errors import ModelError
from cell.kinematics.arm6 import load_arm6
from cell.kinematics.dh import DHLink, DHRobot
from cell.kinematics.robot_table import RobotTable, load_robot_table
from cell.paths import model_path

CONFIGURATIONS = ("polar", "cylindrical", "cartesian")   # built from their DH tables in code
KINDS = ("arm6",) + CONFIGURATIONS
# How each kind is called in the notes (classification by coordinate system).
NOTES_NAME = {"arm6": "jointed-arm", "polar": "polar", "cylindrical": "cylindrical",
              "cartesian": "cartesian coordinate (gantry)"}


@dataclass(frozen=True)
class KindSpec:
    """A configuration's chain and limits, in SI units (rad or m, per joint)."""

    kind: str
    links: tuple[DHLink, ...]
    qlim: NDArray[np.float64]
    vmax: NDArray[np.float64]
    amax: NDArray[np.float64]
    torque: NDArray[np.float64]        # rated torque N m (revolute) or force N (prismatic)
    mount_T_frame0: NDArray[np.float64]
    source: Path

    @property
    def prismatic(self) -> tuple[bool, ...]:
        return tuple(lk.prismatic for lk in self.links)


def table_path(kind: str) -> Path:
    """models/<kind>/dh.toml."""
    return model_path(kind, "dh.toml")


def load_table(kind: str) -> RobotTable:
    """The DH table of polar, cylindrical or cartesian; ModelError for another kind."""
    if kind not in CONFIGURATIONS:
        raise ModelError(f"no DH-table robot model '{kind}' (known: {', '.join(CONFIGURATIONS)})")
    return load_robot_table(table_path(kind))


def kind_spec(kind: str) -> KindSpec:
    """Links and limits of a robot kind (one of KINDS)."""
    if kind == "arm6":
        a = load_arm6()
        return KindSpec("arm6", a.links, a.qlim, a.vmax, a.amax, a.torque, np.eye(4), a.source)
    if kind not in KINDS:
        raise ModelError(f"unknown robot kind '{kind}' (known: {', '.join(KINDS)})")
    t = load_table(kind)
    return KindSpec(kind, t.links, t.qlim, t.vmax, t.amax, t.torque, t.mount_T_frame0, t.source)


def kind_robot(kind: str, world_T_mount: ArrayLike = np.eye(4),
               tool: ArrayLike = np.eye(4)) -> DHRobot:
    """The DHRobot of a kind with its joint limits; tool = flange_T_tool."""
    spec = kind_spec(kind)
    base = np.asarray(world_T_mount, dtype=float) @ spec.mount_T_frame0
    return DHRobot(spec.links, base=base, tool=tool, qlim=np.array(spec.qlim), name=kind)
