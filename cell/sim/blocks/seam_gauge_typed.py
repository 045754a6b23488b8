"""The seam gauge of an indexing station that works a mix of part types: as
`cell.sim.blocks.seam_gauge.SeamGaugeIO`, and at the start of each pass it takes the seam of the
program for the part type the line tracks at its nest (`<tf>.<st>.tag`).
"""

from __future__ import annotations

from typing import Any

import mujoco

from cell.signals import SignalImage
from cell.sim.blocks.seam_gauge import SeamGaugeIO
from cell.trajectory.seam_path import SeamPath


class TypedSeamGaugeIO(SeamGaugeIO):
    """`seams_by_type`: part type -> the seam its program traces; `tag_signal` the station's
    tracked part type."""

    def __init__(self, name: str, m: mujoco.MjModel, d: mujoco.MjData, *,
                 seams_by_type: dict[str, SeamPath], tag_signal: str, **kwargs: Any) -> None:
        super().__init__(name, m, d, seam=next(iter(seams_by_type.values())), **kwargs)
        self.seams_by_type = dict(seams_by_type)
        self.tag_signal = tag_signal

    def read(self, t: float, image: SignalImage) -> None:
        if self._trace is None and image[self._sig_on] is True:
            self.seam = self.seams_by_type.get(str(image[self.tag_signal]), self.seam)
        super().read(t, image)
