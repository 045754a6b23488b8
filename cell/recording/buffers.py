"""Preallocated numpy column blocks filled one row per recorded frame, emptied into Rerun chunks.

A block holds a float64 time column and named float64 columns of fixed row shape. The hot loop
writes into `block.columns[name][block.n]` (no allocation, no Rerun call); when the block is full
the owner sends it with `rr.send_columns` and resets it.
"""

from __future__ import annotations

import numpy as np

# Rows per block: one Rerun chunk per entity per block; 2048 rows = 68 s at 30 Hz, and under
# Rerun's default chunk row limit (RERUN_CHUNK_MAX_ROWS, 4096 for sorted chunks).
DEFAULT_BLOCK_ROWS = 2048


class ColumnBlock:
    """A time column plus named columns of fixed row shape, `rows` rows preallocated."""

    def __init__(self, shapes: dict[str, tuple[int, ...]], rows: int = DEFAULT_BLOCK_ROWS) -> None:
        if rows < 1:
            raise ValueError(f"rows must be >= 1, got {rows}")
        self.rows = rows
        self.n = 0
        self.t = np.empty(rows, dtype=np.float64)
        self.columns = {name: np.empty((rows, *shape), dtype=np.float64)
                        for name, shape in shapes.items()}

    @property
    def full(self) -> bool:
        """True when every preallocated row holds data."""
        return self.n >= self.rows

    def filled(self) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        """Views of the filled rows, valid until `clear`: (t (n,), {name: (n, *shape)})."""
        return self.t[: self.n], {k: v[: self.n] for k, v in self.columns.items()}

    def clear(self) -> None:
        """Forget the rows (the memory stays allocated for the next ones)."""
        self.n = 0
