"""A station's seam gauge: the tcp's deviation from the seam, measured in MuJoCo.

While the station's `process_on` is set, every scan takes the robot's `tcp` site position and
the pose of the part body at the station's nest from MjData and expresses the tcp in the part's
frame, part_p_tcp = R_part^T (world_p_tcp - world_p_part); when the process goes off, the
deviation of each sample from the seam (its distance to the nearest point of the path,
cell.trajectory.seam_path) gives the part's RMS and maximum (mm). A maximum beyond the station's
tolerance rejects the part (scrapped, reason `seam_deviation`). Input `<st>.part_rejected`: the
part now resting at the nest carries a reject mark.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Protocol

import mujoco
import numpy as np

from cell.io_decl import SignalDecl
from cell.io_inline import station_signals
from cell.signals import SignalImage
from cell.sim.blocks.base import DeviceIO
from cell.sim.parts import SCRAPPED, Part
from cell.trajectory.seam_path import SeamPath

SEAM_DEVIATION = "seam_deviation"   # the scrap reason


class PartsAtNests(Protocol):
    """The plant's part accounting, as the gauge needs it."""

    def part_at(self, nest: int) -> tuple[Part, int] | None:
        """The live part resting at nest `nest` and its MuJoCo body id, if any."""

    def reject(self, t: float, part: Part, reason: str, detail: str) -> None:
        """Scrap `part` with `reason` (it rides on to the unloader)."""


@dataclass
class SeamResult:
    """One part's seam at one station."""
    part: int
    rms_mm: float
    max_mm: float
    samples: int
    rejected: bool


@dataclass
class _Trace:
    part: Part
    body: int
    points: list[np.ndarray] = field(default_factory=list)


class SeamGaugeIO(DeviceIO):
    """The gauge of station `name`: its robot's tcp site, its nest, seam and tolerance (mm)."""

    def __init__(self, name: str, m: mujoco.MjModel, d: mujoco.MjData, *, tcp_site: int,
                 nest: int, seam: SeamPath, tolerance_mm: float, parts: PartsAtNests,
                 log: Any) -> None:
        self.name = name
        self.m, self.d = m, d
        self.tcp_site, self.nest, self.seam = tcp_site, nest, seam
        self.tolerance_mm = tolerance_mm
        self.parts = parts
        self.log = log
        self.results: list[SeamResult] = []
        self._trace: _Trace | None = None
        self._sig_on, self._sig_rejected = f"{name}.process_on", f"{name}.part_rejected"
        self._sig_rms, self._sig_max = f"{name}.seam_rms_mm", f"{name}.seam_max_mm"

    def signals(self) -> tuple[SignalDecl, ...]:
        return station_signals(self.name)

    def read(self, t: float, image: SignalImage) -> None:
        here = self.parts.part_at(self.nest)
        image[self._sig_rejected] = here is not None and here[0].state == SCRAPPED
        on = image[self._sig_on] is True
        if on and self._trace is None and here is not None:
            self._trace = _Trace(here[0], here[1])
        if on and self._trace is not None:
            d, b = self.d, self._trace.body
            R = d.xmat[b].reshape(3, 3)
            self._trace.points.append(R.T @ (d.site_xpos[self.tcp_site] - d.xpos[b]))
        elif not on and self._trace is not None:
            self._finish(t, image)

    def _finish(self, t: float, image: SignalImage) -> None:
        trace, self._trace = self._trace, None
        if not trace.points:
            return
        dev_mm = self.seam.deviation(np.array(trace.points)) * 1000.0
        rms, worst = float(np.sqrt(np.mean(dev_mm ** 2))), float(np.max(dev_mm))
        rejected = worst > self.tolerance_mm
        self.results.append(SeamResult(trace.part.id, rms, worst, len(trace.points), rejected))
        image[self._sig_rms] = rms
        image[self._sig_max] = worst
        if rejected and trace.part.state != SCRAPPED:
            self.parts.reject(t, trace.part, SEAM_DEVIATION,
                              f"{self.name}: seam deviation max {worst:.2f} mm > "
                              f"{self.tolerance_mm:g} mm (RMS {rms:.2f} mm)")

    def report(self, sim_time_s: float) -> dict[str, Any]:
        """Parts measured and rejected."""
        return {"parts_measured": len(self.results),
                "parts_rejected": sum(r.rejected for r in self.results)}
