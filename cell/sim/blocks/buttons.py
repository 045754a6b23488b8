"""The safety push buttons' plant side: the emergency stop and the reset button.

Inputs: `safety.estop_ok` (the e-stop's normally closed contacts: False while it is pressed, a
latching button released by hand) and `safety.reset` (True while the reset button is held, for
`pulse_s` after each press). A person presses them (the scenario's `estop_press`,
`estop_release` and `reset` events). No outputs.
"""

from __future__ import annotations

import math

from cell.io_decl import SignalDecl, estop_signals, reset_button_signals
from cell.signals import SignalImage
from cell.sim.blocks.base import DeviceIO


class EStopIO(DeviceIO):
    """The cell's emergency stop button (one, wired under `safety.`)."""

    def __init__(self, name: str = "estop") -> None:
        self.name = name
        (self._sig_ok,) = (s.name for s in estop_signals())
        self.pressed = False

    def signals(self) -> tuple[SignalDecl, ...]:
        return estop_signals()

    def press(self) -> None:
        """Pressed: it latches until released."""
        self.pressed = True

    def release(self) -> None:
        """Released (turned or pulled back by hand)."""
        self.pressed = False

    def read(self, t: float, image: SignalImage) -> None:
        image[self._sig_ok] = not self.pressed


class ResetButtonIO(DeviceIO):
    """The safety reset button, held `pulse_s` (s) at each press."""

    def __init__(self, pulse_s: float, name: str = "reset") -> None:
        self.name = name
        self.pulse_s = pulse_s
        (self._sig_reset,) = (s.name for s in reset_button_signals())
        self._held_until = -math.inf

    def signals(self) -> tuple[SignalDecl, ...]:
        return reset_button_signals()

    def press(self, t: float) -> None:
        """Pressed at `t` (s), held for `pulse_s`."""
        self._held_until = t + self.pulse_s

    def read(self, t: float, image: SignalImage) -> None:
        image[self._sig_reset] = t < self._held_until
