"""The one protocol of a plant-side device block: fixed hooks, each a no-op unless overridden.

Per PLC scan the plant calls, for every block in composition order: `read` (sensors -> input
image), then, after the controllers scanned, `write` (output image -> actuators). `declare` puts
the block's signals into the image once at build time; `report` gives the block's section of the
run's report; `still` says whether the block lets the physics coast through the next scan period
(nothing of it moves or is about to). A block never reads another block's MjData entries.
"""

from __future__ import annotations

from typing import Any

from cell.io_decl import SignalDecl
from cell.signals import SignalImage


class SensorFrame:
    """MuJoCo's sensor readings of one scan as Python floats, read once for every block.

    The plant fills `values` (one `sensordata.tolist()`) before any block reads; a block indexes
    it by the sensor addresses it resolved at build time (a list index costs far less than an
    MjData access, and comparing Python floats gives Python bools the image takes as they are).
    """

    __slots__ = ("values",)

    def __init__(self) -> None:
        self.values: list[float] = []


class DeviceIO:
    """Base of every device block: `name` is the instance (`cv1`, `mc2`, `r1.gA`)."""

    name: str = ""

    def signals(self) -> tuple[SignalDecl, ...]:
        """The block's signals, from its device type's declaration."""
        return ()

    def declare(self, image: SignalImage) -> None:
        """Declare the block's signals in `image` (kind, initial value, doc)."""
        for s in self.signals():
            image.declare(s.name, s.kind, s.initial, s.doc)

    def read(self, t: float, image: SignalImage) -> None:
        """Sample the device's sensors into the input image."""

    def write(self, t: float, image: SignalImage, scan_s: float) -> None:
        """Apply the output image to the device's actuators."""

    def report(self, sim_time_s: float) -> dict[str, Any]:
        """The block's section of the report (empty: it has none)."""
        return {}

    def still(self) -> bool:
        """True when nothing of the device moves or is about to (coasting may go on)."""
        return True
