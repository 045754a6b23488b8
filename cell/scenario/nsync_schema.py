"""`[[part_types]]`: the mix of part types a non-synchronous (power-and-free) line runs.

Each carrier's tag holds its part's type, written at the load station; a station's tag reader
selects its program by it (`[[stations]] programs`). The load station draws each part's type
with the run's seed in proportion to the types' shares.
"""

from __future__ import annotations

from dataclasses import dataclass

from cell.scenario.schema_fields import spec


@dataclass(frozen=True)
class PartTypeSpec:
    """One part type of the mix: its name (the tag's content), its box (m), its share."""
    name: str = spec("A")
    size_m: tuple[float, ...] = spec((0.20, 0.16, 0.05), length=3, doc="box x, y, z on its "
                                     "carrier (x along the transfer), m")
    share: float = spec(1.0, lo=0.0, hi=1e6, doc="relative share of the mix")
    rgba: tuple[float, ...] = spec((0.80, 0.30, 0.20, 1.0), length=4, doc="colour on the "
                                   "carrier (recording)")
