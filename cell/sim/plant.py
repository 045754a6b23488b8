"""The plant: MjData of the cell, its sensors as the input image, its actuators from the outputs.

Once per PLC scan the plant samples sensors into digital and analogue inputs (`read_inputs`) and
applies the output image to actuators, the belt and the grasp welds (`apply_outputs`); between
scans MuJoCo steps. The plant also keeps the cell's accounting of parts (released, where, machined,
finished, scrapped), which a real cell's MES would keep: it reads positions, the controllers never.
The devices' own I/O lives in their blocks (cell.sim.blocks: the conveyor, every machining centre
under its own name, the pallet, every gripper with its grasp welds), run in composition order; the
plant holds MjData and the part accounting between them.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from cell.build.assemble import (RAW_RGBA, park_position,
                                 part_half_extents)
from cell.build.cellmap import CellMap
from cell.scenario import Scenario
from cell.sim.blocks.base import DeviceIO, SensorFrame
from cell.sim.blocks.conveyor import ConveyorIO
from cell.sim.blocks.gripper import GripperIO
from cell.sim.blocks.machine import LAMP_RGBA, SPINDLE_RUNNING_RAD_S, MachineIO
from cell.sim.blocks.pallet import PalletIO
from cell.sim.blocks.rail import RailIO
from cell.sim.part_flow import FLOOR_Z_M, PartFlow
from cell.sim.parts import FINISHED, IN_PROCESS, ArrivalSchedule, Ledger, Part

__all__ = ["LAMP_RGBA", "SPINDLE_RUNNING_RAD_S", "Names", "Plant"]

GRAVITY_MPS2 = 9.81
DROP_SETTLE_S = 1.0            # a part dropped in transfer falls this long, then goes out as scrap


@dataclass
class Names:
    """Device instance names of the cell (`robot` and `pallet`: the first of `robots` and
    `pallets`, which list every one in scenario order)."""
    robot: str
    conveyor: str
    pallet: str
    machines: tuple[str, ...]   # every machining centre, one or several, in scenario order
    robots: tuple[str, ...] = ()
    pallets: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        self.robots = self.robots or (self.robot,)
        self.pallets = self.pallets or (self.pallet,)

    @property
    def all_machines(self) -> tuple[str, ...]:
        return self.machines


class Plant(PartFlow):
    """MuJoCo side of the cell; see the module docstring."""

    def __init__(self, cmap: CellMap, scenario: Scenario, log=None, home_q=None,
                 rail_stations: dict[str, dict[str, tuple[float, float]]] | None = None) -> None:
        self.cmap = cmap
        self.m = cmap.model
        self.d = mujoco.MjData(self.m)
        self.sc = scenario
        self.home_q = np.array(cmap.home_q if home_q is None else home_q, dtype=float)
        self.n = Names(scenario.robot.name, scenario.conveyor.name, scenario.pallet.name,
                       tuple(mc.name for mc in scenario.all_machines),
                       tuple(rb.name for rb in scenario.all_robots),
                       tuple(p.name for p in scenario.all_pallets))
        self.log = log or (lambda t, level, kind, detail: None)
        self.half = part_half_extents(scenario)
        self.ledger = Ledger(len(cmap.part_bodies))
        self.arrivals = ArrivalSchedule(scenario.arrivals, scenario.run.seed)
        self._weight_n = scenario.part.mass_kg * GRAVITY_MPS2
        self._dropped: dict[int, tuple[float, str]] = {}   # part id -> (time dropped, reason)
        self._last_release_body: int | None = None
        self.frame = SensorFrame()
        m, d = self.m, self.d
        self.conveyor = ConveyorIO(
            scenario.conveyor.name, m, d, self.frame, belt_geom=int(cmap.belt_geom),
            eye_adr=int(cmap.eye_adr), speed_mps=scenario.conveyor.speed_mps,
            parts_on_belt=lambda: [p.body for p in self._live() if p.where == "conveyor"],
            part_dof=lambda body: int(cmap.part_dof[body]))
        self.machines = [MachineIO(mm, m, d, self.frame, self._weight_n) for mm in cmap.machines]
        # One block per pallet; `pallets[k]` holds slots `slot_base[k]` .. of `cmap.slot_sites`.
        self.pallets: list[PalletIO] = []
        self._slot_base: list[int] = []
        base = 0
        for spec, pm in zip(scenario.all_pallets, cmap.pallets):
            self.pallets.append(PalletIO(spec.name, m, d, pm.slot_sites,
                                         swap_time_s=spec.swap_time_s,
                                         full=lambda k=len(self.pallets): self._pallet_full(k),
                                         log=lambda *a: self.log(*a)))
            self._slot_base.append(base)
            base += len(pm.slot_sites)
        self.pallet = self.pallets[0]
        # One I/O block per gripper (`r1.gA`, and `r1.gB` of a double gripper) of each robot, in
        # robot and tool order, keyed by its name.
        self.grippers = {f"{rm.name}.{name}": GripperIO(rm.name, tool, m, d, cmap.part_bodies,
                                                        cmap.part_geoms,
                                                        scenario.gripper.close_time_s, self)
                         for rm in cmap.robots for name, tool in rm.tools.items()}
        # The floor track of a mobile cell, with its stations' segments (cell.build.program).
        self.rails = [RailIO(rm, m, d, self.frame, (rail_stations or {}).get(rm.name, {}))
                      for rm in cmap.rails]
        # Every device block in composition order: the order they read, write and report in.
        self.blocks: list[DeviceIO] = [self.conveyor, *self.machines, *self.pallets,
                                       *self.grippers.values(), *self.rails]
        self.reset()

    # ------------------------------------------------------------------ set-up
    def reset(self) -> None:
        """Robot at home, door open, parts in the store; calibrate the photo-eye."""
        m, d, c = self.m, self.d, self.cmap
        mujoco.mj_resetData(m, d)
        d.qpos[c.robot_qpos] = self.home_q
        d.ctrl[c.robot_act] = self.home_q
        for i in range(len(c.part_bodies)):
            self._park(i)
        for mc in self.machines:
            mc.open_door()
        for gripper in self.grippers.values():
            gripper.reset()
        mujoco.mj_forward(m, d)
        self.conveyor.calibrate()
        for pallet in self.pallets:
            pallet.swap_until = None
        self._cache_views()

    def _cache_views(self) -> None:
        """Views and names the per-scan methods use (each MjData attribute access costs 1-2 us)."""
        m, d, c = self.m, self.d, self.cmap
        self.sensordata = d.sensordata
        self.ctrl = d.ctrl
        self.qvel = d.qvel
        self.xpos = d.xpos
        qadr, act = np.asarray(c.robot_qpos), np.asarray(c.robot_act)
        # Contiguous joint and actuator ranges become slices: views instead of fancy indexing.
        self._q_view = (d.qpos[int(qadr[0]):int(qadr[-1]) + 1]
                        if np.array_equal(qadr, np.arange(qadr[0], qadr[0] + len(qadr))) else None)
        self._ctrl_view = (d.ctrl[int(act[0]):int(act[-1]) + 1]
                           if np.array_equal(act, np.arange(act[0], act[0] + len(act))) else None)
        self._fixtures = self._fixture_accounts()
        self._part_body_ids = [int(b) for b in c.part_bodies]   # pool index -> MuJoCo body
        ids = self._part_body_ids
        self._part_rows = (slice(ids[0], ids[-1] + 1)
                           if ids and ids == list(range(ids[0], ids[0] + len(ids))) else None)
        # Fixture and pallet slots are fixed to the world in every layout (static bodies): their
        # positions are read once; a moving one would be read every scan.
        sites = [mm.fixture_site for mm in c.machines] + np.asarray(c.slot_sites).tolist()
        self._sites_static = all(m.body_weldid[m.site_bodyid[int(i)]] == 0 for i in sites)
        self._site_cache = self._site_positions()

    def _site_positions(self) -> tuple[list[tuple[float, float, float]], list[tuple[float, float]]]:
        """The (x, y, z) of every machine's fixture, in machine order, and the slots' (x, y), m."""
        d, c = self.d, self.cmap
        fixtures = [tuple(d.site_xpos[mm.fixture_site].tolist()) for mm in c.machines]
        slots = [(x, y) for x, y, _ in d.site_xpos[c.slot_sites].tolist()]
        return fixtures, slots

    def _park(self, i: int) -> None:
        adr, dof = self.cmap.part_qpos[i], self.cmap.part_dof[i]
        self.d.qpos[adr:adr + 3] = park_position(i, self.half[2])
        self.d.qpos[adr + 3:adr + 7] = (1, 0, 0, 0)
        self.d.qvel[dof:dof + 6] = -0.0   # writing qvel wakes a sleeping tree (MUJOCO-NOTES)
        self.m.geom_rgba[self.cmap.part_geoms[i]] = RAW_RGBA

    def declare(self, img) -> None:
        """Declare the plant's inputs and outputs in the signal image: every block's."""
        for block in self.blocks:
            block.declare(img)

    # ------------------------------------------------------------------ scan
    def robot_q(self) -> np.ndarray:
        """Measured joint positions of the robot (a copy)."""
        if self._q_view is not None:
            return self._q_view.copy()
        return self.d.qpos[self.cmap.robot_qpos]

    def set_robot_setpoint(self, q_sp: np.ndarray) -> None:
        """Servo setpoints of the robot's position actuators."""
        if self._ctrl_view is not None:
            self._ctrl_view[:] = q_sp
        else:
            self.d.ctrl[self.cmap.robot_act] = q_sp

    def read_inputs(self, img) -> None:
        """Sample every sensor into the input image, block by block."""
        frame = self.frame
        frame.values = self.sensordata.tolist()
        t = img.t
        for block in self.blocks:
            block.read(t, img)

    def apply_outputs(self, t: float, img, scan_s: float) -> None:
        """Apply the output image to the blocks' actuators (the grippers last: grasp welds)."""
        for block in self.blocks:
            block.write(t, img, scan_s)

    def _pallet_full(self, k: int = 0) -> bool:
        return len(self._on_pallet(k)) >= self.pallets[k].n_slots

    def _on_pallet(self, k: int = 0) -> list[Part]:
        """Finished parts on pallet k."""
        prefix = f"pallet:{self.pallets[k].name}:"
        return [p for p in self._live() if p.where.startswith(prefix) and p.state == FINISHED]

    def _live(self):
        """Released parts still in the cell, in release order (the ledger's `by_body`: a swapped
        out or scrapped part is retired from it), so per-scan work does not grow over a shift."""
        return self.ledger.by_body.values()

    def set_air(self, gripper: str, ok: bool) -> None:
        """Air (or vacuum) of gripper `gripper` (`r1.gA`) on or lost; lost: no grip force
        (cell.sim.faults)."""
        self.grippers[gripper].set_air(ok)

    def set_belt_jam(self, jammed: bool) -> None:
        """A jammed belt moves no part while `run` is on (cell.sim.faults)."""
        self.conveyor.jammed = jammed

    def _settle_drops(self, t: float) -> None:
        """Scrap each dropped part once it has fallen `DROP_SETTLE_S` (or reached the floor)."""
        for pid, (t_drop, reason) in list(self._dropped.items()):
            part = self.ledger.parts[pid]
            z = float(self.xpos[self.cmap.part_bodies[part.body], 2])
            if t - t_drop >= DROP_SETTLE_S or z < FLOOR_Z_M:
                del self._dropped[pid]
                self.scrap(t, part, reason)

    # ------------------------------------------------------------------ grippers' accounts
    def part_of_body(self, body: int) -> Part | None:
        """The live part in pool body `body`, if any (cell.sim.blocks.gripper.PartAccounts)."""
        return self.ledger.by_body.get(body)

    def picked(self, part: Part, holder: str) -> None:
        """`part` held by gripper `holder`."""
        part.where = f"robot:{holder}"
        part.state = IN_PROCESS

    def released(self, part: Part) -> None:
        """`part` let go by its gripper's opening."""
        part.where = "released"

    def dropped(self, t: float, part: Part, holder: str, reason: str) -> None:
        """`part` lost by gripper `holder` in transfer: it falls, then goes out as scrap."""
        part.where = "dropped"
        self._dropped[part.id] = (t, reason)
        self.log(t, "WARN", "part_dropped", f"part {part.id} lost by {holder}")

    # ------------------------------------------------------------------ parts
