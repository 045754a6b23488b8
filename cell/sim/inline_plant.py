"""The in-line cell's plant: MjData of the line, its device blocks, the loader, the unloader and
the part accounting.

Per scan, as the machine-tending plant: every block samples its sensors into the image
(`read_inputs`: the transfer's limit switches and nest sensors, each station's seam gauge), the
part accounting runs (`update_parts`: the loader puts a raw part on the load nest on a rising
`<tf>.load` when the nest is empty; the unloader takes the part off the unload nest on a rising
`<tf>.unload`: finished, or a scrapped part taken out), the controllers scan, then the blocks
apply their outputs (`apply_outputs`). A part is at nest k when its centre, in the transfer's
frame, lies within `NEST_CAPTURE_M` of the nest along the transfer and rests at the nest's
height. Every released part is on the line (in process), finished or scrapped with its reason
(`seam_deviation` by a station's gauge; `fell_off_line` for one found on the floor).
"""

from __future__ import annotations

from typing import Any, Callable

import mujoco
import numpy as np

from cell.build.assemble import FINISHED_RGBA, RAW_RGBA, SCRAP_RGBA, park_position
from cell.build.inline_model import InlineMap, world_T_transfer
from cell.scenario import Scenario
from cell.sim.blocks.base import DeviceIO, SensorFrame
from cell.sim.parts import FINISHED, IN_PROCESS, SCRAPPED, Ledger, Part

NEST_CAPTURE_M = 0.05      # a part within this of a nest along the transfer is at that nest
REST_CAPTURE_M = 0.005     # ... and its centre within this of the resting height
FELL_OFF = "fell_off_line"     # the scrap reason of a part that left the transfer
FLOOR_Z_M = 0.10           # a part whose centre is below this has fallen to the floor


