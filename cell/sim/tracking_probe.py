"""Tracking measured in MuJoCo: the `tcp` site against the tracked part body's TRUE pose.

Per scan and station, while its robot is on a part (servo phases sync and work), the TCP in the
part's true frame, part_p_tcp = world_R_part^T (world_p_tcp - world_p_part), is compared with the
point the station's plan holds for it (the approach point while syncing, the work path after):
  - time to get in sync: from the sync start to the first scan the error is within
    `sync_tolerance_m`;
  - tracking error while in sync: RMS and maximum of the error over the work (approach, seam,
    depart: the robot riding with the part) of a part that got in sync.
The servo is read through its attributes only (`phase`, `part`, `t_engage_s`,
`reference_point(t)`); the part body comes from the line's ledger (`part_body`: -1 for a part
no longer on the line, which is not measured).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import mujoco
import numpy as np


class TrackingProbe:
    """One station's measurement (module docstring)."""

    def __init__(self, m: mujoco.MjModel, d: mujoco.MjData, tcp_site: int, servo: Any,
                 part_body: Callable[[int], int], sync_tolerance_m: float) -> None:
        self.m, self.d, self.tcp_site, self.servo = m, d, int(tcp_site), servo
        self.part_body = part_body
        self.tol_m = float(sync_tolerance_m)
        self.sync_s: list[float] = []          # per part reaching sync
        self.never_synced = 0                  # parts left (or lost) before reaching sync
        self.part_rms_m: list[float] = []
        self.part_max_m: list[float] = []
        self._part = -1
        self._synced = False
        self._sq = 0.0
        self._n = 0
        self._max = 0.0
        self.samples = 0

    def error_m(self, t: float) -> float:
        """Distance (m) of the TCP from the plan's point, in the tracked part's true frame."""
        body = self.part_body(self.servo.part)
        R = self.d.xmat[body].reshape(3, 3)
        part_p_tcp = R.T @ (self.d.site_xpos[self.tcp_site] - self.d.xpos[body])
        return float(np.linalg.norm(part_p_tcp - self.servo.reference_point(t)))

    def _close(self) -> None:
        if self._part < 0:
            return
        if self._synced and self._n:
            self.part_rms_m.append(math.sqrt(self._sq / self._n))
            self.part_max_m.append(self._max)
        elif not self._synced:
            self.never_synced += 1
        self._part, self._synced, self._sq, self._n, self._max = -1, False, 0.0, 0, 0.0

    def sample(self, t: float) -> None:
        """One scan's sample."""
        servo = self.servo
        on_part = servo.phase in ("sync", "work") and servo.part >= 0
        if not on_part or servo.part != self._part:
            self._close()
        if not on_part:
            return
        if self.part_body(servo.part) < 0:   # the part left the line (fell off)
            self._close()
            return
        self._part = servo.part
        err = self.error_m(t)
        if not self._synced:
            if err > self.tol_m:
                return
            self._synced = True
            self.sync_s.append(t - servo.t_engage_s)
        if servo.phase != "work":
            return
        self._sq += err * err
        self._n += 1
        self._max = max(self._max, err)
        self.samples += 1

    def read(self, t: float, image: Any) -> None:
        """As an I/O block of the loop: one sample per scan, after the inputs are read."""
        self.sample(t)

    def write(self, t: float, image: Any) -> None:
        """Nothing to write: the probe only measures."""

    def report(self, sim_time_s: float | None = None) -> dict[str, Any]:
        """Sync times (s) and tracking error while in sync (mm) over the parts so far."""
        self._close_if_idle()
        sq = sum(r * r for r in self.part_rms_m)
        return {"parts_synced": len(self.sync_s), "parts_never_synced": self.never_synced,
                "sync_mean_s": float(np.mean(self.sync_s)) if self.sync_s else 0.0,
                "sync_max_s": max(self.sync_s, default=0.0),
                "tracking_rms_mm": 1e3 * math.sqrt(sq / len(self.part_rms_m))
                if self.part_rms_m else 0.0,
                "tracking_max_mm": 1e3 * max(self.part_max_m, default=0.0)}

    def _close_if_idle(self) -> None:
        if self.servo.phase not in ("sync", "work"):
            self._close()
