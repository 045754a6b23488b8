"""The fence gate's plant side: its interlock switch to `safety.gate_closed`, and its hinge drive.

Input: `safety.gate_closed`, from the gate's hinge angle sensor (cell.devices.fence.gate_closed:
within a few degrees of shut). Output: none from the image; the gate is opened and closed by a
person (the scenario's `gate_open` / `gate_close` events, `set_open`), which the hinge's position
servo stands for: each scan it is driven to `GATE_OPEN_RAD` or shut.
"""

from __future__ import annotations

import mujoco

from cell.devices.fence import GATE_OPEN_RAD, gate_closed
from cell.io_decl import SignalDecl, gate_signals
from cell.signals import SignalImage
from cell.sim.blocks.base import DeviceIO, SensorFrame


class GateIO(DeviceIO):
    """The gate of the fence attached under `prefix` (`fence1/`): sensor `gate_pos`, actuator `gate`."""

    def __init__(self, prefix: str, m: mujoco.MjModel, d: mujoco.MjData, frame: SensorFrame) -> None:
        self.name = f"{prefix.rstrip('/')}.gate"
        self.d, self.frame = d, frame
        self.adr = int(m.sensor_adr[m.sensor(f"{prefix}gate_pos").id])
        self.act = m.actuator(f"{prefix}gate").id
        (self._sig_closed,) = (s.name for s in gate_signals())
        self.opened = False

    def signals(self) -> tuple[SignalDecl, ...]:
        return gate_signals()

    def set_open(self, opened: bool) -> None:
        """A person opens (True) or closes (False) the gate."""
        self.opened = opened

    def read(self, t: float, image: SignalImage) -> None:
        image[self._sig_closed] = gate_closed(self.frame.values[self.adr])

    def write(self, t: float, image: SignalImage, scan_s: float) -> None:
        self.d.ctrl[self.act] = GATE_OPEN_RAD if self.opened else 0.0
