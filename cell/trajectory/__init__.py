"""Joint-space trajectories and the three motion types of an industrial robot.

Profiles (each vectorised over joints, with `.duration`, `at_time(t) -> (q, qd, qdd)` and
`sample(rate_hz=250)` -> (t, q, qd, qdd) at the path-update rate, 60..2000 Hz):
`CubicSegment` (lecture notes eqs 6 and 9, `cubic_coefficients`), `ViaPointSpline` (cubics through
via points, velocities by continuous-acceleration spline or Craig's heuristic), `QuinticSegment`,
`TrapezoidalProfile` (velocity-limited) and `DoubleSProfile` (jerk-limited), per joint.
Motion types, each returning a `JointTrajectory`: `slew`, `joint_move`, `linear_move`.
`PathTimeScaler` runs a trajectory at a variable rate (speed override, reduced speed, stop).
"""

from cell.trajectory.base import (PATH_RATE_DEFAULT_HZ, PATH_RATE_MAX_HZ, PATH_RATE_MIN_HZ, Profile,
                                  validate_rate)
from cell.trajectory.cubic import CubicSegment, cubic_coefficients
from cell.trajectory.double_s import DoubleSProfile
from cell.trajectory.joint_trajectory import MOTION_KINDS, JointTrajectory
from cell.trajectory.linear import linear_move
from cell.trajectory.piecewise import PiecewisePolynomial
from cell.trajectory.motion import joint_move, joint_move_duration, slew
from cell.trajectory.quintic import QuinticSegment, quintic_coefficients
from cell.trajectory.spline import ViaPointSpline
from cell.trajectory.timescale import DEFAULT_RAMP_PER_S, PathTimeScaler
from cell.trajectory.trapezoid import TrapezoidalProfile, minimum_durations

__all__ = [
    "DEFAULT_RAMP_PER_S",
    "MOTION_KINDS",
    "PATH_RATE_DEFAULT_HZ",
    "PATH_RATE_MAX_HZ",
    "PATH_RATE_MIN_HZ",
    "CubicSegment",
    "DoubleSProfile",
    "JointTrajectory",
    "PathTimeScaler",
    "PiecewisePolynomial",
    "Profile",
    "QuinticSegment",
    "TrapezoidalProfile",
    "ViaPointSpline",
    "cubic_coefficients",
    "joint_move",
    "joint_move_duration",
    "linear_move",
    "minimum_durations",
    "quintic_coefficients",
    "slew",
    "validate_rate",
]
