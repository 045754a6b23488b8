"""The plant of a non-synchronous (power-and-free) line: MjData, the blocks, the part accounting.

Per scan as the other in-line plant: the blocks sample their sensors (`read_inputs`), the part
accounting runs (`update_parts`), the controllers scan, the blocks apply their outputs. A part
lives on its carrier: the load station's tag write (the carrier loop block's `writes`) unloads
the part the carrier brings back (retired from the ledger) and releases a new one of the written
type on it (in process); a part whose carrier has left the last station on the forward lane is
finished (unless a station's seam gauge scrapped it: it rides on, marked, to the load station).
Every released part is in process, finished or scrapped with its reason.
"""

from __future__ import annotations

from typing import Any, Callable

import mujoco
import numpy as np

from cell.build.assemble import FINISHED_RGBA
from cell.sim.blocks.carrier_loop import CarrierLoopIO
from cell.sim.inline_plant import LinePlant
from cell.sim.parts import FINISHED, IN_PROCESS, Part


class CarrierPlant(LinePlant):
    """MuJoCo side of the line; `robot_qpos` / `robot_act` index every robot's joints."""

    def __init__(self, m: mujoco.MjModel, log: Callable[..., None], home_q: np.ndarray,
                 robot_qpos: np.ndarray, robot_act: np.ndarray, carriers: int) -> None:
        super().__init__(m, log, home_q, robot_qpos, robot_act, carriers)
        self.loop: CarrierLoopIO | None = None
        self._writes_seen = 0
        self.finish_x_m = 0.0          # a carrier past this (loop frame) has left the last station
        self.reset()

    def _part_geom(self, body: int) -> int | None:
        """The part geom on carrier `body` (none before the loop block is fitted)."""
        return None if self.loop is None else self.loop.part_geom(body)

    # ------------------------------------------------------------------ parts
    def update_parts(self, t: float, image: Any, scan_s: float) -> None:
        """Parts loaded at the load station since the last scan, parts past the last station."""
        loop = self.loop
        if loop is None:
            return
        for tw, k, part_type in loop.writes[self._writes_seen:]:
            self._load(tw, k, part_type)
        self._writes_seen = len(loop.writes)
        xyz = None
        for part in list(self.ledger.by_body.values()):
            if part.state != IN_PROCESS:
                continue
            if xyz is None:
                xyz = loop.carrier_xz()
            x, z = xyz[part.body, 0], xyz[part.body, 2]
            if x > self.finish_x_m and z > loop.geo.height_m - 0.1:
                part.state, part.where, part.completed_s = FINISHED, "carrier", t
                self.m.geom_rgba[loop.part_geom(part.body)] = FINISHED_RGBA
                self.log(t, "INFO", "part_completed",
                         f"part {part.id} ({getattr(part, 'part_type', '')}) past the last station")

    def _load(self, t: float, k: int, part_type: str) -> None:
        back = self.ledger.by_body.get(k)
        if back is not None:            # unload what the carrier brings back
            back.where = "out"
            self.ledger.retire(back)
            self.log(t, "INFO", "part_unloaded", f"part {back.id} off carrier {k}")
        if not part_type:
            return
        part = Part(id=len(self.ledger.parts), body=k, released_s=t, state=IN_PROCESS,
                    where="carrier")
        part.part_type = part_type  # type: ignore[attr-defined]
        self.ledger.parts.append(part)
        self.ledger.by_body[k] = part
        if k in self.ledger.free:
            self.ledger.free.remove(k)
        self.log(t, "INFO", "part_loaded", f"part {part.id} ({part_type}) on carrier {k}")

    def part_at(self, station_index: int) -> tuple[Part, int] | None:
        """The part on the carrier located at station `station_index` and its frame's site id."""
        loop = self.loop
        if loop is None:
            return None
        k = loop.carrier_at(loop.stations[station_index])
        part = self.ledger.by_body.get(k) if k >= 0 else None
        return None if part is None else (part, loop.part_site(k))
