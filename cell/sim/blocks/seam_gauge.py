"""A station's seam gauge: the tcp's deviation from the seam, measured in MuJoCo.

While the station's `process_on` is set, every scan takes the robot's `tcp` site position and
the pose of the part body at the station's nest from MjData and expresses the tcp in the part's
frame, part_p_tcp = R_part^T (world_p_tcp - world_p_part); when the process goes off, the
deviation of each sample from the seam (its distance to the nearest point of the path,
cell.trajectory.seam_path) gives the part's RMS (mm). The maximum is taken both ways (the
Hausdorff distance of bead and seam): the farthest sample from the seam, and the farthest seam
point (every `SEAM_STEP_M`) from the tcp's trace (a polyline through the samples), so a tcp that
stops short of the seam's end, or skips part of it, deviates by the stretch it left out. A
maximum beyond the station's tolerance rejects the part (scrapped, reason `seam_deviation`). Input `<st>.part_rejected`: the
part the station would work now carries a reject mark.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from collections.abc import Callable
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
SEAM_STEP_M = 0.001                 # seam points checked for coverage this far apart, m


def distance_to_polyline(points: np.ndarray, trace: np.ndarray) -> np.ndarray:
    """Distance (m) of each point (m, 3) to the polyline through `trace` (n, 3)."""
    if len(trace) == 1:
        return np.linalg.norm(points - trace[0], axis=1)
    a, b = trace[:-1], trace[1:]
    ab = b - a
    length2 = np.maximum(np.einsum("ij,ij->i", ab, ab), 1e-18)
    u = np.clip(np.einsum("mij,ij->mi", points[:, None, :] - a[None], ab) / length2, 0.0, 1.0)
    foot = a[None] + u[..., None] * ab[None]
    return np.min(np.linalg.norm(points[:, None, :] - foot, axis=2), axis=1)


class PartRejection(Protocol):
    """The plant's part accounting, as the gauge needs it."""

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
    """The gauge of station `name`: its robot's tcp site, where it finds the part it works
    (`locate`: the live part and its MuJoCo body, e.g. the one resting at the station's nest),
    the seam and the tolerance (mm)."""

    def __init__(self, name: str, m: mujoco.MjModel, d: mujoco.MjData, *, tcp_site: int,
                 locate: Callable[[], tuple[Part, int] | None], seam: SeamPath,
                 tolerance_mm: float, parts: PartRejection) -> None:
        self.name = name
        self.m, self.d = m, d
        self.tcp_site, self.locate, self.seam = tcp_site, locate, seam
        self.tolerance_mm = tolerance_mm
        self.parts = parts
        self.results: list[SeamResult] = []
        self._trace: _Trace | None = None
        self._sig_on, self._sig_rejected = f"{name}.process_on", f"{name}.part_rejected"
        self._sig_rms, self._sig_max = f"{name}.seam_rms_mm", f"{name}.seam_max_mm"

    def signals(self) -> tuple[SignalDecl, ...]:
        return station_signals(self.name)

    def read(self, t: float, image: SignalImage) -> None:
        here = self.locate()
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
        points = np.array(trace.points)
        dev_mm = self.seam.deviation(points) * 1000.0
        uncovered_mm = distance_to_polyline(self.seam.samples(SEAM_STEP_M), points) * 1000.0
        rms = float(np.sqrt(np.mean(dev_mm ** 2)))
        worst = max(float(np.max(dev_mm)), float(np.max(uncovered_mm)))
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
