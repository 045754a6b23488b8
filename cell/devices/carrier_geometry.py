"""Where everything of a power-and-free carrier loop sits, in the loop's own frame (pure numbers).

Frame: origin on the forward lane's centreline at its upstream end, x along the forward travel,
z up from the floor. The forward lane runs at `height_m` from x = 0 to `length_m`; the return
lane runs back under it, `RETURN_DROP_M` lower; a transfer unit (an elevator with its own
twin-strand belt) at each end moves a carrier between the levels (over-under loop).

Every stop is a stop gate whose blade rises under the carrier and catches the stop lug under the
carrier's leading end (a blade that acts below the carrier plate can rise while a carrier rides
over it, so carriers queued nose to tail are separated one at a time). Stops, upstream to
downstream: `load` (the load / unload station, where the tag is written), the stations, `end`
(before the down elevator), `return` (on the return lane, before the up elevator). A station's
carrier is located with its centre at the station's `x_m`.
"""

from __future__ import annotations

from dataclasses import dataclass

# Carrier (pallet): a 0.20 m wide steel plate with a stop lug under its leading end and a
# locating hole in its centre, chosen after the twin-strand pallet conveyors for small assemblies
# (pallet widths 0.16-0.24 m; a locating bushing at the centre).
CARRIER_WIDTH_M = 0.20
PLATE_THICKNESS_M = 0.02
LUG_LENGTH_M = 0.02          # along the travel
LUG_HALF_WIDTH_M = 0.02
LUG_DEPTH_M = 0.02           # below the plate
HOLE_HALF_X_M = 0.0085       # locating hole 17 x 17 mm: the 16 mm pin locates it to +-0.5 mm
HOLE_HALF_Y_M = 0.0085
CARRIER_MASS_KG = 3.0        # plate and fixture with its part, chosen
# Twin strands: 30 mm wide belts under the carrier's two sides, centres 0.07 m off the centreline.
STRAND_Y_M = 0.07
STRAND_HALF_WIDTH_M = 0.015
STRAND_HALF_THICK_M = 0.01
GUIDE_GAP_M = 0.004          # side play between the carrier and the side guides
# Return lane under the forward lane (over-under loop), m.
RETURN_DROP_M = 0.30
# Stop gate: blade 10 mm thick, 60 mm wide; up its top is 4 mm under the plate (it catches the
# lug, 16 mm of overlap), down 10 mm under the lug (pneumatic stop gates: 15-25 mm stroke).
GATE_THICK_M = 0.010
GATE_HALF_WIDTH_M = 0.03
GATE_UP_TOP_BELOW_M = 0.004
GATE_DOWN_TOP_BELOW_M = 0.030
# Lift-and-locate unit: a platform between the strands with a locating pin; it lifts the carrier
# `LIFT_CLEAR_M` off the strands (the carrier is then free of the belt and located by the pin).
LIFT_CLEAR_M = 0.008
LIFT_DOWN_TOP_BELOW_M = 0.030
LIFT_HALF_WIDTH_M = 0.045
PIN_RADIUS_M = 0.008         # 16 mm pin with a round nose: entering the hole it centres the
                             # carrier (up to its radius off), then holds it to +-0.5 mm
PIN_LENGTH_M = 0.025
# Sensors: proximity beams looking up from under the lane; the lug reads nearer than the plate.
SENSOR_BELOW_M = 0.06
SENSOR_CUTOFF_M = 0.10
# Transfer unit: the platform is a carrier length plus this, with an end wall.
UNIT_EXTRA_M = 0.03
UNIT_GAP_M = 0.005           # between a lane's end and the unit's platform
READ_RANGE_M = 0.05          # tag reader to tag (RFID read range of a carrier tag, chosen)


@dataclass(frozen=True)
class Stop:
    """One stop gate: its name, its lane (`forward` or `return`), where its blade's catching face
    is (x, m) and where its arrival sensor looks at the lug (x, m)."""

    name: str
    lane: str
    face_x_m: float
    sensor_x_m: float


