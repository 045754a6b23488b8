"""The continuous transfer's plant side: a belt that never stops, its encoder and its sync sensor.

The belt is a static geom whose surface velocity (MuJoCo's `surfacevel`, as the infeed conveyor
of cell.sim.blocks.conveyor) is set once and never cleared. MuJoCo drives contacts with a geom's
surface velocity only if the model was compiled with it nonzero (measured: a belt compiled at
0 and set afterwards leaves the parts standing), so the model must give the belt its speed. The encoder is the belt's own travel,
the surface velocity MuJoCo applies integrated over the simulation clock, counted in increments of
`encoder_resolution_m` (a pulse is counted when a whole increment has passed, as a quadrature
counter does). The sync sensor is a photo-eye across the belt at `sync_m` along the transfer: a
ray (`mj_ray`, as the pallet's slot eyes) that a part breaks; on the scan it sees the beam broken
it latches the encoder count, as a tracking controller's latch input does.

Inputs (cell.tracking_io.tracking_belt_signals): `<tf>.encoder`, `<tf>.sync_eye`,
`<tf>.sync_count`, `<tf>.sync_latches`. No outputs: the belt runs from reset.
"""

from __future__ import annotations

import math
from typing import Any

import mujoco
import numpy as np
from numpy.typing import ArrayLike

from cell.errors import ModelError
from cell.io_decl import SignalDecl
from cell.signals import SignalImage
from cell.sim.blocks.base import DeviceIO
from cell.tracking_io import tracking_belt_signals

# Photo-eye beam height above the belt surface, m (chosen: under the lowest part, 20 mm).
EYE_HEIGHT_M = 0.010
# The beam starts this far beside the belt edge and ends as far past the other, m.
EYE_REACH_M = 0.05
# A count boundary within this of the travel (in increments) is counted: floor() of a travel
# that equals k increments in exact arithmetic must give k, not k - 1, after rounding.
COUNT_ROUNDING = 1e-6


class TrackingBeltIO(DeviceIO):
    """Transfer `name`: belt geoms `belt_geoms` running at `speed_mps` along `world_x_dir`
    (unit, the transfer's +x); the sync eye at `eye_origin` (world, on the belt centre line at
    the sensor, on the belt surface) with `half_width_m` of belt either side."""

    def __init__(self, name: str, m: mujoco.MjModel, d: mujoco.MjData, *,
                 belt_geoms: tuple[int, ...], speed_mps: float, encoder_resolution_m: float,
                 world_x_dir: ArrayLike, eye_origin: ArrayLike, half_width_m: float) -> None:
        self.name = name
        self.m, self.d = m, d
        self.belt_geoms = tuple(int(g) for g in belt_geoms)
        self.speed_mps = float(speed_mps)
        self.resolution_m = float(encoder_resolution_m)
        x_dir = np.asarray(world_x_dir, dtype=float)
        self.x_dir = x_dir / np.linalg.norm(x_dir)
        across = np.array([-self.x_dir[1], self.x_dir[0], 0.0])   # the transfer's +y
        self._beam_dir = across
        self._beam_start = (np.asarray(eye_origin, dtype=float)
                            - (half_width_m + EYE_REACH_M) * across
                            + np.array([0.0, 0.0, EYE_HEIGHT_M]))
        self._beam_len = 2.0 * (half_width_m + EYE_REACH_M)
        self._sigs = (f"{name}.encoder", f"{name}.sync_eye", f"{name}.sync_count",
                      f"{name}.sync_latches")
        self.travel_m = 0.0
        self.count = 0
        self.latches: list[int] = []     # encoder count at each latch, in order
        self.latch_times_s: list[float] = []
        self._t: float | None = None
        self._blocked = False
        for g in self.belt_geoms:
            if not np.any(m.geom_surfacevel[g, :3]):
                raise ModelError(f"{name}: belt geom {m.geom(g).name!r} was compiled without a "
                                 "surface velocity; MuJoCo then drives no part on it")
        self.run()

    def signals(self) -> tuple[SignalDecl, ...]:
        return tracking_belt_signals(self.name)

    def run(self) -> None:
        """Set the belts' surface velocity (the drive is on from reset, and stays on)."""
        for g in self.belt_geoms:
            self.m.geom_surfacevel[g, :3] = (self.speed_mps, 0.0, 0.0)

    def belt_speed_mps(self) -> float:
        """The surface velocity MuJoCo applies to the belt now, m/s."""
        return float(self.m.geom_surfacevel[self.belt_geoms[0], 0])

    def advance_encoder(self, t: float) -> int:
        """Integrate the belt's travel up to `t` (s); the encoder count there."""
        if self._t is not None:
            self.travel_m += self.belt_speed_mps() * (t - self._t)
        self._t = t
        self.count = math.floor(self.travel_m / self.resolution_m + COUNT_ROUNDING)
        return self.count

    def beam_broken(self) -> bool:
        """Whether a moving body breaks the sync eye's beam (static geoms are not seen)."""
        hit = mujoco.mj_ray(self.m, self.d, self._beam_start, self._beam_dir, None, 0, -1, None)
        return 0.0 <= hit <= self._beam_len

    def read(self, t: float, image: SignalImage) -> None:
        count = self.advance_encoder(t)
        blocked = self.beam_broken()
        if blocked and not self._blocked:
            self.latches.append(count)
            self.latch_times_s.append(t)
        self._blocked = blocked
        image.assign(self._sigs, [count, blocked, self.latches[-1] if self.latches else 0,
                                  len(self.latches)])

    def report(self, sim_time_s: float) -> dict[str, Any]:
        """Belt travel (m), encoder count and parts latched by the sync sensor."""
        return {"travel_m": self.travel_m, "encoder_count": self.count,
                "parts_latched": len(self.latches)}

    def still(self) -> bool:
        return False   # the belt never stops
