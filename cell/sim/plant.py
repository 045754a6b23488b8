"""The plant: MjData of the cell, its sensors as the input image, its actuators from the outputs.

Once per PLC scan the plant samples sensors into digital and analogue inputs (`read_inputs`) and
applies the output image to actuators, the belt and the grasp welds (`apply_outputs`); between
scans MuJoCo steps. The plant also keeps the cell's accounting of parts (released, where, machined,
finished, scrapped), which a real cell's MES would keep: it reads positions, the controllers never.
The devices' own I/O lives in their blocks (cell.sim.blocks: the conveyor, every machining centre
under its own name, the pallet), run in composition order; the plant holds MjData, the grippers'
grasp welds and the part accounting between them.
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
from cell.sim.blocks.machine import LAMP_RGBA, SPINDLE_RUNNING_RAD_S, MachineIO
from cell.sim.blocks.pallet import PalletIO
from cell.io_decl import gripper_signals
from cell.sim.part_flow import FLOOR_Z_M, PartFlow
from cell.sim.parts import FINISHED, IN_PROCESS, ArrivalSchedule, Ledger, Part

__all__ = ["LAMP_RGBA", "SPINDLE_RUNNING_RAD_S", "Names", "Plant"]

GRAVITY_MPS2 = 9.81
PAD_FORCE_MIN_N = 3.0          # grasp sensed: both pads pressed at least this hard
CUP_FORCE_MIN_N = 1.0          # vacuum ok: the cup face pressed on the part
FINGER_OPEN_TOL_M = 0.002      # gripper "open" switch: within 2 mm of the open limit
DROP_SETTLE_S = 1.0            # a part dropped in transfer falls this long, then goes out as scrap


@dataclass
class Names:
    """Device instance names of the cell."""
    robot: str
    conveyor: str
    machine: str
    pallet: str
    machines: tuple[str, ...] = ()   # every machining centre, the first is `machine`

    @property
    def all_machines(self) -> tuple[str, ...]:
        return self.machines or (self.machine,)


class Plant(PartFlow):
    """MuJoCo side of the cell; see the module docstring."""

    def __init__(self, cmap: CellMap, scenario: Scenario, log=None, home_q=None) -> None:
        self.cmap = cmap
        self.m = cmap.model
        self.d = mujoco.MjData(self.m)
        self.sc = scenario
        self.home_q = np.array(cmap.home_q if home_q is None else home_q, dtype=float)
        self.n = Names(scenario.robot.name, scenario.conveyor.name, scenario.machine.name,
                       scenario.pallet.name, tuple(mc.name for mc in scenario.all_machines))
        self.log = log or (lambda t, level, kind, detail: None)
        self.half = part_half_extents(scenario)
        self.ledger = Ledger(len(cmap.part_bodies))
        self.arrivals = ArrivalSchedule(scenario.arrivals, scenario.run.seed)
        self._weight_n = scenario.part.mass_kg * GRAVITY_MPS2
        self._tool_ramp = {name: 0.0 for name in cmap.tools}
        self._tool_cmd = {name: False for name in cmap.tools}
        self._held: dict[str, Part | None] = {name: None for name in cmap.tools}
        self.air_lost: set[str] = set()   # tools without air / vacuum (cell.sim.faults)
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
        self.pallet = PalletIO(scenario.pallet.name, m, d, cmap.slot_sites,
                               swap_time_s=scenario.pallet.swap_time_s, full=self._pallet_full,
                               log=lambda *a: self.log(*a))
        # Every device block in composition order: the order they read, write and report in.
        self.blocks: list[DeviceIO] = [self.conveyor, *self.machines, self.pallet]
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
        for tool in c.tools.values():
            d.ctrl[tool.actuator] = tool.ctrl_open
        mujoco.mj_forward(m, d)
        self.conveyor.calibrate()
        self.pallet.swap_until = None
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
        # Switch thresholds as Python floats: comparing against numpy scalars gives numpy bools,
        # which the signal image converts one by one.
        self._finger_open_at = {name: float(tool.ctrl_open) - FINGER_OPEN_TOL_M
                                for name, tool in c.tools.items() if not tool.vacuum}
        r = self.n.robot
        self._fixtures = self._fixture_accounts()
        self._tool_sig = [(name, tool, f"{r}.{name}.grasp_ok", f"{r}.{name}.open", f"{r}.{name}.close")
                          for name, tool in c.tools.items()]
        self._tool_inputs = tuple(sig for _, _, grasp, opened, _ in self._tool_sig
                                  for sig in (grasp, opened))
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
        """Declare the plant's inputs and outputs in the signal image: every block's, then the
        grippers'."""
        for block in self.blocks:
            block.declare(img)
        for tool in self.cmap.tools:
            for sig in gripper_signals(self.n.robot, tool):
                img.declare(sig.name, sig.kind, sig.initial, sig.doc)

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
        """Sample every sensor into the input image: the blocks', then the grippers'."""
        frame = self.frame
        frame.values = s = self.sensordata.tolist()
        t = img.t
        for block in self.blocks:
            block.read(t, img)
        ctrl, values = self.ctrl, []
        for name, tool, _, _, _ in self._tool_sig:
            values.append(self._held[name] is not None)
            if tool.vacuum:
                values.append(bool(ctrl[tool.actuator] <= tool.ctrl_open + 1e-9))
            else:
                values.append(s[tool.position_adr] >= self._finger_open_at[name])
        img.assign(self._tool_inputs, values)

    def apply_outputs(self, t: float, img, scan_s: float) -> None:
        """Apply the output image to the blocks' actuators, then the grippers and grasp welds."""
        for block in self.blocks:
            block.write(t, img, scan_s)
        for name, _, _, _, close_sig in self._tool_sig:
            self._drive_tool(t, name, bool(img[close_sig]), scan_s)

    def _pallet_full(self) -> bool:
        return len(self._on_pallet()) >= len(self.cmap.slot_sites)

    def _on_pallet(self) -> list[Part]:
        return [p for p in self._live() if p.where.startswith("pallet:") and p.state == FINISHED]

    def _live(self):
        """Released parts still in the cell, in release order (the ledger's `by_body`: a swapped
        out or scrapped part is retired from it), so per-scan work does not grow over a shift."""
        return self.ledger.by_body.values()

    def set_air(self, tool: str, ok: bool) -> None:
        """Air (or vacuum) of gripper `tool` on or lost; lost: no grip force (cell.sim.faults)."""
        if ok:
            self.air_lost.discard(tool)
        else:
            self.air_lost.add(tool)

    def set_belt_jam(self, jammed: bool) -> None:
        """A jammed belt moves no part while `run` is on (cell.sim.faults)."""
        self.conveyor.jammed = jammed

    def _drive_tool(self, t: float, name: str, close: bool, scan_s: float) -> None:
        """Ramp the gripper command; weld a part once the grasp is sensed, release on open."""
        tool = self.cmap.tools[name]
        ramp_step = scan_s / max(self.sc.gripper.close_time_s, 1e-6)
        x = self._tool_ramp[name]
        grip = close and name not in self.air_lost   # air loss: no grip force, whatever the valve
        x = min(1.0, x + ramp_step) if grip else 0.0   # opening is not ramped: a valve
        self._tool_ramp[name] = x
        self.ctrl[tool.actuator] = tool.ctrl_open + x * (tool.ctrl_closed - tool.ctrl_open)
        if grip and self._held[name] is None:
            part = self._sensed_part(tool)
            if part is not None:
                self._weld(tool, part)
                self._held[name] = part
                part.where = f"robot:{name}"
                part.state = IN_PROCESS
        elif not grip and self._held[name] is not None:
            part = self._held[name]
            self.d.eq_active[tool.welds[part.body]] = 0
            self._held[name] = None
            part.where = "released"
            if close:   # lost, not released: physics drops it; it goes out as scrap
                part.where = "dropped"
                self._dropped[part.id] = (t, f"dropped in transfer: {self.n.robot}.{name} lost "
                                             "its grip (air loss)")
                self.log(t, "WARN", "part_dropped", f"part {part.id} lost by {self.n.robot}.{name}")

    def _settle_drops(self, t: float) -> None:
        """Scrap each dropped part once it has fallen `DROP_SETTLE_S` (or reached the floor)."""
        for pid, (t_drop, reason) in list(self._dropped.items()):
            part = self.ledger.parts[pid]
            z = float(self.xpos[self.cmap.part_bodies[part.body], 2])
            if t - t_drop >= DROP_SETTLE_S or z < FLOOR_Z_M:
                del self._dropped[pid]
                self.scrap(t, part, reason)

    def _sensed_part(self, tool) -> Part | None:
        """The part touching the gripper's pads (all pads for fingers), if pressed hard enough."""
        s = self.d.sensordata
        limit = CUP_FORCE_MIN_N if tool.vacuum else PAD_FORCE_MIN_N
        if any(s[a] < limit for a in tool.sensor_adr):
            return None
        touching = set()
        part_of_geom = {int(g): i for i, g in enumerate(self.cmap.part_geoms)}
        for k in range(self.d.ncon):
            con = self.d.contact[k]
            g1, g2 = int(con.geom1), int(con.geom2)
            if g1 in tool.pad_geoms and g2 in part_of_geom:
                touching.add(part_of_geom[g2])
            elif g2 in tool.pad_geoms and g1 in part_of_geom:
                touching.add(part_of_geom[g1])
        for body in sorted(touching):
            if body in self.ledger.by_body:
                return self.ledger.by_body[body]
        return None

    def _weld(self, tool, part: Part) -> None:
        """Activate the palm-part weld at the current relative pose (MUJOCO-NOTES pitfall)."""
        m, d = self.m, self.d
        eq = tool.welds[part.body]
        palm, body = tool.palm_body, self.cmap.part_bodies[part.body]
        R_palm = d.xmat[palm].reshape(3, 3)
        rel_pos = R_palm.T @ (d.xpos[body] - d.xpos[palm])
        q_inv = np.zeros(4)
        mujoco.mju_negQuat(q_inv, d.xquat[palm])
        rel_quat = np.zeros(4)
        mujoco.mju_mulQuat(rel_quat, q_inv, d.xquat[body])
        m.eq_data[eq, 0:3] = 0.0
        m.eq_data[eq, 3:6] = rel_pos
        m.eq_data[eq, 6:10] = rel_quat
        m.eq_data[eq, 10] = 1.0
        d.eq_active[eq] = 1

    # ------------------------------------------------------------------ parts
