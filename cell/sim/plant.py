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
from cell.sim.blocks.gripper import GripperIO
from cell.sim.part_flow import FLOOR_Z_M, PartFlow
from cell.sim.parts import FINISHED, IN_PROCESS, ArrivalSchedule, Ledger, Part
from cell.sim.slot_eyes import SlotEyes

GRAVITY_MPS2 = 9.81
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
        # One I/O block per gripper (`gA`, and `gB` of a double gripper), in tool order.
        self.grippers = {name: GripperIO(self.n.robot, tool, self.m, self.d, cmap.part_bodies,
                                         cmap.part_geoms, scenario.gripper.close_time_s, self)
                         for name, tool in cmap.tools.items()}
        self._swap_until: float | None = None
        self._belt_on = False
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
        for gripper in self.grippers.values():
            gripper.reset()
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
        cv, pal = self.n.conveyor, self.n.pallet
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
        self._input_sig = tuple(
            [self._sig["cv.part_present"]]
            + [sig[key] for sig in self._mc_sig for key in MACHINE_INPUTS]
            + [self._sig["pal.present"]]
            + self._slot_sig)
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
        cv, pal = self.n.conveyor, self.n.pallet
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
        for name, doc in di:
            img.declare(name, "DI", False, doc)
        do = [(f"{cv}.run", False, "conveyor run")]
        for mc in machines:
            do += [(f"{mc}.door_cmd", True, "door open (1) / close (0)"),
                   (f"{mc}.clamp_cmd", False, "clamp (1) / unclamp (0)"),
                   (f"{mc}.spindle_cmd", False, "spindle run")]
        do += [(f"{pal}.swap", False, "swap the full pallet")]
        for name, initial, doc in do:
            img.declare(name, "DO", initial, doc)
        for mc in machines:
            img.declare(f"{mc}.lamp", "DO", 0, "status lamp: 0 off, 1 green, 2 amber, 3 red")
        for gripper in self.grippers.values():
            gripper.declare(img)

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
        img.assign(self._input_sig, values)
        for gripper in self.grippers.values():
            gripper.read(img.t, img)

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
        for gripper in self.grippers.values():
            gripper.write(t, img, scan_s)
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
        self.grippers[tool].set_air(ok)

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
        self.log(t, "WARN", "part_dropped", f"part {part.id} lost by {self.n.robot}.{holder}")

    # ------------------------------------------------------------------ parts
