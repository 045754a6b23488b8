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

from cell.build.assemble import FINISHED_RGBA, RAW_RGBA, SCRAP_RGBA, park_position
from cell.build.continuous_model import ContinuousMap
from cell.scenario import Scenario
from cell.sim.blocks.base import DeviceIO, SensorFrame
from cell.sim.blocks.tracking_belt import TrackingBeltIO
from cell.sim.inline_plant import FELL_OFF, FLOOR_Z_M
from cell.sim.parts import FINISHED, IN_PROCESS, MISSED, SCRAPPED, Ledger, Part

MISSED_RGBA = [0.95, 0.85, 0.20, 1.0]   # a missed part: yellow, unprocessed somewhere


class ContinuousPlant:
    """MuJoCo side of the continuous line; see the module docstring."""

    def __init__(self, cmap: ContinuousMap, scenario: Scenario, log: Callable[..., None],
                 home_q: np.ndarray) -> None:
        self.cmap = cmap
        self.m = cmap.model
        self.d = mujoco.MjData(self.m)
        self.sc = scenario
        self.log = log
        self.home_q = np.asarray(home_q, dtype=float)
        self.ledger = Ledger(len(cmap.part_bodies))
        self.frame = SensorFrame()
        self.blocks: list[DeviceIO] = []
        self.belt: TrackingBeltIO | None = None
        self.missed: Callable[[], Iterable[tuple[int, str, str]]] = lambda: ()
        tf = scenario.transfer
        self._tf = tf
        T = cmap.world_T_transfer
        self._origin, self._x_dir = T[:3, 3].copy(), T[:3, 0].copy()
        self._half = np.array(scenario.part.size_m, dtype=float) / 2
        self._z = tf.height_m + self._half[2]
        self._quat = np.zeros(4)
        mujoco.mju_mat2Quat(self._quat, T[:3, :3].reshape(-1))
        self._loaded_at_m = -np.inf      # belt travel at the last load
        self._by_latch: list[Part] = []  # the part each sync latch belongs to, in latch order
        self._qadr, self._act = cmap.robot_qpos, cmap.robot_act
        self.reset()

    def reset(self) -> None:
        """Robots at home, every part in the store."""
        m, d = self.m, self.d
        mujoco.mj_resetData(m, d)
        d.qpos[self._qadr] = self.home_q
        d.ctrl[self._act] = self.home_q
        for i in range(len(self.cmap.part_bodies)):
            self._park(i)
        mujoco.mj_forward(m, d)

    def _park(self, i: int) -> None:
        adr, dof = self.cmap.part_qpos[i], self.cmap.part_dof[i]
        self.d.qpos[adr:adr + 3] = park_position(i, self._half[2])
        self.d.qpos[adr + 3:adr + 7] = (1, 0, 0, 0)
        self.d.qvel[dof:dof + 6] = 0.0
        self.m.geom_rgba[self.cmap.part_geoms[i]] = RAW_RGBA

    def declare(self, image: Any) -> None:
        for block in self.blocks:
            block.declare(image)

    # ------------------------------------------------------------------ the loop's interface
    def robot_q(self) -> np.ndarray:
        return self.d.qpos[self._qadr]

    def set_robot_setpoint(self, q_sp: np.ndarray) -> None:
        self.d.ctrl[self._act] = q_sp

    def read_inputs(self, image: Any) -> None:
        self.frame.values = self.d.sensordata.tolist()
        t = image.t
        for block in self.blocks:
            block.read(t, image)

    def apply_outputs(self, t: float, image: Any, scan_s: float) -> None:
        for block in self.blocks:
            block.write(t, image, scan_s)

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

    def reject(self, t: float, part: Part, reason: str, detail: str) -> None:
        """Scrap `part` with `reason` (the seam gauge's finding); it rides on to the unloader."""
        part.state = SCRAPPED
        part.scrap_reason = reason
        self.m.geom_rgba[self.cmap.part_geoms[part.body]] = SCRAP_RGBA
        self.log(t, "WARN", "part_scrapped", f"part {part.id}: {detail}")

    def _load(self, t: float) -> bool:
        part = self.ledger.release(t)
        if part is None:
            self.log(t, "WARN", "loader", "part pool exhausted: no part loaded")
            return False
        part.state, part.where = IN_PROCESS, "line"
        c, d = self.cmap, self.d
        adr, dof = c.part_qpos[part.body], c.part_dof[part.body]
        d.qpos[adr:adr + 3] = self._origin + np.array([0.0, 0.0, self._z])
        d.qpos[adr + 3:adr + 7] = self._quat
        d.qvel[dof:dof + 6] = 0.0
        d.qvel[dof:dof + 3] = self._tf.speed_mps * self._x_dir
        mujoco.mj_kinematics(self.m, d)
        self.log(t, "INFO", "part_loaded", f"part {part.id} on the belt")
        return True

    def _unload(self, t: float, part: Part) -> None:
        if part.state == IN_PROCESS:
            part.state = FINISHED
            part.completed_s = t
            self.m.geom_rgba[self.cmap.part_geoms[part.body]] = FINISHED_RGBA
            self.log(t, "INFO", "part_completed", f"part {part.id} off the line")
        else:
            self.log(t, "INFO", "part_unloaded", f"part {part.id} ({part.state}) off the line")
        self._take_out(part)

    def _take_out(self, part: Part) -> None:
        part.where = "out"
        self._park(part.body)
        self.ledger.retire(part)
        mujoco.mj_kinematics(self.m, self.d)
