"""The floor track's plant side: carriage moving, in position, a zone per station.

Inputs (cell.io_decl.rail_signals): `<rail>.moving` (|`track_vel`| above MOVING_MPS),
`<rail>.in_position` (still and within IN_POSITION_M of the servo's setpoint, from `track_pos`),
`<rail>.zone.<station>` (the carriage inside the station's track segment: the track positions its
taught points use, widened by ZONE_MARGIN_M). The track has no outputs of its own: its servo is
the robot's first joint. The report section counts the carriage's travel.
"""

from __future__ import annotations

from typing import Any

import mujoco

from cell.build.cellmap import RailMap
from cell.io_decl import SignalDecl, rail_signals
from cell.signals import SignalImage
from cell.sim.blocks.base import DeviceIO, SensorFrame

MOVING_MPS = 0.001      # carriage speed counted as travel, m/s (chosen: far below any move's)
IN_POSITION_M = 0.001   # in position within this of the setpoint, m (the robot's 1 mm window)
ZONE_MARGIN_M = 0.05    # a station's zone reaches this far beyond its taught track positions, m


class RailIO(DeviceIO):
    """One floor track; `stations` maps a station to its (lo, hi) track positions, m."""

    def __init__(self, rmap: RailMap, m: mujoco.MjModel, d: mujoco.MjData, frame: SensorFrame,
                 stations: dict[str, tuple[float, float]]) -> None:
        self.name = rmap.name
        self._rmap, self._d, self._frame = rmap, d, frame
        self.stations = dict(stations)
        self._zones = [(f"{self.name}.zone.{st}", lo - ZONE_MARGIN_M, hi + ZONE_MARGIN_M)
                       for st, (lo, hi) in self.stations.items()]
        self._inputs = (f"{self.name}.moving",
                        f"{self.name}.in_position") + tuple(z for z, _, _ in self._zones)
        self.travel_s = 0.0
        self.distance_m = 0.0
        self.moves = 0
        self._t = None
        self._pos = 0.0
        self._moving = False

    def signals(self) -> tuple[SignalDecl, ...]:
        return rail_signals(self.name, tuple(self.stations))

    def read(self, t: float, image: SignalImage) -> None:
        values = self._frame.values
        pos, vel = values[self._rmap.pos_adr], values[self._rmap.vel_adr]
        moving = abs(vel) > MOVING_MPS
        if self._t is not None:
            if self._moving:
                self.travel_s += t - self._t
            self.distance_m += abs(pos - self._pos)
        if moving and not self._moving:
            self.moves += 1
        self._t, self._pos, self._moving = t, pos, moving
        setpoint = float(self._d.ctrl[self._rmap.act])
        in_position = not moving and abs(setpoint - pos) <= IN_POSITION_M
        image.assign(self._inputs, [moving, in_position,
                                    *(lo <= pos <= hi for _, lo, hi in self._zones)])

    def report(self, sim_time_s: float) -> dict[str, Any]:
        """Time the carriage travelled, its moves and distance, and the stations' segments."""
        return {"travel_s": self.travel_s, "moves": self.moves, "distance_m": self.distance_m,
                "stations_m": {st: [lo, hi] for st, (lo, hi) in self.stations.items()}}

    def still(self) -> bool:
        return not self._moving
