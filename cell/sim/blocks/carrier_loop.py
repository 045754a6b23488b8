"""The carrier loop's plant side: beams, limit switches, tag readers and writer, gate / lift /
elevator servos, elevator belts, and the buffers' occupancy measured on the carriers' poses.

Inputs (`cell.io_decl_carriers`): the arrival beams see a carrier's stop lug nearer than its plate
(`LUG_SEEN_M`); limit switches from the servos' joint positions; a tag reader reads the carrier
whose tag site is within `READ_RANGE_M` of its antenna (`tag`, `carrier`); `buffer_count` is the
number of carriers whose centre lies in the forward lane between the upstream stop and the
station's located place, less the first of them (the station's own carrier, located or on its
way); from MuJoCo's body poses: a measurement, not a sensor a PLC has.
Outputs: gate, lift and elevator commands move each servo's setpoint at its rate (a gate over
`GATE_TIME_S`, a lift over the scenario's lift time, an elevator at `UNIT_SPEED_MPS`); an
elevator's `belt` sets its strands' surface velocity; a rising `load.tag_write` writes the tag.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np

from cell.devices import carrier_geometry as G
from cell.devices.carrier_geometry import LoopGeometry
from cell.devices.carrier_loop import GATE_STROKE_M, LIFT_STROKE_M
from cell.io_decl import SignalDecl
from cell.io_decl_carriers import UNITS, carrier_loop_signals
from cell.signals import SignalImage
from cell.sim.blocks.base import DeviceIO, SensorFrame

# Pneumatic stop gate: full stroke in 80 ms (stop gates of pallet conveyors: 50-100 ms).
GATE_TIME_S = 0.08
# Transfer elevator travel speed, m/s (lift-transfer units 0.2-0.5 m/s, chosen).
UNIT_SPEED_MPS = 0.3
# Beam thresholds (m): the lug reads 0.040 (0.048 lifted), the plate 0.060 (0.068 lifted).
LUG_SEEN_M = 0.054
PLATE_SEEN_M = 0.065
UNIT_SEEN_M = 0.05            # elevator beams: plate 0.03, lug 0.01
SWITCH_TOL_M = 0.002          # limit switches: within 2 mm of the end of the stroke
LIFT_UP_TOL_M = 0.003         # the lift's up switch (the loaded servo sags ~1 mm)
LEAVING_M = 0.005             # a carrier this far past its station's place has left the zone


@dataclass(frozen=True)
class PartLook:
    """How a part type looks on its carrier: box size (m) and colour."""

    size_m: tuple[float, float, float]
    rgba: tuple[float, float, float, float]


class _Ramp:
    """A servo setpoint moving toward its target at `rate` (units per second)."""

    __slots__ = ("ctrl", "rate", "value", "target")

    def __init__(self, ctrl: int, rate: float, value: float) -> None:
        self.ctrl, self.rate, self.value, self.target = ctrl, rate, value, value

    def step(self, dt: float) -> float:
        d = self.target - self.value
        lim = self.rate * dt
        self.value = self.target if abs(d) <= lim else self.value + (lim if d > 0 else -lim)
        return self.value


class CarrierLoopIO(DeviceIO):
    """The loop `name` (attached with prefix `prefix`), its geometry and the part types' looks."""

    def __init__(self, name: str, m: mujoco.MjModel, d: mujoco.MjData, frame: SensorFrame, *,
                 geo: LoopGeometry, prefix: str, lift_time_s: float,
                 looks: dict[str, PartLook]) -> None:
        self.name, self.m, self.d, self.frame, self.geo = name, m, d, frame, geo
        self.looks = looks
        self.stations = geo.station_names
        p = prefix
        sadr = lambda s: int(m.sensor(p + s).adr[0])  # noqa: E731
        self._stops = [s.name for s in geo.stops()]
        self._arrival = [(f"{name}.{s}.arrival", sadr(f"arrival_{s}")) for s in self._stops]
        self._gate_pos = [(f"{name}.{s}", sadr(f"gate_{s}_pos")) for s in self._stops]
        self._lift_pos = [(f"{name}.{s}", sadr(f"lift_{s}_pos")) for s in self.stations]
        self._full = [(f"{name}.{s}.buffer_full", sadr(f"full_{s}")) for s in self.stations]
        self._unit_pos = [(f"{name}.unit_{u}", sadr(f"unit_{u}_pos"), sadr(f"unit_{u}_home"),
                           sadr(f"unit_{u}_edge")) for u in UNITS]
        self._entry, self._landing = sadr("entry"), sadr("landing")
        act = lambda s: int(m.actuator(p + s).id)  # noqa: E731
        self._gates = {s: _Ramp(act(f"gate_{s}"), GATE_STROKE_M / GATE_TIME_S, 0.0)
                       for s in self._stops}
        self._lifts = {s: _Ramp(act(f"lift_{s}"), LIFT_STROKE_M / lift_time_s, 0.0)
                       for s in self.stations}
        self._units = {u: _Ramp(act(f"unit_{u}"), UNIT_SPEED_MPS, 0.0) for u in UNITS}
        self._unit_geoms = {u: (int(m.geom(f"{p}unit_{u}_l").id), int(m.geom(f"{p}unit_{u}_r").id))
                            for u in UNITS}
        self._readers = [(f"{name}.{s}", int(m.site(f"{p}reader_{s}").id))
                         for s in (*self.stations, "load")]
        self.n_carriers = geo.carriers
        self._tag_sites = np.array([m.site(f"{p}tag{k}").id for k in range(geo.carriers)])
        self._bodies = np.array([m.body(f"{p}carrier{k}").id for k in range(geo.carriers)])
        self._dofs = [int(m.jnt_dofadr[m.body_jntadr[b]]) for b in self._bodies]
        self._part_geoms = [int(m.geom(f"{p}part{k}").id) for k in range(geo.carriers)]
        self._root = int(m.body(f"{p}carrier_loop").id)
        # What each carrier's tag holds: part type ('' empty) and part serial (-1 none).
        self.tag_type: list[str] = [""] * geo.carriers
        self.tag_serial: list[int] = [-1] * geo.carriers
        self._serials = 0
        self._write_was = False
        self._zones = self._buffer_zones()
        self._count = [0] * len(self.stations)
        self._count_t = 0.0
        self._count_area = [0.0] * len(self.stations)
        self._count_max = [0] * len(self.stations)
        self.occupancy: list[list[list[float]]] = [[[0.0, 0]] for _ in self.stations]
        self.tags_written = 0
        self._located = {st: False for st in self.stations}
        self._part_sites = [int(m.site(f"{p}part{k}").id) for k in range(geo.carriers)]
        # Every tag write: (time s, carrier, part type), for the plant's part accounting.
        self.writes: list[tuple[float, int, str]] = []
        self._t_last = 0.0

    def signals(self) -> tuple[SignalDecl, ...]:
        return carrier_loop_signals(self.name, self.stations)

    def _buffer_zones(self) -> list[tuple[float, float]]:
        """(lo, hi) of the carrier centres in each station's zone: from the stop before it to
        the station's located place; a released carrier leaves the zone once it has moved
        `LEAVING_M` on (loop frame x)."""
        faces = [s.face_x_m for s in self.geo.stops()]
        return [(faces[i], faces[i + 1] - self.geo.pitch_m / 2 + LEAVING_M)
                for i in range(len(self.stations))]

    # --- carriers in the loop frame ----------------------------------------------------------
    def carrier_xz(self) -> np.ndarray:
        """Carrier body origins in the loop's frame, (n, 3) m."""
        o = self.d.xpos[self._root]
        r = self.d.xmat[self._root].reshape(3, 3)
        return (self.d.xpos[self._bodies] - o) @ r

    def buffer_counts(self) -> list[int]:
        """Carriers in each station's buffer, from the carriers' poses: those in the station's
        zone but its first (the station's own carrier, there or on its way)."""
        xyz = self.carrier_xz()
        fwd = xyz[:, 2] > self.geo.height_m - 0.1
        return [max(0, int(np.count_nonzero(fwd & (xyz[:, 0] > lo) & (xyz[:, 0] < hi))) - 1)
                for lo, hi in self._zones]

    def _tag_in_range(self, site: int) -> int:
        """The carrier whose tag is within read range of antenna `site` (-1 none)."""
        dist = np.linalg.norm(self.d.site_xpos[self._tag_sites] - self.d.site_xpos[site], axis=1)
        k = int(np.argmin(dist))
        return k if dist[k] <= G.READ_RANGE_M else -1

    # --- hooks -------------------------------------------------------------------------------
    def read(self, t: float, image: SignalImage) -> None:
        v = self.frame.values
        for sig, adr in self._arrival:
            image[sig] = 0.0 <= v[adr] < LUG_SEEN_M
        for sig, adr in self._full:
            image[sig] = 0.0 <= v[adr] < LUG_SEEN_M
        for p, adr in self._gate_pos:
            q = v[adr]
            image[p + ".gate_closed"] = q > -SWITCH_TOL_M
            image[p + ".gate_lowered"] = q < -GATE_STROKE_M + SWITCH_TOL_M
        for (p, adr), st in zip(self._lift_pos, self.stations):
            q = v[adr]
            image[p + ".lift_up"] = up = q > LIFT_STROKE_M - LIFT_UP_TOL_M
            image[p + ".lift_down"] = q < SWITCH_TOL_M
            self._located[st] = up
        for p, adr, home, edge in self._unit_pos:
            q = v[adr]
            image[p + ".at_top"] = q > -SWITCH_TOL_M
            image[p + ".at_bottom"] = q < -G.RETURN_DROP_M + SWITCH_TOL_M
            image[p + ".home"] = 0.0 <= v[home] < UNIT_SEEN_M
            image[p + ".edge"] = 0.0 <= v[edge] < UNIT_SEEN_M
        image[f"{self.name}.entry_occupied"] = 0.0 <= v[self._entry] < PLATE_SEEN_M
        image[f"{self.name}.landing_occupied"] = 0.0 <= v[self._landing] < PLATE_SEEN_M
        for (p, site), st in zip(self._readers, (*self.stations, "")):
            k = self._tag_in_range(site)
            image[p + ".carrier"] = k
            image[p + ".tag"] = self.tag_type[k] if k >= 0 else ""
            if st:
                image[st + ".part_in_position"] = self._located[st] and k >= 0
        self._measure(t, image)

    def _measure(self, t: float, image: SignalImage) -> None:
        counts = self.buffer_counts()
        dt = t - self._count_t
        for i, n in enumerate(counts):
            self._count_area[i] += self._count[i] * dt
            if n != self._count[i]:
                self.occupancy[i].append([round(t, 6), n])
                self._count_max[i] = max(self._count_max[i], n)
            image[f"{self.name}.{self.stations[i]}.buffer_count"] = n
        self._count, self._count_t = counts, t

    def write(self, t: float, image: SignalImage, scan_s: float) -> None:
        n, ctrl, wake = self.name, self.d.ctrl, False
        for s, ramp in self._gates.items():
            target = -GATE_STROKE_M if image[f"{n}.{s}.gate_open"] else 0.0
            wake |= target != ramp.target and target < 0.0
            ramp.target = target
            ctrl[ramp.ctrl] = ramp.step(scan_s)
        for s, ramp in self._lifts.items():
            target = LIFT_STROKE_M if image[f"{n}.{s}.lift"] else 0.0
            wake |= target != ramp.target
            ramp.target = target
            ctrl[ramp.ctrl] = ramp.step(scan_s)
        for u, ramp in self._units.items():
            ramp.target = -G.RETURN_DROP_M if image[f"{n}.unit_{u}.lower"] else 0.0
            ctrl[ramp.ctrl] = ramp.step(scan_s)
            belt = float(image[f"{n}.unit_{u}.belt"]) * self.geo.speed_mps  # type: ignore[arg-type]
            for g in self._unit_geoms[u]:
                if self.m.geom_surfacevel[g, 0] != belt:
                    self.m.geom_surfacevel[g, 0] = belt
                    wake = True
        write = bool(image[f"{n}.load.tag_write"])
        if write and not self._write_was:
            self._write_tag(t, str(image[f"{n}.load.tag_value"]))
        self._write_was = write
        if wake:   # a sleeping carrier is not driven by a belt or moved by a gate: wake them
            qvel = self.d.qvel
            for dof in self._dofs:
                vel = qvel[dof:dof + 6]
                vel[vel == 0.0] = -0.0
        self._t_last = t

    def _write_tag(self, t: float, part_type: str) -> None:
        """Write the tag of the carrier at the load station and put its part on (the part's box
        and frame: the site `part<k>` at the box's centre)."""
        k = self._tag_in_range(self._readers[-1][1])
        if k < 0:
            return
        self.tag_type[k] = part_type
        self.tag_serial[k] = self._serials if part_type else -1
        self._serials += bool(part_type)
        self.tags_written += 1
        self.writes.append((t, k, part_type))
        g = self._part_geoms[k]
        look = self.looks.get(part_type)
        if look is None:
            self.m.geom_rgba[g, 3] = 0.0
            return
        half = np.asarray(look.size_m) / 2
        self.m.geom_size[g] = half
        self.m.geom_pos[g, 2] = G.PLATE_THICKNESS_M + half[2]
        self.m.site_pos[self._part_sites[k], 2] = G.PLATE_THICKNESS_M + half[2]
        self.m.geom_rgba[g] = look.rgba

    def part_geom(self, k: int) -> int:
        """Geom id of carrier k's part box (visual)."""
        return self._part_geoms[k]

    def part_site(self, k: int) -> int:
        """Site id of carrier k's part frame (the part box's centre)."""
        return self._part_sites[k]

    def carrier_at(self, station: str) -> int:
        """The carrier located (lifted) at `station`, by its pose (-1 none)."""
        i = self.stations.index(station)
        xyz = self.carrier_xz()
        near = (np.abs(xyz[:, 0] - self.geo.station_x_m[i]) < 0.01) & (
            xyz[:, 2] > self.geo.height_m + G.LIFT_CLEAR_M / 2)
        hits = np.flatnonzero(near)
        return int(hits[0]) if len(hits) else -1

    def still(self) -> bool:
        """Never: the belts never stop, so a carrier always rides them or is pressed by them."""
        return False

    def report(self, sim_time_s: float) -> dict[str, Any]:
        """Buffer occupancy per station: capacity, time-weighted mean, maximum, its changes."""
        end = max(sim_time_s, self._count_t)
        out: dict[str, Any] = {}
        for i, st in enumerate(self.stations):
            area = self._count_area[i] + self._count[i] * (end - self._count_t)
            out[st] = {"capacity": self.geo.buffer_capacity,
                       "mean": round(area / end, 4) if end > 0 else 0.0,
                       "max": self._count_max[i],
                       "occupancy": [list(x) for x in self.occupancy[i]]}
        return {"carriers": self.n_carriers, "tags_written": self.tags_written, "buffers": out}
