"""The precision spec of a robot: encoder counts and servo error per joint, the "real" robot's DH
error, the measuring point and the ISO 9283 test cube, read from models/arm6/precision.toml.

`load_precision()` checks every key (an unknown, missing or out-of-range key is a ModelError that
names the file and the key); lengths come out in m, angles in rad.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from cell.errors import ModelError
from cell.kinematics.table_file import read_table, readonly
from cell.kinematics.arm6 import DH_TOML

PRECISION_TOML: Path = DH_TOML.with_name("precision.toml")

_TOP_KEYS = ("encoder_counts", "servo_error_counts", "dh_error", "measuring_point", "test_cube")
_TABLE_KEYS = {"dh_error": ("length_mm", "angle_deg", "seed"), "measuring_point": ("flange_p_mm",),
               "test_cube": ("centre_m", "side_m")}


@dataclass(frozen=True)
class PrecisionSpec:
    """A robot's precision figures and test set-up in SI units (arrays are read-only)."""

    encoder_counts: NDArray[np.float64]      # (n,) counts per joint revolution
    servo_error_counts: NDArray[np.float64]  # (n,) standard deviation of the servo error, counts
    dh_length_error_m: float                 # standard deviation of the d and a errors, m
    dh_angle_error_rad: float                # standard deviation of the alpha and offset errors, rad
    dh_error_seed: int                       # seed of the one drawn DH error vector
    flange_p_point_m: NDArray[np.float64]    # (3,) measuring point in the flange frame, m
    cube_centre_m: NDArray[np.float64]       # (3,) ISO test cube centre in the base frame, m
    cube_side_m: float                       # ISO test cube edge, m
    source: Path



def _number(value: Any, where: str, positive: bool = False, nonnegative: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ModelError(f"{where}: expected a finite number, got {value!r}")
    if positive and value <= 0.0:
        raise ModelError(f"{where}: expected a positive number, got {value}")
    if nonnegative and value < 0.0:
        raise ModelError(f"{where}: expected a number >= 0, got {value}")
    return float(value)


def _vector(value: Any, length: int, where: str, **checks: bool) -> list[float]:
    if not isinstance(value, list) or len(value) != length:
        raise ModelError(f"{where}: expected a list of {length} numbers, got {value!r}")
    return [_number(v, where, **checks) for v in value]


def _keys(table: Any, expected: tuple[str, ...], where: str) -> dict[str, Any]:
    if not isinstance(table, dict):
        raise ModelError(f"{where}: expected a table")
    unknown = sorted(set(table) - set(expected))
    missing = [k for k in expected if k not in table]
    if unknown or missing:
        raise ModelError(f"{where}: unknown keys {unknown}, missing keys {missing}; "
                         f"expected {list(expected)}")
    return table


@lru_cache(maxsize=8)
def load_precision(path: Path | str | None = None, joints: int = 6) -> PrecisionSpec:
    """Read and check a precision spec (default PRECISION_TOML) for a robot of `joints` joints."""
    path = Path(path) if path is not None else PRECISION_TOML
    data = read_table(path, "precision spec")
    _keys(data, _TOP_KEYS, str(path))
    tables = {name: _keys(data[name], keys, f"{path}: {name}") for name, keys in _TABLE_KEYS.items()}
    counts = _vector(data["encoder_counts"], joints, f"{path}: encoder_counts", positive=True)
    if any(c != round(c) for c in counts):
        raise ModelError(f"{path}: encoder_counts: expected whole numbers of counts, got {counts}")
    servo = _vector(data["servo_error_counts"], joints, f"{path}: servo_error_counts", nonnegative=True)
    err, point, cube = tables["dh_error"], tables["measuring_point"], tables["test_cube"]
    seed = err["seed"]
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise ModelError(f"{path}: dh_error.seed: expected a whole number >= 0, got {seed!r}")
    return PrecisionSpec(
        encoder_counts=readonly(counts),
        servo_error_counts=readonly(servo),
        dh_length_error_m=_number(err["length_mm"], f"{path}: dh_error.length_mm", nonnegative=True) / 1000.0,
        dh_angle_error_rad=math.radians(_number(err["angle_deg"], f"{path}: dh_error.angle_deg",
                                                nonnegative=True)),
        dh_error_seed=seed,
        flange_p_point_m=readonly(np.array(_vector(point["flange_p_mm"], 3,
                                                    f"{path}: measuring_point.flange_p_mm")) / 1000.0),
        cube_centre_m=readonly(_vector(cube["centre_m"], 3, f"{path}: test_cube.centre_m")),
        cube_side_m=_number(cube["side_m"], f"{path}: test_cube.side_m", positive=True),
        source=path,
    )
