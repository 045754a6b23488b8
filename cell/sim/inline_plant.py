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

from abc import ABC, abstractmethod
from typing import Any, Callable

import mujoco
import numpy as np

from cell.build.assemble import FINISHED_RGBA, RAW_RGBA, SCRAP_RGBA, park_position
from cell.build.continuous_model import ContinuousMap
from cell.build.inline_model import InlineMap, world_T_transfer
from cell.scenario import Scenario
from cell.sim.blocks.base import DeviceIO, SensorFrame
from cell.sim.parts import FINISHED, IN_PROCESS, SCRAPPED, Ledger, Part

NEST_CAPTURE_M = 0.05      # a part within this of a nest along the transfer is at that nest
REST_CAPTURE_M = 0.005     # ... and its centre within this of the resting height
FELL_OFF = "fell_off_line"     # the scrap reason of a part that left the transfer
FLOOR_Z_M = 0.10           # a part whose centre is below this has fallen to the floor


class LinePlant(ABC):
    """What every in-line plant shares: MjData, the robots' joints, the blocks' scan, scrap marks.

    A subclass sets its own state, then calls `reset`; it names the geom of a part's body
    (`_part_geom`)."""

    def __init__(self, m: mujoco.MjModel, log: Callable[..., None], home_q: np.ndarray,
                 robot_qpos: np.ndarray, robot_act: np.ndarray, pool: int) -> None:
        self.m = m
        self.d = mujoco.MjData(m)
        self.log = log
        self.home_q = np.asarray(home_q, dtype=float)
        self._qadr, self._act = robot_qpos, robot_act
        self.ledger = Ledger(pool)
        self.frame = SensorFrame()
        self.blocks: list[DeviceIO] = []

    def reset(self) -> None:
        """Robots at home, every part where `_home_parts` puts it."""
        mujoco.mj_resetData(self.m, self.d)
        self.d.qpos[self._qadr] = self.home_q
        self.d.ctrl[self._act] = self.home_q
        self._home_parts()
        mujoco.mj_forward(self.m, self.d)

    def _home_parts(self) -> None:
        """Parts where the model puts them (a subclass with a part store parks them there)."""

    @abstractmethod
    def _part_geom(self, body: int) -> int | None:
        """The geom of the part on body slot `body`, or None when there is none to colour."""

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
        t = image.t
        for block in self.blocks:
            block.read(t, image)

    def apply_outputs(self, t: float, image: Any, scan_s: float) -> None:
        """Apply the output image to the blocks' actuators."""
        for block in self.blocks:
            block.write(t, image, scan_s)

    def _colour(self, body: int, rgba: Any) -> None:
        geom = self._part_geom(body)
        if geom is not None:
            self.m.geom_rgba[geom] = rgba

    def reject(self, t: float, part: Part, reason: str, detail: str) -> None:
        """Scrap `part` with `reason`; it rides on, marked, to the unloader."""
        part.state = SCRAPPED
        part.scrap_reason = reason
        self._colour(part.body, SCRAP_RGBA)
        self.log(t, "WARN", "part_scrapped", f"part {part.id}: {detail}")


class StoredPartPlant(LinePlant):
    """A line plant whose parts wait in a store off the line (`park_position`) until loaded."""

    def __init__(self, cmap: InlineMap | ContinuousMap, scenario: Scenario,
                 log: Callable[..., None], home_q: np.ndarray) -> None:
        super().__init__(cmap.model, log, home_q, cmap.robot_qpos, cmap.robot_act,
                         len(cmap.part_bodies))
        self.cmap = cmap
        self.sc = scenario
        self._tf = scenario.transfer
        self._half_z = float(scenario.part.size_m[2]) / 2

    def _home_parts(self) -> None:
        for i in range(len(self.cmap.part_bodies)):
            self._park(i)

    def _part_geom(self, body: int) -> int | None:
        return self.cmap.part_geoms[body]

    def _park(self, i: int) -> None:
        adr, dof = self.cmap.part_qpos[i], self.cmap.part_dof[i]
        self.d.qpos[adr:adr + 3] = park_position(i, self._half_z)
        self.d.qpos[adr + 3:adr + 7] = (1, 0, 0, 0)
        self.d.qvel[dof:dof + 6] = 0.0
        self.m.geom_rgba[self.cmap.part_geoms[i]] = RAW_RGBA

    def _release(self, t: float) -> Part | None:
        """The next part out of the store, in process on the line (None: the pool is empty)."""
        part = self.ledger.release(t)
        if part is None:
            self.log(t, "WARN", "loader", "part pool exhausted: no part loaded")
            return None
        part.state, part.where = IN_PROCESS, "line"
        return part

    def _place(self, part: Part, xyz: np.ndarray, quat: np.ndarray) -> None:
        """Put `part`'s free body at `xyz` with orientation `quat`, at rest."""
        adr, dof = self.cmap.part_qpos[part.body], self.cmap.part_dof[part.body]
        self.d.qpos[adr:adr + 3] = xyz
        self.d.qpos[adr + 3:adr + 7] = quat
        self.d.qvel[dof:dof + 6] = 0.0

    def _finish(self, t: float, part: Part) -> None:
        """`part` completed: finished, coloured, logged."""
        part.state = FINISHED
        part.completed_s = t
        self._colour(part.body, FINISHED_RGBA)
        self.log(t, "INFO", "part_completed", f"part {part.id} off the line")

    def _take_out(self, part: Part) -> None:
        """`part` off the line, back in the store, out of the ledger."""
        part.where = "out"
        self._park(part.body)
        self.ledger.retire(part)
        mujoco.mj_kinematics(self.m, self.d)


class InlinePlant(StoredPartPlant):
    """MuJoCo side of the in-line cell; see the module docstring."""

    def __init__(self, cmap: InlineMap, scenario: Scenario, log: Callable[..., None],
                 home_q: np.ndarray) -> None:
        super().__init__(cmap, scenario, log, home_q)
        self._transfer_T_world = np.linalg.inv(world_T_transfer(scenario))
        self._rest_z = cmap.nests[0][2, 3]
        self._n_nests = len(cmap.nests)
        self._load_prev = self._unload_prev = False
        self._at_cache: tuple[float, dict[int, tuple[Part, int]]] | None = None
        self.reset()

    def read_inputs(self, image: Any) -> None:
        """Sample every sensor into the input image, block by block."""
        self._at_cache = None
        super().read_inputs(image)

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

    def _load(self, t: float) -> None:
        if self.part_at(0) is not None:
            return
        part = self._release(t)
        if part is None:
            return
        T = self.cmap.nests[0]
        quat = np.zeros(4)
        mujoco.mju_mat2Quat(quat, T[:3, :3].reshape(-1))
        self._place(part, T[:3, 3], quat)
        mujoco.mj_kinematics(self.m, self.d)
        self._at_cache = None
        self.log(t, "INFO", "part_loaded", f"part {part.id} on the load nest")

    def _unload(self, t: float) -> None:
        here = self.part_at(self._n_nests - 1)
        if here is None:
            return
        part, _ = here
        if part.state != SCRAPPED:
            self._finish(t, part)
        else:
            self.log(t, "INFO", "part_unloaded", f"part {part.id} (scrap) off the line")
        self._take_out(part)
        self._at_cache = None
