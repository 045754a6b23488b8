"""Slew and joint-interpolated motion: the two joint-space motion types of an industrial robot.

- slew motion: every joint moves at its own maximum rate and stops when it arrives
  (unsynchronised: per-joint trapezoids of different durations);
- joint-interpolated motion: all joints start and stop together; the slowest joint sets the
  duration and every other joint is stretched to it at its own acceleration limit.
`speed` (0..1] scales the velocity limits (a program's speed fraction); accelerations are kept.
"""

from __future__ import annotations

import numpy as np

from cell.errors import TrajectoryError
from cell.trajectory.base import as_joint_vector, as_positive
from cell.trajectory.joint_trajectory import JointTrajectory
from cell.trajectory.trapezoid import TrapezoidalProfile, minimum_durations


def _check_speed(speed: float) -> float:
    s = float(speed)
    if not (0.0 < s <= 1.0):
        raise TrajectoryError(f"speed fraction must be in (0, 1], got {speed!r}")
    return s


def slew(q0: object, q1: object, vmax: object, amax: object, speed: float = 1.0) -> JointTrajectory:
    """Slew motion from q0 to q1: each joint its own trapezoid at its own vmax (rad/s), amax."""
    q0a = as_joint_vector(q0, "q0")
    n = q0a.shape[0]
    s = _check_speed(speed)
    prof = TrapezoidalProfile(q0a, as_joint_vector(q1, "q1", n),
                              as_positive(vmax, "vmax", n) * s, as_positive(amax, "amax", n))
    return JointTrajectory(prof, "slew", prof.joint_durations)


def joint_move_duration(q0: object, q1: object, vmax: object, amax: object,
                        speed: float = 1.0) -> float:
    """Duration (s) of the joint-interpolated move: the slowest joint's shortest time."""
    q0a = as_joint_vector(q0, "q0")
    n = q0a.shape[0]
    s = _check_speed(speed)
    t = minimum_durations(as_joint_vector(q1, "q1", n) - q0a, as_positive(vmax, "vmax", n) * s,
                          as_positive(amax, "amax", n))
    return float(np.max(t))


def joint_move(q0: object, q1: object, vmax: object, amax: object,
               speed: float = 1.0) -> JointTrajectory:
    """Joint-interpolated motion from q0 to q1: all joints start and stop together."""
    q0a = as_joint_vector(q0, "q0")
    n = q0a.shape[0]
    s = _check_speed(speed)
    q1a = as_joint_vector(q1, "q1", n)
    v = as_positive(vmax, "vmax", n) * s
    a = as_positive(amax, "amax", n)
    t = float(np.max(minimum_durations(q1a - q0a, v, a)))
    prof = TrapezoidalProfile(q0a, q1a, v, a, durations=np.full(n, t))
    return JointTrajectory(prof, "joint", prof.joint_durations)
