"""The floor mat's plant side: its touch sensor to `safety.mat_pressed`, with a release delay.

Input: `safety.mat_pressed`, True from the first scan the mat's touch force is above its threshold
(cell.devices.floor_mat.mat_pressed) until `MAT_RELEASE_DELAY_S` after the last such scan. No
outputs. Several mats on one control unit (a mat system, EN ISO 13856-1: the mobile cell's rows
along its track) give one output: pressed when any of them is.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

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
    """The mat attached under `prefix` (`mat1/`), read from its touch sensor `<prefix>mat`, or
    the mats under each of several prefixes (a mat system, named by the first)."""

    def __init__(self, prefix: str | Sequence[str], m: mujoco.MjModel, frame: SensorFrame) -> None:
        prefixes = [prefix] if isinstance(prefix, str) else list(prefix)
        self.name = prefixes[0].rstrip("/")
        self.frame = frame
        self.adrs = [int(m.sensor_adr[m.sensor(f"{p}mat").id]) for p in prefixes]
        self.adr = self.adrs[0]
        (self._sig_pressed,) = (s.name for s in floor_mat_signals())
        self._pressed_until = -math.inf

    def signals(self) -> tuple[SignalDecl, ...]:
        return floor_mat_signals()

    def read(self, t: float, image: SignalImage) -> None:
        values = self.frame.values
        if any(mat_pressed(values[a]) for a in self.adrs):
            self._pressed_until = t + MAT_RELEASE_DELAY_S
        image[self._sig_pressed] = t < self._pressed_until
