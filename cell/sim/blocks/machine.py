"""A machining centre's plant side: door, fixture clamp, part-present switch, spindle, lamp.

Inputs (`<mc>.<key>`): door open / closed limit switches (within `LIMIT_TOL_M` of the end of
travel), clamp open switch, clamp closed switch (the jaw commanded closed has travelled off its
open end and stopped: on the part, or at its closed end), the fixture's part-present touch switch
(above `PRESENCE_FRACTION` of the part's weight), the spindle speed switch. Outputs: door, clamp
and spindle commands to their actuators, the status lamp's colour (model data, written when it
changes).
"""

from __future__ import annotations

import mujoco

from cell.build.cellmap import MachineMap
from cell.io_decl import SignalDecl, machine_signals
from cell.signals import SignalImage
from cell.sim.blocks.base import DeviceIO, SensorFrame

LIMIT_TOL_M = 0.005            # door and clamp limit switches: within 5 mm of the end of travel
PRESENCE_FRACTION = 0.5        # touch sensors: part present above half its weight
SPINDLE_RUNNING_RAD_S = 50.0   # spindle running switch
CLAMP_STOPPED_M_S = 1e-3       # the clamp jaw counts as stopped below this speed
# The inputs in the order they are sampled (the order of the image's change records).
READ_ORDER = ("door_open", "door_closed", "clamp_open", "clamp_closed", "part_present",
              "spindle_running")
LAMP_RGBA = {0: (0.2, 0.2, 0.2, 1), 1: (0.1, 0.85, 0.1, 1), 2: (1.0, 0.65, 0.0, 1),
             3: (0.9, 0.1, 0.1, 1)}


class MachineIO(DeviceIO):
    """One machining centre (`mm.name`), from its ids in the compiled model."""

    def __init__(self, mm: MachineMap, m: mujoco.MjModel, d: mujoco.MjData, frame: SensorFrame,
                 part_weight_n: float) -> None:
        self.name = mm.name
        self.mm, self.m, self.d, self.frame = mm, m, d, frame
        self._present_n = PRESENCE_FRACTION * part_weight_n
        self._open_at = float(mm.door_range[1]) - LIMIT_TOL_M
        self._closed_at = float(mm.door_range[0]) + LIMIT_TOL_M
        self._clamp_open_at = float(mm.clamp_range[0]) + LIMIT_TOL_M
        self._clamp_dof = int(m.jnt_dofadr[m.actuator_trnid[mm.clamp_act, 0]])
        self._spindle_hi = float(m.actuator_ctrlrange[mm.spindle_act, 1])
        self._inputs = tuple(f"{mm.name}.{key}" for key in READ_ORDER)
        self._door_cmd, self._clamp_cmd, self._spindle_cmd, self._lamp = (
            f"{mm.name}.{key}" for key in ("door_cmd", "clamp_cmd", "spindle_cmd", "lamp"))
        self._lamp_shown: int | None = None

    def signals(self) -> tuple[SignalDecl, ...]:
        return machine_signals(self.name)

    def open_door(self) -> None:
        """The door at its open end, commanded open (the cell's starting state)."""
        mm, m = self.mm, self.m
        self.d.ctrl[mm.door_act] = mm.door_range[1]
        self.d.qpos[m.jnt_qposadr[m.actuator_trnid[mm.door_act, 0]]] = mm.door_range[1]
        self._lamp_shown = None

    def read(self, t: float, image: SignalImage) -> None:
        s, mm = self.frame.values, self.mm
        door, clamp = s[mm.door_pos_adr], s[mm.clamp_pos_adr]
        clamp_open_at = self._clamp_open_at
        # The clamp switch: the jaw has travelled to the part (or its closed end), stopped.
        clamped = (float(self.d.ctrl[mm.clamp_act]) > clamp_open_at and clamp > clamp_open_at
                   and abs(float(self.d.qvel[self._clamp_dof])) < CLAMP_STOPPED_M_S)
        image.assign(self._inputs, [door >= self._open_at, door <= self._closed_at,
                                    clamp <= clamp_open_at, clamped,
                                    s[mm.fixture_touch_adr] > self._present_n,
                                    abs(s[mm.spindle_vel_adr]) > SPINDLE_RUNNING_RAD_S])

    def write(self, t: float, image: SignalImage, scan_s: float) -> None:
        mm, ctrl = self.mm, self.d.ctrl
        ctrl[mm.door_act] = mm.door_range[1] if image[self._door_cmd] else mm.door_range[0]
        ctrl[mm.clamp_act] = mm.clamp_range[1] if image[self._clamp_cmd] else mm.clamp_range[0]
        ctrl[mm.spindle_act] = self._spindle_hi if image[self._spindle_cmd] else 0.0
        lamp = int(image[self._lamp])
        if lamp != self._lamp_shown:   # the colour is model data: write it when it changes
            self.m.geom_rgba[mm.lamp_geom] = LAMP_RGBA.get(lamp, LAMP_RGBA[0])
            self._lamp_shown = lamp
