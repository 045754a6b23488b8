"""Reading a robot's data file (a DH table, a precision spec): TOML in, checked, read-only arrays.

Every robot data file is read the same way: a missing file or malformed TOML is a `ModelError`
naming the file and what it should have held; the arrays a spec keeps are read-only.
"""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from cell.errors import ModelError


def read_table(path: Path, what: str) -> dict[str, Any]:
    """The TOML table of `path`; ModelError if it is missing (`what` not found) or malformed."""
    if not path.is_file():
        raise ModelError(f"{path}: {what} not found")
    try:
        return tomllib.loads(path.read_text())
    except tomllib.TOMLDecodeError as exc:
        raise ModelError(f"{path}: not valid TOML: {exc}") from exc


def readonly(values: Any) -> NDArray[np.float64]:
    """`values` as a float array that cannot be written to (a spec's figures are fixed)."""
    arr = np.array(values, dtype=float)
    arr.flags.writeable = False
    return arr
