"""The output pallet's plant side: presence, a light beam per slot, the swap of a full pallet.

Inputs: `<pal>.present` (off while a swap is under way), `<pal>.slot<k>` (cell.sim.slot_eyes:
a ray up through each slot). Output: `<pal>.swap` starts a swap of `swap_time_s` when the pallet
is full; the part flow takes the finished parts out when the swap is done.
"""

from __future__ import annotations

from collections.abc import Callable

import mujoco
import numpy as np

from cell.io_decl import SignalDecl, pallet_signals
from cell.signals import SignalImage
from cell.sim.blocks.base import DeviceIO
from cell.sim.slot_eyes import SlotEyes

Log = Callable[[float, str, str, str], None]


class PalletIO(DeviceIO):
    """One pallet: `name`, its slot sites, the swap time (s) and `full()` from the part flow."""

    def __init__(self, name: str, m: mujoco.MjModel, d: mujoco.MjData, slot_sites: np.ndarray, *,
                 swap_time_s: float, full: Callable[[], bool], log: Log) -> None:
        self.name = name
        self.n_slots = len(slot_sites)
        self.eyes = SlotEyes(m, d, slot_sites)
        self.swap_time_s = swap_time_s
        self._full, self._log = full, log
        self._inputs = (f"{name}.present",) + tuple(f"{name}.slot{k}" for k in range(self.n_slots))
        self._sig_swap = f"{name}.swap"
        self.swap_until: float | None = None

    def signals(self) -> tuple[SignalDecl, ...]:
        return pallet_signals(self.name, self.n_slots)

    def read(self, t: float, image: SignalImage) -> None:
        image.assign(self._inputs, [self.swap_until is None, *self.eyes.read()])

    def write(self, t: float, image: SignalImage, scan_s: float) -> None:
        if image[self._sig_swap] and self.swap_until is None and self._full():
            self.swap_until = t + self.swap_time_s
            self._log(t, "INFO", "pallet_swap", f"{self.name} full: swapping ({self.swap_time_s:g} s)")

    def swap_done(self, t: float) -> bool:
        """True once, at the first scan after a swap's time has run out (then it is over)."""
        if self.swap_until is not None and t >= self.swap_until:
            self.swap_until = None
            return True
        return False
