"""The plant: MjData of the cell, its sensors as the input image, its actuators from the outputs.

Once per PLC scan the plant samples sensors into digital and analogue inputs (`read_inputs`) and
applies the output image to actuators, the belt and the grasp welds (`apply_outputs`); between
scans MuJoCo steps. The plant also keeps the cell's accounting of parts (released, where, machined,
finished, scrapped), which a real cell's MES would keep: it reads positions, the controllers never.
Every machining centre has the same I/O under its own name (`mc1.door_open`, `mc2.door_open`),
read and written by one loop over the machines in scenario order.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from cell.build.assemble import (RAW_RGBA, park_position,
                                 part_half_extents)
from cell.build.cellmap import CellMap
from cell.scenario import Scenario
from cell.sim.part_flow import FLOOR_Z_M, PartFlow
from cell.sim.parts import FINISHED, IN_PROCESS, ArrivalSchedule, Ledger, Part
from cell.sim.slot_eyes import SlotEyes

GRAVITY_MPS2 = 9.81
PAD_FORCE_MIN_N = 3.0          # grasp sensed: both pads pressed at least this hard
CUP_FORCE_MIN_N = 1.0          # vacuum ok: the cup face pressed on the part
FINGER_OPEN_TOL_M = 0.002      # gripper "open" switch: within 2 mm of the open limit
LIMIT_TOL_M = 0.005            # door and clamp limit switches: within 5 mm of the end of travel
PRESENCE_FRACTION = 0.5        # touch sensors: part present above half its weight
SPINDLE_RUNNING_RAD_S = 50.0   # spindle running switch
EYE_BLOCKED_FRACTION = 0.8     # photo-eye: beam shorter than 80 % of its clear length
DROP_SETTLE_S = 1.0            # a part dropped in transfer falls this long, then goes out as scrap
# A machine's signals, `<machine>.<key>`: its inputs in the order of the image's change records,
# then its outputs.
MACHINE_INPUTS = ("door_open", "door_closed", "clamp_open", "clamp_closed", "part_present",
                  "spindle_running")
MACHINE_SIGNALS = MACHINE_INPUTS + ("door_cmd", "clamp_cmd", "spindle_cmd", "lamp")
LAMP_RGBA = {0: (0.2, 0.2, 0.2, 1), 1: (0.1, 0.85, 0.1, 1), 2: (1.0, 0.65, 0.0, 1),
             3: (0.9, 0.1, 0.1, 1)}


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
        self._swap_until: float | None = None
        self._belt_on = False
        self.air_lost: set[str] = set()   # tools without air / vacuum (cell.sim.faults)
        self.belt_jammed = False          # belt surface stands although cv1.run is on
        self._dropped: dict[int, tuple[float, str]] = {}   # part id -> (time dropped, reason)
        self._eye_clear = -1.0
        self._last_release_body: int | None = None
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
        for mc in c.machines:
            d.ctrl[mc.door_act] = mc.door_range[1]
            d.qpos[self.m.jnt_qposadr[self.m.actuator_trnid[mc.door_act, 0]]] = mc.door_range[1]
        for tool in c.tools.values():
            d.ctrl[tool.actuator] = tool.ctrl_open
        mujoco.mj_forward(m, d)
        self._eye_clear = float(d.sensordata[c.eye_adr])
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
        r, cv, pal = self.n.robot, self.n.conveyor, self.n.pallet
        self._sig = {key: f"{dev}.{key.split('.', 1)[1]}" for key, dev in (
            ("cv.part_present", cv), ("cv.run", cv), ("pal.present", pal), ("pal.swap", pal))}
        # Every machine's signals by key (`_mc_sig[k]["spindle_running"]`).
        self._mc_sig = [{key: f"{mm.name}.{key}" for key in MACHINE_SIGNALS} for mm in c.machines]
        self._mc_in, self._mc_out = self._machine_io()
        self._lamp_shown: list[int | None] = [None] * len(c.machines)   # per machine, as drawn
        self._fixtures = self._fixture_accounts()
        self._slot_sig = [f"{pal}.slot{k}" for k in range(len(c.slot_sites))]
        self._eye_blocked_at = EYE_BLOCKED_FRACTION * self._eye_clear
        self._present_n = PRESENCE_FRACTION * self._weight_n
        self._slot_eyes = SlotEyes(m, d, c.slot_sites)
        self._tool_sig = [(name, tool, f"{r}.{name}.grasp_ok", f"{r}.{name}.open", f"{r}.{name}.close")
                          for name, tool in c.tools.items()]
        self._input_sig = tuple(
            [self._sig["cv.part_present"]]
            + [sig[key] for sig in self._mc_sig for key in MACHINE_INPUTS]
            + [self._sig["pal.present"]]
            + self._slot_sig + [sig for _, _, grasp, opened, _ in self._tool_sig
                                for sig in (grasp, opened)])
        self._part_body_ids = [int(b) for b in c.part_bodies]   # pool index -> MuJoCo body
        ids = self._part_body_ids
        self._part_rows = (slice(ids[0], ids[-1] + 1)
                           if ids and ids == list(range(ids[0], ids[0] + len(ids))) else None)
        # Fixture and pallet slots are fixed to the world in every layout (static bodies): their
        # positions are read once; a moving one would be read every scan.
        sites = [mm.fixture_site for mm in c.machines] + np.asarray(c.slot_sites).tolist()
        self._sites_static = all(m.body_weldid[m.site_bodyid[int(i)]] == 0 for i in sites)
        self._site_cache = self._site_positions()

    def _machine_io(self) -> tuple[tuple[tuple, ...], tuple[tuple, ...]]:
        """Per machine, in machine order: what `read_inputs` and `apply_outputs` use, as Python
        numbers (switch thresholds as floats) and signal names."""
        m, c = self.m, self.cmap
        ins, outs = [], []
        for mm, sig in zip(c.machines, self._mc_sig):
            ins.append((mm.door_pos_adr, mm.clamp_pos_adr, mm.fixture_touch_adr,
                        mm.spindle_vel_adr, float(mm.door_range[1]) - LIMIT_TOL_M,
                        float(mm.door_range[0]) + LIMIT_TOL_M,
                        float(mm.clamp_range[0]) + LIMIT_TOL_M,
                        int(m.jnt_dofadr[m.actuator_trnid[mm.clamp_act, 0]]), mm.clamp_act))
            outs.append((mm.door_act, mm.door_range, mm.clamp_act, mm.clamp_range, mm.spindle_act,
                         float(m.actuator_ctrlrange[mm.spindle_act, 1]), mm.lamp_geom,
                         sig["door_cmd"], sig["clamp_cmd"], sig["spindle_cmd"], sig["lamp"]))
        return tuple(ins), tuple(outs)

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
        """Declare the plant's inputs and outputs in the signal image."""
        r, cv, pal = self.n.robot, self.n.conveyor, self.n.pallet
        machines = self.n.all_machines
        di = [(f"{cv}.part_present", "photo-eye at the pick position")]
        for mc in machines:
            di += [(f"{mc}.door_open", "door open limit switch"),
                   (f"{mc}.door_closed", "door closed limit switch"),
                   (f"{mc}.clamp_closed", "fixture clamp closed switch"),
                   (f"{mc}.clamp_open", "fixture clamp open switch"),
                   (f"{mc}.part_present", "part-present switch in the fixture"),
                   (f"{mc}.spindle_running", "spindle speed switch")]
        di += [(f"{pal}.present", "a pallet is in place")]
        di += [(f"{pal}.slot{k}", f"part present in pallet slot {k}")
               for k in range(len(self.cmap.slot_sites))]
        for tool in self.cmap.tools:
            di += [(f"{r}.{tool}.grasp_ok", "grasp sensed"), (f"{r}.{tool}.open", "gripper open")]
        for name, doc in di:
            img.declare(name, "DI", False, doc)
        do = [(f"{cv}.run", False, "conveyor run")]
        for mc in machines:
            do += [(f"{mc}.door_cmd", True, "door open (1) / close (0)"),
                   (f"{mc}.clamp_cmd", False, "clamp (1) / unclamp (0)"),
                   (f"{mc}.spindle_cmd", False, "spindle run")]
        do += [(f"{pal}.swap", False, "swap the full pallet")]
        do += [(f"{r}.{tool}.close", False, "gripper close / vacuum on") for tool in self.cmap.tools]
        for name, initial, doc in do:
            img.declare(name, "DO", initial, doc)
        for mc in machines:
            img.declare(f"{mc}.lamp", "DO", 0, "status lamp: 0 off, 1 green, 2 amber, 3 red")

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
        """Sample every sensor into the input image."""
        s, c, qvel, ctrl = self.sensordata.tolist(), self.cmap, self.qvel, self.ctrl
        eye, present = s[c.eye_adr], self._present_n
        # In the order of `_input_sig` (the order of the image's change records).
        values = [0.0 <= eye < self._eye_blocked_at if self._eye_clear > 0 else eye >= 0.0]
        for door_adr, clamp_adr, touch_adr, vel_adr, open_at, closed_at, clamp_open_at, dof, act \
                in self._mc_in:
            door, clamp = s[door_adr], s[clamp_adr]
            # The clamp switch: the jaw has travelled to the part (or its closed end), stopped.
            clamped = (float(ctrl[act]) > clamp_open_at and clamp > clamp_open_at
                       and abs(float(qvel[dof])) < 1e-3)
            values += (door >= open_at, door <= closed_at, clamp <= clamp_open_at, clamped,
                       s[touch_adr] > present, abs(s[vel_adr]) > SPINDLE_RUNNING_RAD_S)
        values.append(self._swap_until is None)
        values += self._slot_eyes.read()
        for name, tool, _, _, _ in self._tool_sig:
            values.append(self._held[name] is not None)
            if tool.vacuum:
                values.append(bool(ctrl[tool.actuator] <= tool.ctrl_open + 1e-9))
            else:
                values.append(s[tool.position_adr] >= self._finger_open_at[name])
        img.assign(self._input_sig, values)

    def apply_outputs(self, t: float, img, scan_s: float) -> None:
        """Apply the output image to the actuators, belt, lamp, grasp welds and pallet."""
        ctrl, k, shown = self.ctrl, self._sig, self._lamp_shown
        pal = self.n.pallet
        self._set_belt(bool(img[k["cv.run"]]))
        for i, (door, door_range, clamp, clamp_range, spindle, spindle_hi, lamp_geom, door_sig,
                clamp_sig, spindle_sig, lamp_sig) in enumerate(self._mc_out):
            ctrl[door] = door_range[1] if img[door_sig] else door_range[0]
            ctrl[clamp] = clamp_range[1] if img[clamp_sig] else clamp_range[0]
            ctrl[spindle] = spindle_hi if img[spindle_sig] else 0.0
            lamp = int(img[lamp_sig])
            if lamp != shown[i]:   # the colour is model data: write it when it changes
                self.m.geom_rgba[lamp_geom] = LAMP_RGBA.get(lamp, LAMP_RGBA[0])
                shown[i] = lamp
        for name, _, _, _, close_sig in self._tool_sig:
            self._drive_tool(t, name, bool(img[close_sig]), scan_s)
        if img[k["pal.swap"]] and self._swap_until is None and self._pallet_full():
            self._swap_until = t + self.sc.pallet.swap_time_s
            self.log(t, "INFO", "pallet_swap", f"{pal} full: swapping ({self.sc.pallet.swap_time_s:g} s)")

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
        self.belt_jammed = jammed

    def _set_belt(self, run: bool) -> None:
        run = run and not self.belt_jammed
        if run == self._belt_on:
            return
        self._belt_on = run
        c = self.cmap
        speed = self.sc.conveyor.speed_mps if run else 0.0
        self.m.geom_surfacevel[c.belt_geom, :3] = (speed, 0.0, 0.0)
        if run:   # a sleeping part is not driven by a restarted belt: wake those on the belt
            for part in self._live():
                if part.where == "conveyor":
                    dof = c.part_dof[part.body]
                    v = self.d.qvel[dof:dof + 6]
                    v[v == 0.0] = -0.0   # same value, new bits: MuJoCo wakes the tree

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
