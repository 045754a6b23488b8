"""The continuous in-line cell's plant: MjData of the line, its blocks, loader, unloader, ledger.

Per scan, as the other plants: every block samples its sensors (`read_inputs`: the belt's encoder
and sync eye first, then each station's seam gauge), the part accounting runs (`update_parts`),
the controllers scan, the blocks apply their outputs. The loader puts a raw part on the belt at
its load end (belt coordinate 0, on the centre line, square to it, moving at the belt's speed)
each time the belt has travelled one pitch since the last load (its true travel: an indexing
feeder geared to the belt); the unloader takes off every part whose centre has passed the unload
end (`length_m`). A station's missed parts (`missed`, from the composition: latch index, station,
cause) mark the part missed; it rides on unprocessed there. Every released part is on the line
(in process), completed, scrapped with its reason (`seam_deviation` by a station's seam gauge,
`fell_off_line` for one found on the floor), or missed.
Each latch of the sync sensor is given to the part that tripped it: the most downstream live part
not latched yet (parts keep their order on a belt; one that left it before the sensor is skipped).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from typing import Any

import mujoco
import numpy as np

from cell.build.continuous_model import ContinuousMap
from cell.scenario import Scenario
from cell.sim.blocks.tracking_belt import TrackingBeltIO
from cell.sim.inline_plant import FELL_OFF, FLOOR_Z_M, StoredPartPlant
from cell.sim.parts import IN_PROCESS, MISSED, Part

MISSED_RGBA = [0.95, 0.85, 0.20, 1.0]   # a missed part: yellow, unprocessed somewhere


class ContinuousPlant(StoredPartPlant):
    """MuJoCo side of the continuous line; see the module docstring."""

    def __init__(self, cmap: ContinuousMap, scenario: Scenario, log: Callable[..., None],
                 home_q: np.ndarray) -> None:
        super().__init__(cmap, scenario, log, home_q)
        self.belt: TrackingBeltIO | None = None
        self.missed: Callable[[], Iterable[tuple[int, str, str]]] = lambda: ()
        T = cmap.world_T_transfer
        self._origin, self._x_dir = T[:3, 3].copy(), T[:3, 0].copy()
        self._half = np.array(scenario.part.size_m, dtype=float) / 2
        self._z = self._tf.height_m + self._half[2]
        self._quat = np.zeros(4)
        mujoco.mju_mat2Quat(self._quat, T[:3, :3].reshape(-1))
        self._loaded_at_m = -np.inf      # belt travel at the last load
        self._by_latch: list[Part] = []  # the part each sync latch belongs to, in latch order
        self.reset()

    def update_parts(self, t: float, image: Any, scan_s: float) -> None:
        """Latches, missed marks, the unloader, then the loader (module docstring)."""
        if self.belt is not None:
            while len(self._by_latch) < len(self.belt.latches):
                latched = set(id(p) for p in self._by_latch)
                waiting = [p for p in self.ledger.by_body.values() if id(p) not in latched]
                if not waiting:
                    break
                self._by_latch.append(max(waiting, key=self.belt_position_m))
        for latch, station, cause in self.missed():
            part = self.part_by_latch(latch)
            if part is not None and part.state == IN_PROCESS:
                part.state, part.scrap_reason = MISSED, f"{station}: {cause}"
                self.m.geom_rgba[self.cmap.part_geoms[part.body]] = MISSED_RGBA
                self.log(t, "WARN", "part_missed", f"part {part.id} missed at {station} ({cause})")
        for part in list(self.ledger.by_body.values()):
            if self.d.xpos[self.body_of(part)][2] < FLOOR_Z_M:   # off the belt, on the floor
                self.reject(t, part, FELL_OFF, f"fell off the line at t = {t:.2f} s")
                self._take_out(part)
            elif self.belt_position_m(part) >= self._tf.length_m:
                self._unload(t, part)
        travel = self.belt.travel_m if self.belt is not None else 0.0
        if travel - self._loaded_at_m >= self._tf.pitch_m - 1e-9:
            if self._load(t):
                self._loaded_at_m = travel

    # ------------------------------------------------------------------ parts
    def body_of(self, part: Part) -> int:
        """The MuJoCo body id of a live part."""
        return int(self.cmap.part_bodies[part.body])

    def part_by_latch(self, latch: int) -> Part | None:
        """The part the sync sensor latched `latch`-th."""
        return self._by_latch[latch] if 0 <= latch < len(self._by_latch) else None

    def belt_position_m(self, part: Part) -> float:
        """A part's centre along the transfer (its true position, from MuJoCo), m."""
        return float((self.d.xpos[self.body_of(part)] - self._origin) @ self._x_dir)

    def _load(self, t: float) -> bool:
        part = self._release(t)
        if part is None:
            return False
        self._place(part, self._origin + np.array([0.0, 0.0, self._z]), self._quat)
        dof = self.cmap.part_dof[part.body]
        self.d.qvel[dof:dof + 3] = self._tf.speed_mps * self._x_dir
        mujoco.mj_kinematics(self.m, self.d)
        self.log(t, "INFO", "part_loaded", f"part {part.id} on the belt")
        return True

    def _unload(self, t: float, part: Part) -> None:
        if part.state == IN_PROCESS:
            self._finish(t, part)
        else:
            self.log(t, "INFO", "part_unloaded", f"part {part.id} ({part.state}) off the line")
        self._take_out(part)
