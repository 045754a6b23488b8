"""The seam gauge of a non-synchronous station: as `cell.sim.blocks.seam_gauge.SeamGaugeIO`, with
the part frame of the part on the located carrier (its site `part<k>`, the part's centre, from
MjData: `locate` gives the part and that site's id) and the seam of the program the carrier's
tag selected (`<tf>.<st>.program`).
"""

from __future__ import annotations

from typing import Any

import mujoco

from cell.signals import SignalImage
from cell.sim.blocks.seam_gauge import SeamGaugeIO, _Trace
from cell.sim.parts import SCRAPPED
from cell.trajectory.seam_path import SeamPath


class CarrierSeamGaugeIO(SeamGaugeIO):
    """`seams` by name; `program_signal` the station's selected seam; `locate()` gives the part
    on the carrier located at the station and the site id of its frame."""

    def __init__(self, name: str, m: mujoco.MjModel, d: mujoco.MjData, *,
                 seams: dict[str, SeamPath], program_signal: str, **kwargs: Any) -> None:
        first = next(iter(seams.values()))
        super().__init__(name, m, d, seam=first, **kwargs)
        self.seams = seams
        self.program_signal = program_signal

    def read(self, t: float, image: SignalImage) -> None:
        here = self.locate()
        image[self._sig_rejected] = here is not None and here[0].state == SCRAPPED
        on = image[self._sig_on] is True
        if on and self._trace is None and here is not None:
            self.seam = self.seams[str(image[self.program_signal])]
            self._trace = _Trace(here[0], here[1])
        if on and self._trace is not None:
            d, s = self.d, self._trace.body
            R = d.site_xmat[s].reshape(3, 3)
            self._trace.points.append(R.T @ (d.site_xpos[self.tcp_site] - d.site_xpos[s]))
        elif not on and self._trace is not None:
            self._finish(t, image)
