"""The arm6 robot description, read from its one DH table models/arm6/dh.toml.

`load_arm6()` returns an `Arm6Spec` (links, limits in SI units: rad, rad/s, rad/s^2, N m);
`arm6_robot()` builds the DHRobot (frame 6 = the `flange` site of models/arm6/arm6.xml).
`cell.kinematics.arm6.ARM6` is the spec of the default file, loaded on first access.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from cell.errors import ModelError
from cell.kinematics.table_file import read_table, readonly
from cell.kinematics.dh import DHLink, DHRobot
from cell.paths import model_path

DH_TOML: Path = model_path("arm6", "dh.toml")

# Keys of one [[link]] table of dh.toml; lengths m, angles degrees (the user's edge).
_LINK_KEYS = ("d", "a", "alpha_deg", "offset_deg", "qlim_deg", "vmax_deg_s", "amax_deg_s2", "torque_nm")
_N_JOINTS = 6



@dataclass(frozen=True)
class Arm6Spec:
    """arm6 as declared in dh.toml, in SI units (arrays are read-only)."""

    name: str
    links: tuple[DHLink, ...]
    qlim: NDArray[np.float64]  # (6, 2) rad
    vmax: NDArray[np.float64]  # (6,) rad/s
    amax: NDArray[np.float64]  # (6,) rad/s^2
    torque: NDArray[np.float64]  # (6,) N m
    source: Path


def _number(value: Any, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ModelError(f"{where}: expected a finite number, got {value!r}")
    return float(value)


def _parse_link(table: Any, where: str) -> dict[str, Any]:
    if not isinstance(table, dict):
        raise ModelError(f"{where}: expected a table")
    unknown = sorted(set(table) - set(_LINK_KEYS))
    missing = [k for k in _LINK_KEYS if k not in table]
    if unknown or missing:
        raise ModelError(
            f"{where}: unknown keys {unknown}, missing keys {missing}; expected {list(_LINK_KEYS)}"
        )
    out: dict[str, Any] = {}
    for key in _LINK_KEYS:
        if key == "qlim_deg":
            lim = table[key]
            if not isinstance(lim, list) or len(lim) != 2:
                raise ModelError(f"{where}.qlim_deg: expected [lower, upper], got {lim!r}")
            lo, hi = (_number(v, f"{where}.qlim_deg") for v in lim)
            if lo >= hi:
                raise ModelError(f"{where}.qlim_deg: lower {lo} must be below upper {hi}")
            out[key] = (lo, hi)
        else:
            out[key] = _number(table[key], f"{where}.{key}")
            if key in ("vmax_deg_s", "amax_deg_s2", "torque_nm") and out[key] <= 0.0:
                raise ModelError(f"{where}.{key}: expected a positive number, got {out[key]}")
    return out


@lru_cache(maxsize=8)
def load_arm6(path: Path | str | None = None) -> Arm6Spec:
    """Read and check the DH table (default DH_TOML); ModelError names the file and key."""
    path = Path(path) if path is not None else DH_TOML
    data = read_table(path, "arm6 DH table")
    unknown = sorted(set(data) - {"name", "link"})
    if unknown:
        raise ModelError(f"{path}: unknown keys {unknown}; expected ['name', 'link']")
    name = data.get("name", "arm6")
    if not isinstance(name, str):
        raise ModelError(f"{path}: name: expected a string, got {name!r}")
    tables = data.get("link")
    if not isinstance(tables, list) or len(tables) != _N_JOINTS:
        count = len(tables) if isinstance(tables, list) else 0
        raise ModelError(f"{path}: link: expected {_N_JOINTS} [[link]] tables, got {count}")
    rows = [_parse_link(t, f"{path}: link[{i}]") for i, t in enumerate(tables)]
    deg = math.pi / 180.0
    links = tuple(
        DHLink(d=r["d"], a=r["a"], alpha=r["alpha_deg"] * deg, offset=r["offset_deg"] * deg) for r in rows
    )
    return Arm6Spec(
        name=name,
        links=links,
        qlim=readonly([[r["qlim_deg"][0] * deg, r["qlim_deg"][1] * deg] for r in rows]),
        vmax=readonly([r["vmax_deg_s"] * deg for r in rows]),
        amax=readonly([r["amax_deg_s2"] * deg for r in rows]),
        torque=readonly([r["torque_nm"] for r in rows]),
        source=path,
    )


def arm6_robot(
    base: ArrayLike = np.eye(4), tool: ArrayLike = np.eye(4), spec: Arm6Spec | None = None
) -> DHRobot:
    """arm6 as a DHRobot with its joint limits; base = world_T_frame0, tool = flange_T_tool."""
    spec = spec if spec is not None else load_arm6()
    return DHRobot(spec.links, base=base, tool=tool, qlim=np.array(spec.qlim), name=spec.name)


def __getattr__(name: str) -> Arm6Spec:
    if name == "ARM6":
        return load_arm6()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