class InlinePlant:
    """MuJoCo side of the in-line cell; see the module docstring."""

    def __init__(self, cmap: InlineMap, scenario: Scenario, log: Callable[..., None],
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
        tf = scenario.transfer
        self._tf = tf
        self._transfer_T_world = np.linalg.inv(world_T_transfer(scenario))
        self._rest_z = cmap.nests[0][2, 3]
        self._half_z = float(scenario.part.size_m[2]) / 2
        self._n_nests = len(cmap.nests)
        self._load_prev = self._unload_prev = False
        self._at_cache: tuple[float, dict[int, tuple[Part, int]]] | None = None
        self._qadr = cmap.robot_qpos
        self._act = cmap.robot_act
        self.reset()

    def reset(self) -> None:
        """Robots at home, beam down and back, every part in the store."""
        m, d, c = self.m, self.d, self.cmap
        mujoco.mj_resetData(m, d)
        d.qpos[self._qadr] = self.home_q
        d.ctrl[self._act] = self.home_q
        for i in range(len(c.part_bodies)):
            self._park(i)
        mujoco.mj_forward(m, d)

    def _park(self, i: int) -> None:
        adr, dof = self.cmap.part_qpos[i], self.cmap.part_dof[i]
        self.d.qpos[adr:adr + 3] = park_position(i, self._half_z)
        self.d.qpos[adr + 3:adr + 7] = (1, 0, 0, 0)
        self.d.qvel[dof:dof + 6] = 0.0
        self.m.geom_rgba[self.cmap.part_geoms[i]] = RAW_RGBA

    def declare(self, image: Any) -> None:
        """Every block's signals."""
        for block in self.blocks:
            block.declare(image)

    # ------------------------------------------------------------------ the loop's interface
    def robot_q(self) -> np.ndarray:
        """Measured joints of every robot, one after the other (rad)."""
        return self.d.qpos[self._qadr]

    def set_robot_setpoint(self, q_sp: np.ndarray) -> None:
        """Servo setpoints of every robot's joints."""
        self.d.ctrl[self._act] = q_sp

    def read_inputs(self, image: Any) -> None:
        """Sample every sensor into the input image, block by block."""
        self.frame.values = self.d.sensordata.tolist()
        self._at_cache = None
        t = image.t
        for block in self.blocks:
            block.read(t, image)

    def apply_outputs(self, t: float, image: Any, scan_s: float) -> None:
        """Apply the output image to the blocks' actuators."""
        for block in self.blocks:
            block.write(t, image, scan_s)

    def update_parts(self, t: float, image: Any, scan_s: float) -> None:
        """The loader and the unloader on the rising edges of their commands; a part fallen
        off the line is scrapped and taken out."""
        for part in list(self.ledger.by_body.values()):
            if self.d.xpos[self.cmap.part_bodies[part.body]][2] < FLOOR_Z_M:
                self.reject(t, part, FELL_OFF, f"fell off the line at t = {t:.2f} s")
                part.where = "out"
                self._park(part.body)
                self.ledger.retire(part)
                self._at_cache = None
        tf = self._tf.name
        load, unload = image[f"{tf}.load"] is True, image[f"{tf}.unload"] is True
        if unload and not self._unload_prev:
            self._unload(t)
        if load and not self._load_prev:
            self._load(t)
        self._load_prev, self._unload_prev = load, unload

    # ------------------------------------------------------------------ parts
    def parts_at_nests(self) -> dict[int, tuple[Part, int]]:
        """Nest -> (part, MuJoCo body) of every live part resting at a nest (cached per scan)."""
        t = float(self.d.time)
        if self._at_cache is not None and self._at_cache[0] == t:
            return self._at_cache[1]
        out: dict[int, tuple[Part, int]] = {}
        pitch = self._tf.pitch_m
        for part in self.ledger.by_body.values():
            body = int(self.cmap.part_bodies[part.body])
            p = self._transfer_T_world[:3, :3] @ self.d.xpos[body] + self._transfer_T_world[:3, 3]
            k = int(round(p[0] / pitch))
            if (0 <= k < self._n_nests and abs(p[0] - k * pitch) <= NEST_CAPTURE_M
                    and abs(self.d.xpos[body][2] - self._rest_z) <= REST_CAPTURE_M):
                out[k] = (part, body)
        self._at_cache = (t, out)
        return out

    def part_at(self, nest: int) -> tuple[Part, int] | None:
        """The live part resting at nest `nest` and its body id, if any."""
        return self.parts_at_nests().get(nest)

    def reject(self, t: float, part: Part, reason: str, detail: str) -> None:
        """Scrap `part` with `reason`; it rides on, marked, to the unloader."""
        part.state = SCRAPPED
        part.scrap_reason = reason
        self.m.geom_rgba[self.cmap.part_geoms[part.body]] = SCRAP_RGBA
        self.log(t, "WARN", "part_scrapped", f"part {part.id}: {detail}")

    def _load(self, t: float) -> None:
        if self.part_at(0) is not None:
            return
        part = self.ledger.release(t)
        if part is None:
            self.log(t, "WARN", "loader", "part pool exhausted: no part loaded")
            return
        part.state, part.where = IN_PROCESS, "line"
        c, d = self.cmap, self.d
        adr, dof = c.part_qpos[part.body], c.part_dof[part.body]
        T = c.nests[0]
        d.qpos[adr:adr + 3] = T[:3, 3]
        quat = np.zeros(4)
        mujoco.mju_mat2Quat(quat, T[:3, :3].reshape(-1))
        d.qpos[adr + 3:adr + 7] = quat
        d.qvel[dof:dof + 6] = 0.0
        mujoco.mj_kinematics(self.m, d)
        self._at_cache = None
        self.log(t, "INFO", "part_loaded", f"part {part.id} on the load nest")

    def _unload(self, t: float) -> None:
        here = self.part_at(self._n_nests - 1)
        if here is None:
            return
        part, _ = here
        if part.state != SCRAPPED:
            part.state = FINISHED
            part.completed_s = t
            self.m.geom_rgba[self.cmap.part_geoms[part.body]] = FINISHED_RGBA
            self.log(t, "INFO", "part_completed", f"part {part.id} off the line")
        else:
            self.log(t, "INFO", "part_unloaded", f"part {part.id} (scrap) off the line")
        part.where = "out"
        self._park(part.body)
        self.ledger.retire(part)
        mujoco.mj_kinematics(self.m, self.d)
        self._at_cache = None
