"""Straight-line motion: the TCP follows a straight line, its orientation turns by slerp.

Path point at parameter sigma in [0, 1] (world frame):
    p(sigma) = p0 + sigma (p1 - p0),   R(sigma) = R0 exp(sigma [w]x),  w = log(R0^T R1)
(the rotation about one fixed axis, which is quaternion slerp). A chain of more than six joints
(a robot on a floor track) keeps still the joints its IK holds along the line.
sigma(t) is a trapezoid limited
by the TCP speed and acceleration and by the rotation speed and acceleration. At each path point
(the path-update rate) the joint target is the closed-form IK solution nearest the previous point,
the joint velocity is J^-1 [v; w], and consecutive points are joined by the notes' cubics with
given end velocities (eq. 9). Where a joint velocity or acceleration limit would be exceeded the
whole move is slowed uniformly (time scaled by k: velocities / k, accelerations / k^2).
A point out of reach raises UnreachableError, a point too close to a singularity (or an IK branch
change between points, which only happens through one) raises SingularityError; both name the point.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

from cell.errors import SingularityError, TrajectoryError, UnreachableError
from cell.kinematics.dh import SINGULAR_THRESHOLD, DHRobot
from cell.kinematics.ik_pieper import NoClosedFormError
from cell.kinematics.ik_pieper_path import ik_pieper_path
from cell.kinematics.transforms import pose_error, rotation_exp, rotation_log
from cell.trajectory.base import PATH_RATE_DEFAULT_HZ, as_joint_vector, as_positive, validate_rate
from cell.trajectory.joint_trajectory import JointTrajectory
from cell.trajectory.spline import ViaPointSpline
from cell.trajectory.trapezoid import TrapezoidalProfile

# Default orientation rate limits of straight-line motion: 2 rad/s (115 deg/s) and 8 rad/s^2,
# within the wrist joints' 320 deg/s and 1500 deg/s^2 of models/arm6/dh.toml.
DEFAULT_ROT_SPEED_RAD_S = 2.0
DEFAULT_ROT_ACCEL_RAD_S2 = 8.0
# A path shorter than this (m, rad) is no motion at all.
_NULL_MOVE = 1e-9
# Largest joint step (rad) between consecutive path points before it counts as a branch change:
# at 60 Hz and arm6's fastest joint (420 deg/s = 7.3 rad/s) a smooth move steps at most 0.12 rad.
_BRANCH_JUMP_RAD = 0.25
# Pose residual (m and rad combined) accepted from the numerical IK of a chain without closed form.
_NUMERIC_IK_TOL = 1e-6


def _describe_point(sigma: float, t: float, T: np.ndarray) -> str:
    p = T[:3, 3]
    return f"s = {sigma:.3f} of the path (t = {t:.3f} s, TCP at [{p[0]:.4f}, {p[1]:.4f}, {p[2]:.4f}] m)"


def _ik_near(robot: DHRobot, T: np.ndarray, q_near: np.ndarray, where: str) -> np.ndarray:
    try:
        sols = robot.ik(T, q_near=q_near)
    except NoClosedFormError:
        # A chain without a closed form (planar, cylindrical, ...): damped least squares from
        # the previous path point, which is the nearest branch by construction.
        q = np.asarray(robot.ik_numeric(T, q_near), dtype=float)
        err = pose_error(T, robot.fk(q))
        if float(np.linalg.norm(err)) > _NUMERIC_IK_TOL:
            raise UnreachableError(
                f"straight-line move: {where} is out of reach (numerical IK residual "
                f"{np.linalg.norm(err):.2e})") from None
        return q
    except UnreachableError as exc:
        raise UnreachableError(f"straight-line move: {where} is out of reach: {exc}") from exc
    if not sols:
        raise UnreachableError(f"straight-line move: {where} is outside the joint limits")
    return np.asarray(sols[0], dtype=float)


def _path_ik(robot: DHRobot, poses: np.ndarray, q_start: np.ndarray) -> np.ndarray | None:
    """Joints at every pose by the vectorised closed form (cell.kinematics.ik_pieper_path), or
    None where it does not apply: a chain without Pieper's closed form, or a point the per-point
    solver must decide (out of reach, a singular wrist, joint limits)."""
    if robot.n != 6 or any(lk.prismatic for lk in robot.links):
        return None
    try:
        return ik_pieper_path(robot, poses, q_start)
    except NoClosedFormError:
        return None


def _path_rates(robot: DHRobot, q: np.ndarray, xdot_unit: np.ndarray, sigma_dot: np.ndarray,
                singular_threshold: float, where: Callable[[int], str]) -> tuple[np.ndarray, float]:
    """Joint rates qd = J^-1 [v; w] at every path point of a 6R chain and the smallest
    singularity measure, all points at once: the same checks, in the same order, as the
    point-by-point loop of `linear_move` (a branch flip, then the singularity, per point), so
    the first point that fails raises that loop's error; `where(k)` describes point k."""
    J = robot.fk_jacobian_many(q)[1]
    scaled = J.copy()
    scaled[:, :3] /= robot.length_scale
    measure = np.linalg.svd(scaled, compute_uv=False)[:, -1]
    jump = np.concatenate([[0.0], np.max(np.abs(np.diff(q, axis=0)), axis=1)])
    bad = np.flatnonzero((jump > _BRANCH_JUMP_RAD) | (measure < singular_threshold))
    if bad.size:
        k = int(bad[0])
        if jump[k] > _BRANCH_JUMP_RAD:
            raise SingularityError(
                f"straight-line move: the arm configuration flips by {jump[k]:.3f} rad at "
                f"{where(k)}; the line passes through a singularity")
        raise SingularityError(
            f"straight-line move passes too close to a singularity at {where(k)}: measure "
            f"{measure[k]:.2e} < {singular_threshold:.1e}; add a via point or use a joint move")
    try:
        qd = np.linalg.solve(J, (xdot_unit[None, :] * sigma_dot[:, None])[:, :, None])[:, :, 0]
    except np.linalg.LinAlgError as exc:
        raise SingularityError("straight-line move: singular Jacobian on the path") from exc
    return qd, float(np.min(measure))


