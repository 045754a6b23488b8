"""The `[safety]` table of a scenario: fence, light curtain, floor mat, operator, stops, SSM.

Disabled by default, so a scenario without the table builds the cell exactly as before. When
enabled, the layout (cell.build.safety_layout) puts a square perimeter fence around the cell with
an interlocked gate on `gate_side`, a loading opening in the side `curtain_side` guarded by a light
curtain in the fence plane, a pressure-sensitive floor mat (the warning zone in front of the
opening, or wherever `mat_xy` puts it) and an operator standing at `operator_xy`. Sides are named
by the world direction of their outward normal from the fence centre: "-x", "+x", "-y", "+y".
Offsets along a side are measured from the fence centre along world +x (sides -y and +y) or world
+y (sides -x and +x). With layout = "mobile" the fence is a rectangle around the whole track and
the mats are rows along its sides, sized from the track (cell.build.safety_track_layout): the
keys `fence_side_m`, `fence_centre_xy` and `mat_*` are errors there.

Sources of the defaults: ISO 13855:2010 (approach speeds, curtain resolution), IEC 61496-2 (type 4
curtain response times of 5-20 ms), EN ISO 13856-1 (mat size), IEC 60204-1 (stop categories),
ISO/TS 15066:2016 5.5.4 (speed and separation monitoring); see cell/safety_distance.py.
"""

from __future__ import annotations

from dataclasses import dataclass

from cell.scenario.schema_fields import spec

SIDES = ("-x", "+x", "-y", "+y")


@dataclass(frozen=True)
class SsmSpec:
    """Speed and separation monitoring (ISO/TS 15066 5.5.4) from the operator's sensed distance."""
    enabled: bool = spec(False, doc="scale the robot's speed with the sensed operator distance")
    nominal_tcp_speed_mps: float = spec(1.0, lo=0.05, hi=5.0,
                                        doc="TCP speed that an override of 1.0 stands for")
    warning_distance_m: float = spec(2.5, lo=0.1, hi=20.0,
                                     doc="closer than this: warning zone (reduced speed)")
    min_speed_mps: float = spec(0.05, lo=0.0, hi=1.0,
                                doc="allowed speed below this: protective stop")
    reaction_time_s: float = spec(0.1, lo=0.0, hi=2.0,
                                  doc="T_r: sensing + controller response before braking")
    braking_decel_mps2: float = spec(4.0, lo=0.1, hi=50.0,
                                     doc="constant TCP deceleration while braking")
    human_speed_mps: float = spec(1.6, lo=0.1, hi=5.0,
                                  doc="v_h; 1.6 m/s where it is not measured (ISO 13855)")
    intrusion_m: float = spec(0.0, lo=0.0, hi=2.0, doc="C: reach into the sensed zone")
    human_uncertainty_m: float = spec(0.1, lo=0.0, hi=2.0, doc="Z_d: sensor position uncertainty")
    robot_uncertainty_m: float = spec(0.05, lo=0.0, hi=2.0, doc="Z_r: robot position uncertainty")


@dataclass(frozen=True)
class SafetySpec:
    """Safety devices and the safety controller's settings (see the module docstring)."""
    enabled: bool = spec(False, doc="build the safety devices and run the safety controller")
    # Perimeter fence with an interlocked gate (ISO 14120 guard, ISO 14119 gate switch).
    fence_side_m: float = spec(4.0, lo=2.0, hi=7.5, doc="post centre lines of the square fence")
    fence_height_m: float = spec(2.0, lo=1.4, hi=3.0, doc="top of the panels above the floor")
    fence_centre_xy: tuple[float, ...] = spec((0.0, 0.0), length=2, doc="fence centre, world m")
    gate_side: str = spec("-x", choices=SIDES, doc="side of the fence with the operator gate")
    gate_offset_m: float = spec(0.0, lo=-3.5, hi=3.5, doc="gate centre along its side")
    # Light curtain (type 4 AOPD) across the loading opening in the fence plane.
    curtain_side: str = spec("+y", choices=SIDES, doc="side of the fence with the loading opening")
    curtain_offset_m: float = spec(0.0, lo=-3.5, hi=3.5, doc="opening centre along its side")
    curtain_width_m: float = spec(1.0, lo=0.3, hi=3.0, doc="protective field width (opening)")
    curtain_height_m: float = spec(1.5, lo=0.3, hi=2.5, doc="protective height, lowest to top beam")
    curtain_bottom_m: float = spec(0.1, lo=0.0, hi=0.5, doc="height of the lowest beam")
    curtain_resolution_mm: float = spec(30.0, lo=14.0, hi=600.0,
                                        doc="detection capability d (= beam pitch), mm")
    hazard_distance_m: float = spec(0.0, lo=0.0, hi=10.0,
                                    doc="curtain to the nearest hazard; 0: from the layout "
                                        "(fence plane to the robot's reach circle)")
    iso13855_severity: str = spec("error", choices=("error", "warning"),
                                  doc="a curtain closer than S = K T + C is an error or a warning")
    sensor_response_s: float = spec(0.010, lo=0.0, hi=0.5,
                                    doc="curtain response time (type 4 AOPDs: 5-20 ms)")
    controller_response_s: float = spec(0.010, lo=0.0, hi=0.5,
                                        doc="safety controller processing time, added to the "
                                            "simulated scan and path-update latency")
    # Pressure-sensitive floor mat (EN ISO 13856-1): the warning zone.
    mat_xy: tuple[float, ...] = spec((0.0, 2.5), length=2, doc="mat centre, world m")
    mat_yaw_deg: float = spec(0.0, lo=-360.0, hi=360.0, doc="mat length along this direction")
    mat_size_m: tuple[float, ...] = spec((1.2, 0.8), length=2, doc="length x width, >= 0.75 m")
    # The operator: where they stand before any `operator_walk` event, how fast they walk.
    operator_xy: tuple[float, ...] = spec((1.0, 3.2), length=2, doc="operator start, world m")
    operator_speed_mps: float = spec(1.6, lo=0.1, hi=2.5,
                                     doc="walking speed (ISO 13855: 1.6 m/s)")
    # Stops (IEC 60204-1) and their reset.
    estop_category: int = spec(1, lo=0, hi=1, doc="emergency stop category: 0 or 1")
    stop1_delay_s: float = spec(0.6, lo=0.0, hi=5.0,
                                doc="category 1: power removed this long after the stop begins")
    auto_reset_delay_s: float = spec(0.0, lo=0.0, hi=600.0,
                                     doc="protective stops reset themselves after the zone is "
                                         "clear this long; 0: a manual reset is needed")
    reset_pulse_s: float = spec(0.2, lo=0.01, hi=2.0, doc="how long a `reset` event holds the button")
    ssm: SsmSpec = spec(factory=SsmSpec)
