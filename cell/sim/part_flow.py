"""The plant's part flow: infeed arrivals, where each part is, machining, completion, scrap.

A mixin of `cell.sim.plant.Plant` (it uses the plant's MjData, cell map, ledger and log): the
accounting a real cell's MES keeps, from part positions the plant reads, never the controllers.
A part on a machine's fixture is `where == "fixture:<machine>"`, on a pallet's slot k
`pallet:<pallet>:<k>` (one naming rule for one device or several); it is machined while that
machine's spindle runs with its clamp closed, for that machine's `machining_time_s`.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from cell.build.assemble import FINISHED_RGBA, SCRAP_RGBA
from cell.sim.parts import FINISHED, IN_PROCESS, SCRAPPED, Part


FLOOR_Z_M = 0.30               # a part below this height has fallen to the floor
INFEED_CLEAR_M = 0.09          # the infeed waits until the last part has moved this far on


class PartFlow:
    """Arrivals, part location and completion, scrap; see the module docstring."""

    def _fixture_accounts(self) -> list[tuple[str, str, str, float]]:
        """Per machine: the `where` of a part on its fixture, its spindle-running and
        clamp-closed signals and its machining time, s."""
        return [(f"fixture:{mc.name}", f"{mc.name}.spindle_running",
                 f"{mc.name}.clamp_closed", float(mc.machining_time_s)) for mc in self.sc.all_machines]

    def update_parts(self, t: float, img, scan_s: float) -> None:
        """Arrivals, machining, where each part is, completions, drops, pallet swap."""
        self._arrivals(t)
        if self._dropped:
            self._settle_drops(t)
        self._locate(t, img, scan_s)
        for k, pallet in enumerate(self.pallets):
            if pallet.swap_done(t):
                for part in self._on_pallet(k):
                    part.where = "out"
                    self._park(part.body)
                    self.ledger.retire(part)
                self.log(t, "INFO", "pallet_swap", f"{pallet.name} empty pallet in place")

    def _arrivals(self, t: float) -> None:
        if self.arrivals.next_s > t:
            return
        on_belt = [p for p in self._live() if p.where == "conveyor"]
        if len(on_belt) >= self.sc.arrivals.max_queue or not self._infeed_clear():
            return
        part = self.ledger.release(t)
        if part is None:
            self.log(t, "WARN", "infeed", "part pool exhausted: release delayed")
            return
        self.arrivals.pop()
        c, d = self.cmap, self.d
        adr, dof = c.part_qpos[part.body], c.part_dof[part.body]
        infeed = d.site_xpos[c.infeed_site]
        d.qpos[adr:adr + 3] = infeed + np.array([0.0, 0.0, self.half[2] + 0.001])
        quat = np.zeros(4)
        mujoco.mju_mat2Quat(quat, d.site_xmat[c.infeed_site])
        d.qpos[adr + 3:adr + 7] = quat
        d.qvel[dof:dof + 6] = -0.0
        mujoco.mj_kinematics(self.m, d)   # poses of the released part, for this scan's checks
        self._last_release_body = part.body
        self.log(t, "INFO", "part_released", f"part {part.id} released at the infeed")

    def _infeed_clear(self) -> bool:
        if self._last_release_body is None:
            return True
        part = self.ledger.by_body.get(self._last_release_body)
        if part is None or part.where != "conveyor":
            return True
        pos = self.d.xpos[self.cmap.part_bodies[part.body]]
        return float(np.linalg.norm(pos - self.d.site_xpos[self.cmap.infeed_site])) > INFEED_CLEAR_M

    def _locate(self, t: float, img, scan_s: float) -> None:
        live = list(self._live())
        if not live:
            return
        fixtures, slots = self._site_cache if self._sites_static else self._site_positions()
        half_z = float(self.half[2])
        pos = self._part_positions()
        for part in live:
            where = part.where
            if part.state == SCRAPPED or where in ("out", "dropped") or where.startswith("robot"):
                continue
            px, py, pz = pos[part.body]
            if pz < FLOOR_Z_M:
                self.scrap(t, part, "dropped: fell to the floor")
                continue
            if where == "conveyor":
                continue
            for k, (mx, my, mz) in enumerate(fixtures):   # seated on machine k's fixture?
                if math.hypot(px - mx, py - my) < 0.03 and abs(pz - mz - half_z) < 0.02:
                    break
            else:
                k = -1
            if k >= 0:
                self._in_machine(t, img, scan_s, part, k)
                continue
            if where != "released" or not slots:   # only a released part lands on a slot
                continue
            k, best = 0, math.inf
            for i, (sx, sy) in enumerate(slots):
                dist = math.hypot(sx - px, sy - py)
                if dist < best:
                    k, best = i, dist
            if best < 0.03:
                pallet, slot = self._slot_of(k)
                part.where = f"pallet:{pallet}:{slot}"
                if part.machined:
                    part.state = FINISHED
                    part.completed_s = t
                    self.log(t, "INFO", "part_completed", f"part {part.id} on {pallet} slot {slot}")
                else:
                    self.scrap(t, part, "placed on the pallet unmachined")

    def _slot_of(self, k: int) -> tuple[str, int]:
        """Pallet name and slot number of slot k of all pallets' slots, one after the other."""
        i = len(self._slot_base) - 1
        while self._slot_base[i] > k:
            i -= 1
        return self.pallets[i].name, k - self._slot_base[i]

    def _in_machine(self, t: float, img, scan_s: float, part: Part, k: int) -> None:
        """A part seated on machine k's fixture: machined while its spindle runs clamped."""
        where, spindle, clamp, machining_s = self._fixtures[k]
        part.where = where
        part.state = IN_PROCESS
        if img[spindle] and img[clamp]:
            part.machining_s += scan_s
            if not part.machined and part.machining_s >= machining_s - 1e-9:
                part.machined = True
                self.m.geom_rgba[self.cmap.part_geoms[part.body]] = FINISHED_RGBA
                self.log(t, "INFO", "part_machined", f"part {part.id} machined")

    def _part_positions(self) -> list[list[float]]:
        """World positions (x, y, z) of the pool's bodies, m, by pool index: one slice of xpos
        when the pool's bodies are consecutive (they are, as the cell is built), else one row
        each."""
        bodies = self._part_body_ids
        if self._part_rows is not None:
            return self.xpos[self._part_rows].tolist()
        return [self.xpos[b].tolist() for b in bodies]

    def scrap(self, t: float, part: Part, reason: str) -> None:
        """Count a part as scrapped with its reason and take it out of the cell."""
        part.state = SCRAPPED
        part.scrap_reason = reason
        self.m.geom_rgba[self.cmap.part_geoms[part.body]] = SCRAP_RGBA
        self.log(t, "WARN", "part_scrapped", f"part {part.id}: {reason}")
        part.where = "out"
        self._park(part.body)
        self.ledger.retire(part)
