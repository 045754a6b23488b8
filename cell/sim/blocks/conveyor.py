"""The infeed conveyor's plant side: the photo-eye at the pick position and the belt drive.

Inputs: `<cv>.part_present` (the eye's rangefinder beam shorter than `EYE_BLOCKED_FRACTION` of its
clear length, calibrated at reset). Outputs: `<cv>.run` sets the belt geom's surface velocity
(MuJoCo's `surfacevel`: exact belt speed, no joint). A jammed belt (cell.sim.faults) stands
although `run` is on.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable

import mujoco

from cell.io_decl import SignalDecl, conveyor_signals
from cell.signals import SignalImage
from cell.sim.blocks.base import DeviceIO, SensorFrame

EYE_BLOCKED_FRACTION = 0.8     # photo-eye: beam shorter than 80 % of its clear length


class ConveyorIO(DeviceIO):
    """One conveyor: `name`, its belt geom and eye sensor, its speed (m/s)."""

    def __init__(self, name: str, m: mujoco.MjModel, d: mujoco.MjData, frame: SensorFrame, *,
                 belt_geom: int, eye_adr: int, speed_mps: float,
                 parts_on_belt: Callable[[], Iterable[int]], part_dof: Callable[[int], int]) -> None:
        self.name = name
        self.m, self.d, self.frame = m, d, frame
        self.belt_geom, self.eye_adr, self.speed_mps = belt_geom, eye_adr, speed_mps
        self._parts_on_belt, self._part_dof = parts_on_belt, part_dof
        self._sig_eye, self._sig_run = f"{name}.part_present", f"{name}.run"
        self.belt_on = False
        self.jammed = False
        self.eye_clear = -1.0
        self._blocked_at = 0.0

    def signals(self) -> tuple[SignalDecl, ...]:
        return conveyor_signals(self.name)

    def calibrate(self) -> None:
        """The eye's clear beam length, read with nothing on the belt (at reset)."""
        self.eye_clear = float(self.d.sensordata[self.eye_adr])
        self._blocked_at = EYE_BLOCKED_FRACTION * self.eye_clear
        self.belt_on = False

    def read(self, t: float, image: SignalImage) -> None:
        eye = self.frame.values[self.eye_adr]
        image[self._sig_eye] = (0.0 <= eye < self._blocked_at if self.eye_clear > 0
                                else eye >= 0.0)

    def write(self, t: float, image: SignalImage, scan_s: float) -> None:
        run = bool(image[self._sig_run]) and not self.jammed
        if run == self.belt_on:
            return
        self.belt_on = run
        self.m.geom_surfacevel[self.belt_geom, :3] = (self.speed_mps if run else 0.0, 0.0, 0.0)
        if run:   # a sleeping part is not driven by a restarted belt: wake those on the belt
            qvel = self.d.qvel
            for body in self._parts_on_belt():
                dof = self._part_dof(body)
                v = qvel[dof:dof + 6]
                v[v == 0.0] = -0.0   # same value, new bits: MuJoCo wakes the tree
