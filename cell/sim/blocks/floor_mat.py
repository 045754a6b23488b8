"""The floor mat's plant side: its touch sensor to `safety.mat_pressed`, with a release delay.

Input: `safety.mat_pressed`, True from the first scan the mat's touch force is above its threshold
(cell.devices.floor_mat.mat_pressed) until `MAT_RELEASE_DELAY_S` after the last such scan. No
outputs.
"""

from __future__ import annotations

import math

import mujoco

from cell.devices.floor_mat import mat_pressed
from cell.io_decl import SignalDecl, floor_mat_signals
from cell.signals import SignalImage
from cell.sim.blocks.base import DeviceIO, SensorFrame

# Off-delay of the mat output: a foot landing on the mat's edge bounces the force around the
# threshold for a few steps; the output is held pressed this long after the force drops (a
# release delay errs on the safe side; the mat's detection itself is not delayed), s.
MAT_RELEASE_DELAY_S = 0.1


class FloorMatIO(DeviceIO):
    """The mat attached under `prefix` (`mat1/`), read from its touch sensor `<prefix>mat`."""

    def __init__(self, prefix: str, m: mujoco.MjModel, frame: SensorFrame) -> None:
        self.name = prefix.rstrip("/")
        self.frame = frame
        self.adr = int(m.sensor_adr[m.sensor(f"{prefix}mat").id])
        (self._sig_pressed,) = (s.name for s in floor_mat_signals())
        self._pressed_until = -math.inf

    def signals(self) -> tuple[SignalDecl, ...]:
        return floor_mat_signals()

    def read(self, t: float, image: SignalImage) -> None:
        if mat_pressed(self.frame.values[self.adr]):
            self._pressed_until = t + MAT_RELEASE_DELAY_S
        image[self._sig_pressed] = t < self._pressed_until