def _hold_still_joints(robot: DHRobot, q: np.ndarray, qd: np.ndarray, xdot_unit: np.ndarray,
                       sigma_dot: np.ndarray) -> None:
    """Joint rates of a redundant chain (n > 6) along the line from the joints its IK moves:
    a joint the IK holds at one value (a floor track during a line) gets rate 0, so the spline
    through the points keeps it still, instead of the least-squares share of the motion."""
    free = ~np.all(q == q[0], axis=0)
    if free.all():
        return
    for k in range(q.shape[0]):
        J = robot.jacobian(q[k])[:, free]
        qd[k] = 0.0
        qd[k, free] = np.linalg.lstsq(J, xdot_unit * sigma_dot[k], rcond=None)[0]


def linear_move(robot: DHRobot, q0: object, world_T_goal: object, tcp_speed_mps: float,
                tcp_accel_mps2: float, rot_speed_rad_s: float = DEFAULT_ROT_SPEED_RAD_S,
                rot_accel_rad_s2: float = DEFAULT_ROT_ACCEL_RAD_S2, vmax: object | None = None,
                amax: object | None = None, rate_hz: float = PATH_RATE_DEFAULT_HZ,
                singular_threshold: float = SINGULAR_THRESHOLD) -> JointTrajectory:
    """Straight line of the TCP (robot's tool frame) from fk(q0) to world_T_goal (4x4).

    Speeds in m/s and rad/s, accelerations in m/s^2 and rad/s^2; vmax/amax (rad/s, rad/s^2,
    per joint) lengthen the move when given. Returns a JointTrajectory of kind "linear".
    """
    rate = validate_rate(rate_hz)
    q_start = as_joint_vector(q0, "q0", robot.n)
    for value, name in ((tcp_speed_mps, "tcp_speed_mps"), (tcp_accel_mps2, "tcp_accel_mps2"),
                        (rot_speed_rad_s, "rot_speed_rad_s"), (rot_accel_rad_s2, "rot_accel_rad_s2")):
        if not (np.isfinite(value) and value > 0.0):
            raise TrajectoryError(f"straight-line move: {name} must be > 0, got {value!r}")
    goal = np.asarray(world_T_goal, dtype=float)
    if goal.shape != (4, 4) or not np.all(np.isfinite(goal)):
        raise TrajectoryError(
            f"straight-line move: the goal must be a finite 4x4 pose, got {goal.shape}")
    vlim = None if vmax is None else as_positive(vmax, "vmax", robot.n)
    alim = None if amax is None else as_positive(amax, "amax", robot.n)

    T0 = robot.fk(q_start)
    p0, R0 = T0[:3, 3], T0[:3, :3]
    dp = goal[:3, 3] - p0
    w = rotation_log(R0.T @ goal[:3, :3])
    length, angle = float(np.linalg.norm(dp)), float(np.linalg.norm(w))
    _ik_near(robot, goal, q_start, "the goal")  # refuse an unreachable goal before the path
    if length < _NULL_MOVE and angle < _NULL_MOVE:
        prof = TrapezoidalProfile(q_start, q_start, np.ones(robot.n), np.ones(robot.n))
        return JointTrajectory(prof, "linear", info={"length_m": 0.0, "angle_rad": 0.0,
                                                      "slowdown": 1.0})

    sd_max = min(tcp_speed_mps / max(length, _NULL_MOVE), rot_speed_rad_s / max(angle, _NULL_MOVE))
    sdd_max = min(tcp_accel_mps2 / max(length, _NULL_MOVE), rot_accel_rad_s2 / max(angle, _NULL_MOVE))
    sigma_prof = TrapezoidalProfile([0.0], [1.0], [sd_max], [sdd_max])
    times = sigma_prof.sample_times(rate)
    sigma, sigma_dot, _ = sigma_prof.evaluate(times)
    sigma, sigma_dot = sigma[:, 0], sigma_dot[:, 0]
    sigma[-1] = 1.0

    m = times.shape[0]
    q = np.empty((m, robot.n))
    qd = np.empty((m, robot.n))
    q[0] = q_start
    xdot_unit = np.concatenate([dp, R0 @ w])  # [v; w] per unit sigma_dot, world frame
    poses = np.repeat(np.eye(4)[None], m, axis=0)
    for k in range(m):
        poses[k, :3, 3] = p0 + sigma[k] * dp
        poses[k, :3, :3] = R0 @ rotation_exp(sigma[k] * w)
    # Every path point's IK in one vectorised pass where the closed form allows it (the same
    # nearest branches as point by point, to rounding); else (None) point by point below.
    q_path = _path_ik(robot, poses, q_start)
    min_measure = np.inf
    if q_path is not None:
        q = q_path
        qd, min_measure = _path_rates(robot, q, xdot_unit, sigma_dot, singular_threshold,
                                      lambda k: _describe_point(sigma[k], times[k], poses[k]))
    for k in range(m if q_path is None else 0):
        T = poses[k]
        where = _describe_point(sigma[k], times[k], T)
        if k > 0:
            q[k] = _ik_near(robot, T.copy(), q[k - 1], where)
            jump = float(np.max(np.abs(q[k] - q[k - 1])))
            if jump > _BRANCH_JUMP_RAD:
                raise SingularityError(
                    f"straight-line move: the arm configuration flips by {jump:.3f} rad at {where}; "
                    "the line passes through a singularity")
        measure = robot.singularity_measure(q[k])
        min_measure = min(min_measure, measure)
        if measure < singular_threshold:
            raise SingularityError(
                f"straight-line move passes too close to a singularity at {where}: measure "
                f"{measure:.2e} < {singular_threshold:.1e}; add a via point or use a joint move")
        J = robot.jacobian(q[k])
        try:
            qd[k] = np.linalg.solve(J, xdot_unit * sigma_dot[k]) if J.shape[0] == J.shape[1] \
                else np.linalg.lstsq(J, xdot_unit * sigma_dot[k], rcond=None)[0]
        except np.linalg.LinAlgError as exc:
            raise SingularityError(f"straight-line move: singular Jacobian at {where}") from exc
    if robot.n > 6:
        _hold_still_joints(robot, q, qd, xdot_unit, sigma_dot)
    slow = 1.0
    if vlim is not None:
        slow = max(slow, float(np.max(np.abs(qd) / vlim)))
    if alim is not None and m > 2:
        qdd = np.gradient(qd, times, axis=0)
        slow = max(slow, float(np.sqrt(np.max(np.abs(qdd) / alim))))
    if slow > 1.0:
        times = times * slow
        qd = qd / slow
    profile = ViaPointSpline(times, q, velocities=qd)
    return JointTrajectory(profile, "linear", info={
        "length_m": length, "angle_rad": angle, "slowdown": slow,
        "min_singularity_measure": float(min_measure),
    })
