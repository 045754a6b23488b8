"""The robot drives' safe torque off input: `safety.power_on` to the drives and their brakes.

Output: `safety.power_on` (the safety controller's: False in a category 0 stop and at the end of
a category 1 stop) switches the drives through cell.sim.safety_power.DrivePower (torque off and
holding brakes applied, or brakes released and torque back). No inputs. Its report counts the
power cuts.
"""

from __future__ import annotations

from typing import Any

from cell.io_decl import SignalDecl, drive_power_signals
from cell.signals import SignalImage
from cell.sim.blocks.base import DeviceIO
from cell.sim.safety_power import DrivePower


class DrivePowerIO(DeviceIO):
    """The drives of the robot whose `DrivePower` this is."""

    def __init__(self, power: DrivePower, name: str = "drives") -> None:
        self.name = name
        self.power = power
        (self._sig_power,) = (s.name for s in drive_power_signals())

    def signals(self) -> tuple[SignalDecl, ...]:
        return drive_power_signals()

    def write(self, t: float, image: SignalImage, scan_s: float) -> None:
        self.power.set(bool(image[self._sig_power]))

    def report(self, sim_time_s: float) -> dict[str, Any]:
        """How many times the drives' power was cut."""
        return {"power_cuts": self.power.cuts}
