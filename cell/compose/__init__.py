"""Composition: a scenario's devices become one cell (model, plant blocks, controllers).

`build_cell(scenario)` (cell.compose.cell) is the only composer; `cell.compose.safety` adds the
safety devices, their plant block and the safety controller when `[safety]` is enabled.
"""

from cell.compose.cell import Cell, build_cell

__all__ = ["Cell", "build_cell"]
