"""The light curtain's plant side: its beams, cast once per scan, to `safety.curtain_clear`.

Input: `safety.curtain_clear`, the curtain's OSSD output (cell.devices.light_curtain.curtain_clear
on the beams' readings): True while every beam reaches the receiver. The beams are rays cast at
scan rate by cell.sim.safety_beams (the same rays as MuJoCo's rangefinders). No outputs.
"""

from __future__ import annotations

import mujoco

from cell.devices.light_curtain import curtain_clear
from cell.io_decl import SignalDecl, light_curtain_signals
from cell.signals import SignalImage
from cell.sim.blocks.base import DeviceIO
from cell.sim.safety_beams import BeamCaster


class LightCurtainIO(DeviceIO):
    """The curtain attached under `prefix` (`lc1/`): `n_beams` beams across `width_m`, m."""

    def __init__(self, prefix: str, m: mujoco.MjModel, d: mujoco.MjData, n_beams: int,
                 width_m: float) -> None:
        self.name = prefix.rstrip("/")
        self.width_m = width_m
        self.beams = BeamCaster(m, d, prefix, n_beams, width_m)
        (self._sig_clear,) = (s.name for s in light_curtain_signals())

    def signals(self) -> tuple[SignalDecl, ...]:
        return light_curtain_signals()

    def read(self, t: float, image: SignalImage) -> None:
        image[self._sig_clear] = curtain_clear(self.beams.readings(), self.width_m)