@dataclass(frozen=True)
class LoopGeometry:
    """The loop's dimensions and every stop's position (m), from the scenario's numbers."""

    length_m: float
    height_m: float
    pitch_m: float                     # carrier length along the travel = queue pitch
    speed_mps: float
    load_x_m: float                    # centre of the carrier at the load station
    station_names: tuple[str, ...]
    station_x_m: tuple[float, ...]     # centre of the located carrier at each station
    buffer_capacity: int
    carriers: int

    @property
    def return_height_m(self) -> float:
        """Belt top of the return lane (m)."""
        return self.height_m - RETURN_DROP_M

    def level(self, lane: str) -> float:
        """Belt top of `lane` (m)."""
        return self.height_m if lane == "forward" else self.return_height_m

    def forward_face(self, centre_x_m: float) -> float:
        """The catching face of the gate that holds a forward-lane carrier centred at x."""
        return centre_x_m + self.pitch_m / 2

    def stops(self) -> tuple[Stop, ...]:
        """Every stop, upstream to downstream around the loop."""
        lug = LUG_LENGTH_M
        out = [Stop("load", "forward", self.forward_face(self.load_x_m),
                    self.forward_face(self.load_x_m) - lug / 2)]
        for name, x in zip(self.station_names, self.station_x_m):
            out.append(Stop(name, "forward", self.forward_face(x), self.forward_face(x) - lug / 2))
        end_face = self.length_m - GATE_THICK_M - 0.005
        out.append(Stop("end", "forward", end_face, end_face - lug / 2))
        # On the return lane the lug trails: the blade's +x face catches it, and the carrier
        # waits with its leading end just short of the up elevator.
        ret_face = self.pitch_m - LUG_LENGTH_M + UNIT_GAP_M
        out.append(Stop("return", "return", ret_face, ret_face + lug / 2))
        return tuple(out)

    def stop(self, name: str) -> Stop:
        """The stop called `name`."""
        return next(s for s in self.stops() if s.name == name)

    def held_centre_x(self, stop: Stop) -> float:
        """Centre x of the carrier a stop holds (m)."""
        if stop.lane == "forward":
            return stop.face_x_m - self.pitch_m / 2
        return stop.face_x_m + LUG_LENGTH_M - self.pitch_m / 2

    def full_sensor_x(self, station: str) -> float:
        """Where a station's buffer-full sensor looks (x, m): at the lug of the carrier queued
        `buffer_capacity` places behind the one at the station."""
        return self.stop(station).sensor_x_m - self.buffer_capacity * self.pitch_m

    @property
    def unit_length_m(self) -> float:
        """Platform length of a transfer unit (m)."""
        return self.pitch_m + UNIT_EXTRA_M

    @property
    def end_unit_x_m(self) -> tuple[float, float]:
        """x range of the down elevator's platform (m)."""
        x0 = self.length_m + UNIT_GAP_M
        return (x0, x0 + self.unit_length_m)

    @property
    def start_unit_x_m(self) -> tuple[float, float]:
        """x range of the up elevator's platform (m)."""
        x1 = -UNIT_GAP_M
        return (x1 - self.unit_length_m, x1)

    def initial_carrier_x(self) -> tuple[tuple[str, float], ...]:
        """Where the carriers start: queued behind the load stop at the pitch, the rest queued
        on the return lane behind its stop; (lane, centre x) per carrier."""
        out: list[tuple[str, float]] = []
        x = self.load_x_m
        while len(out) < self.carriers and x - self.pitch_m / 2 >= 0.0:
            out.append(("forward", x))
            x -= self.pitch_m
        x = self.held_centre_x(self.stop("return"))
        while len(out) < self.carriers and x + self.pitch_m / 2 <= self.length_m:
            out.append(("return", x))
            x += self.pitch_m
        return tuple(out)

    def problems(self) -> list[str]:
        """What makes the layout impossible (an empty list means it can be built)."""
        out: list[str] = []
        xs = (self.load_x_m, *self.station_x_m)
        need = (self.buffer_capacity + 1) * self.pitch_m + LUG_LENGTH_M
        for (a, na), (b, nb) in zip(zip(xs, ("load", *self.station_names)),
                                    zip(xs[1:], self.station_names)):
            if b - a < need:
                out.append(f"station {nb!r} at x {b:g} m is {b - a:.3f} m after {na!r}; a buffer "
                           f"of {self.buffer_capacity} carriers of {self.pitch_m:g} m needs "
                           f"{need:.3f} m")
        last = self.station_x_m[-1] if self.station_x_m else self.load_x_m
        if self.stop("end").face_x_m - last < 1.5 * self.pitch_m:
            out.append(f"the last station at x {last:g} m leaves no room before the line's end "
                       f"at {self.length_m:g} m (at least {1.5 * self.pitch_m:.3f} m)")
        if self.load_x_m < 1.5 * self.pitch_m:
            out.append(f"the load station at x {self.load_x_m:g} m needs at least "
                       f"{1.5 * self.pitch_m:.3f} m before it for the carrier coming up")
        if len(self.initial_carrier_x()) < self.carriers:
            out.append(f"{self.carriers} carriers do not fit on the loop at the start "
                       f"(at most {len(self.initial_carrier_x())})")
        return out
