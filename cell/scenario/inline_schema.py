"""Scenario tables of the in-line cell (layout = "in_line"): the transfer, the stations, the seams.

The transfer runs along its own x axis from `start_xy` (turned `yaw_deg` about the vertical);
its nests (part positions) lie at whole pitches from the start: nest k at k * pitch_m, nest 0 the
load position, the last the unload position. A station stands at one nest (`x_m`, along the
transfer) with its robot beside the line and traces its seam on every part there. A seam is a
process path in the part's own frame (origin at the part's centre, x along the transfer): a start
point then straight lines and circular arcs (through a `via` point to `to`), metres.
"""

from __future__ import annotations

from dataclasses import dataclass

from cell.scenario.schema_fields import spec

TRANSFER_KINDS = ("intermittent", "continuous", "non_synchronous")
SEGMENT_KINDS = ("line", "arc")
BASELINES = ("stationary", "moving")


@dataclass(frozen=True)
class TransferSpec:
    """`[transfer]`: the line's transfer system (intermittent: a walking beam indexing by one
    pitch; `speed_mps` and `accel_mps2` are the limits of its advance, `lift_m` its lift)."""
    name: str = spec("tf1")
    kind: str = spec("intermittent", choices=TRANSFER_KINDS,
                     doc="intermittent (synchronous, indexing), continuous, non_synchronous")
    start_xy: tuple[float, ...] = spec((0.0, 0.0), length=2, doc="nest 0 (load) on the floor, m")
    yaw_deg: float = spec(0.0, lo=-360.0, hi=360.0, doc="direction of transfer")
    length_m: float = spec(2.4, lo=0.2, hi=30.0, doc="load nest to unload nest, a whole number "
                           "of pitches")
    height_m: float = spec(0.50, lo=0.2, hi=1.5, doc="top of the rests the parts sit on, m")
    pitch_m: float = spec(0.6, lo=0.1, hi=5.0, doc="distance between nests, m")
    speed_mps: float = spec(0.5, lo=0.01, hi=3.0, doc="highest transfer speed, m/s")
    accel_mps2: float = spec(1.0, lo=0.05, hi=5.0, doc="highest transfer acceleration, m/s^2 "
                             "(the part rides on friction: below mu g)")
    lift_m: float = spec(0.02, lo=0.005, hi=0.1, doc="walking beam lift above the rests, m")
    lift_speed_mps: float = spec(0.1, lo=0.01, hi=1.0, doc="highest lift speed, m/s")
    # continuous transfer (tracking): the belt runs at speed_mps and never stops
    encoder_resolution_m: float = spec(1.0e-4, lo=1.0e-6, hi=0.01, doc="continuous: belt "
                                       "travel per encoder count, m")
    sync_sensor_m: float = spec(0.3, lo=0.0, hi=30.0, doc="continuous: the sync sensor (a "
                                "photo-eye across the belt) along the transfer, m")
    sync_tolerance_mm: float = spec(1.0, lo=0.01, hi=50.0, doc="continuous: the robot is in "
                                    "sync when its tcp is this close to its point on the part, mm")
    baseline: str = spec("stationary", choices=BASELINES, doc="continuous: stationary (the arm "
                         "tracks the part) or moving (the robot rides a rail beside the belt)")
    rail_length_m: float = spec(1.5, lo=0.3, hi=10.0, doc="moving baseline: each robot's rail "
                                "travel, m")
    rail_speed_mps: float = spec(1.0, lo=0.05, hi=3.0, doc="moving baseline: the carriage's "
                                 "highest speed, m/s")
    # non_synchronous (power and free): carriers on an accumulating belt loop; `speed_mps` is the
    # belt speed, `pitch_m` the carrier length (carriers queue at this pitch).
    carriers: int = spec(8, lo=2, hi=200, doc="non_synchronous: carriers in the closed loop")
    buffer_capacity: int = spec(2, lo=0, hi=50, doc="non_synchronous: carriers the buffer "
                                "before each station holds")
    lift_time_s: float = spec(0.4, lo=0.05, hi=10.0, doc="non_synchronous: lift-and-locate "
                              "stroke time (up or down), s")
    load_x_m: float = spec(0.6, lo=0.0, hi=30.0, doc="non_synchronous: the load / unload "
                           "station along the transfer, m")
    load_time_s: float = spec(1.0, lo=0.0, hi=600.0, doc="non_synchronous: unload the finished "
                              "part and load the next, s")


@dataclass(frozen=True)
class SegmentSpec:
    """One piece of a seam: a straight line to `to`, or an arc through `via` to `to` (part frame, m)."""
    kind: str = spec("line", choices=SEGMENT_KINDS)
    to: tuple[float, ...] = spec((0.0, 0.0, 0.0), length=3)
    via: tuple[float, ...] = spec((), doc="arc: a point on the arc between its ends")


@dataclass(frozen=True)
class SeamSpec:
    """`[[seams]]`: a process path on the part, in the part's frame (m)."""
    name: str = spec("seam")
    start: tuple[float, ...] = spec((0.0, 0.0, 0.0), length=3)
    segments: tuple[SegmentSpec, ...] = spec((), doc="lines and arcs from `start`, in order")


@dataclass(frozen=True)
class StationSpec:
    """`[[stations]]`: a robot station at one nest of the transfer tracing a seam on each part."""
    name: str = spec("st1")
    robot: str = spec("r1", doc="the robot of this station, by name")
    x_m: float = spec(0.6, lo=0.0, hi=30.0, doc="position along the transfer (a nest), m")
    seam: str = spec("seam", doc="the seam traced on each part, by name")
    process_speed_mps: float = spec(0.1, lo=0.005, hi=1.0, doc="TCP speed along the seam")
    tolerance_mm: float = spec(1.0, lo=0.01, hi=50.0, doc="largest deviation of the TCP from "
                               "the seam before the part is rejected, mm")
    approach_m: float = spec(0.05, lo=0.005, hi=0.3, doc="approach and depart distance along "
                             "the tool axis above the seam's ends, m")
    # continuous transfer: the tracking window, belt coordinates of the part relative to x_m
    window_start_m: float = spec(-0.2, lo=-5.0, hi=5.0, doc="continuous: the robot starts a "
                                 "part there (start distance), m")
    window_max_start_m: float = spec(-0.1, lo=-5.0, hi=5.0, doc="continuous: a part past it "
                                     "is not started (maximum start distance), m")
    window_end_m: float = spec(0.3, lo=-5.0, hi=5.0, doc="continuous: the robot must have "
                               "left the part before it (end-of-work-area limit), m")
    programs: dict[str, str] = spec(factory=dict, doc="non_synchronous: the seam each part type's tag "
                                    "selects here ('' lets that type pass); types not listed "
                                    "get `seam`")
