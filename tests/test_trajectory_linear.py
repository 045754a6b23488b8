"""Straight-line motion of arm6: the TCP stays on the line (forward kinematics of the sampled
joints), within TCP and joint limits; a line through the wrist singularity and an unreachable
goal or path point are refused with an error naming the point."""

from __future__ import annotations

import numpy as np
import pytest

from cell.errors import SingularityError, TrajectoryError, UnreachableError
from cell.kinematics import arm6_robot
from cell.kinematics.arm6 import load_arm6
from cell.kinematics.transforms import rotation_log
from cell.trajectory import linear_move

ARM = load_arm6()
ROBOT = arm6_robot()
Q_START = np.array([0.2, 0.3, 0.4, 0.1, 0.8, -0.3])


def _tcp_positions(q: np.ndarray) -> np.ndarray:
    return np.array([ROBOT.fk(qi)[:3, 3] for qi in q])


def _off_line(points: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    d = (b - a) / np.linalg.norm(b - a)
    rel = points - a
    return np.linalg.norm(rel - np.outer(rel @ d, d), axis=1)


def _goal(seed: int) -> np.ndarray:
    """A reachable goal: fk of a random configuration near Q_START (an offset up to ~0.25 m)."""
    rng = np.random.default_rng(seed)
    return ROBOT.fk(Q_START + rng.uniform(-0.35, 0.35, 6))


@pytest.mark.parametrize("rate", [250.0, 1000.0, 60.0])
@pytest.mark.parametrize("seed", range(4))
def test_tcp_stays_on_the_line(seed: int, rate: float) -> None:
    goal = _goal(seed)
    tr = linear_move(ROBOT, Q_START, goal, 1.0, 4.0, vmax=ARM.vmax, amax=ARM.amax, rate_hz=rate)
    t, q, qd, qdd = tr.sample(rate)
    p = _tcp_positions(q)
    a, b = ROBOT.fk(Q_START)[:3, 3], goal[:3, 3]
    assert np.max(_off_line(p, a, b)) < 1e-6
    # Monotonic progress along the line, from the start to the goal.
    along = (p - a) @ (b - a) / np.linalg.norm(b - a)
    assert np.all(np.diff(along) >= -1e-9)
    np.testing.assert_allclose(ROBOT.fk(tr.q_end), goal, atol=1e-9)
    np.testing.assert_allclose(tr.q_start, Q_START, atol=1e-12)
    assert tr.kind == "linear" and np.all(np.isfinite(q))


@pytest.mark.parametrize("seed", range(4))
def test_orientation_turns_about_one_axis(seed: int) -> None:
    goal = _goal(10 + seed)
    tr = linear_move(ROBOT, Q_START, goal, 1.0, 4.0)
    _, q, _, _ = tr.sample(250.0)
    R0 = ROBOT.fk(Q_START)[:3, :3]
    w_goal = rotation_log(R0.T @ goal[:3, :3])
    for_each = np.array([rotation_log(R0.T @ ROBOT.fk(qi)[:3, :3]) for qi in q[1:-1]])
    # Slerp: every intermediate rotation is about the goal's axis, by a growing angle.
    axis = w_goal / np.linalg.norm(w_goal)
    np.testing.assert_allclose(np.cross(for_each, axis), 0.0, atol=1e-9)
    assert np.all(np.diff(for_each @ axis) >= -1e-9)


@pytest.mark.parametrize("speed, accel", [(1.0, 4.0), (0.25, 1.0), (2.0, 20.0)])
def test_tcp_speed_and_acceleration_limits(speed: float, accel: float) -> None:
    goal = ROBOT.fk(Q_START)
    goal[:3, 3] += [0.0, 0.3, -0.2]
    tr = linear_move(ROBOT, Q_START, goal, speed, accel, vmax=ARM.vmax, amax=ARM.amax)
    t, q, _, _ = tr.sample(250.0)
    p = _tcp_positions(q)
    v = np.linalg.norm(np.diff(p, axis=0), axis=1) / np.diff(t)
    assert np.max(v) <= speed * (1 + 1e-6)
    dv = np.diff(v) / np.diff(0.5 * (t[1:] + t[:-1]))  # chord speeds belong to interval midpoints
    assert np.max(np.abs(dv)) <= accel * 1.05  # finite differences of a trapezoid's corners
    length = np.linalg.norm(goal[:3, 3] - ROBOT.fk(Q_START)[:3, 3])
    # A trapezoid (or triangle) in path length: duration from its closed form unless slowed down.
    expected = (length / speed + speed / accel if length >= speed**2 / accel
                else 2.0 * np.sqrt(length / accel))
    assert tr.duration == pytest.approx(expected * tr.info["slowdown"], rel=1e-9)


def test_joint_limits_lengthen_the_move() -> None:
    goal = _goal(3)
    fast = linear_move(ROBOT, Q_START, goal, 2.0, 20.0)
    slow = linear_move(ROBOT, Q_START, goal, 2.0, 20.0, vmax=ARM.vmax * 0.2, amax=ARM.amax * 0.2)
    assert slow.info["slowdown"] > 1.0
    assert slow.duration == pytest.approx(fast.duration * slow.info["slowdown"], rel=1e-9)
    _, _, qd, qdd = slow.sample(250.0)
    assert np.all(np.abs(qd) <= ARM.vmax * 0.2 * (1 + 1e-3))
    assert np.all(np.abs(qdd) <= ARM.amax * 0.2 * 1.1)


def test_joint_velocity_is_inverse_jacobian_of_tcp_velocity() -> None:
    goal = _goal(5)
    tr = linear_move(ROBOT, Q_START, goal, 1.0, 4.0)
    # Outside reference: TCP velocity by finite differences of fk along the trajectory.
    h = 1e-6
    for t in np.linspace(0.1, 0.9, 5) * tr.duration:
        q, qd, _ = tr.at_time(t)
        dp = (ROBOT.fk(tr.at_time(t + h)[0])[:3, 3] - ROBOT.fk(tr.at_time(t - h)[0])[:3, 3]) / (2 * h)
        np.testing.assert_allclose(ROBOT.jacobian(q)[:3] @ qd, dp, atol=1e-5)


def test_line_through_the_wrist_singularity_is_refused() -> None:
    # J5 = +-0.4 rad are the same wrist bend to either side: the straight line between them
    # passes q5 = 0, where axes 4 and 6 line up.
    qa = np.array([0.0, 0.3, 0.3, 0.0, 0.4, 0.0])
    qb = qa.copy()
    qb[4] = -0.4
    with pytest.raises(SingularityError, match=r"singularity at s = 0\.[0-9]+ of the path"):
        linear_move(ROBOT, qa, ROBOT.fk(qb), 1.0, 4.0)


def test_goal_out_of_reach_is_refused() -> None:
    goal = ROBOT.fk(Q_START)
    goal[:3, 3] = [2.0, 0.0, 0.5]
    with pytest.raises(UnreachableError, match="goal is out of reach.*by [0-9.]+ m"):
        linear_move(ROBOT, Q_START, goal, 1.0, 4.0)


def test_path_point_out_of_reach_is_refused() -> None:
    # Both ends need the elbow at 0.2 rad; the chord between them passes nearer the shoulder,
    # which needs more elbow bend than a J3 range of [0.15, 0.25] rad allows.
    qlim = np.array(ARM.qlim)
    qlim[2] = [0.15, 0.25]
    robot = ROBOT.with_qlim(qlim)
    qa = np.array([-0.6, 0.3, 0.2, 0.0, 0.8, 0.0])
    qb = qa.copy()
    qb[0] = 0.6
    with pytest.raises(UnreachableError, match=r"s = 0\.[0-9]+ of the path .* out of reach"):
        linear_move(robot, qa, robot.fk(qb), 1.0, 4.0)


def test_null_move_has_zero_duration() -> None:
    tr = linear_move(ROBOT, Q_START, ROBOT.fk(Q_START), 1.0, 4.0)
    assert tr.duration == 0.0
    np.testing.assert_allclose(tr.q_end, Q_START)


@pytest.mark.parametrize("kwargs, match", [
    (dict(tcp_speed_mps=0.0), "tcp_speed_mps"),
    (dict(rate_hz=30.0), "60..2000 Hz"),
    (dict(world_T_goal=np.eye(3)), "4x4"),
])
def test_bad_arguments(kwargs: dict, match: str) -> None:
    args = dict(robot=ROBOT, q0=Q_START, world_T_goal=_goal(0), tcp_speed_mps=1.0,
                tcp_accel_mps2=4.0)
    args.update(kwargs)
    with pytest.raises(TrajectoryError, match=match):
        linear_move(**args)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_vectorised_path_ik_gives_the_point_by_point_move(seed: int, monkeypatch) -> None:
    """The straight line planned with the vectorised path IK and rates is the one planned point
    by point (the per-point IK nearest the previous point, one Jacobian solve per point)."""
    import cell.trajectory.linear as linear

    robot = arm6_robot()
    rng = np.random.default_rng(seed)
    q0 = np.array([0.2, -0.5, 0.6, 0.1, 0.7, -0.2]) + rng.normal(0.0, 0.1, 6)
    goal = robot.fk(q0 + rng.normal(0.0, 0.2, 6))
    fast = linear_move(robot, q0, goal, 0.5, 2.0, rate_hz=250.0)
    with monkeypatch.context() as mp:
        mp.setattr(linear, "_path_ik", lambda *args: None)
        slow = linear_move(robot, q0, goal, 0.5, 2.0, rate_hz=250.0)
    assert fast.duration == slow.duration
    _, qa, qda, _ = fast.sample(250.0)
    _, qb, qdb, _ = slow.sample(250.0)
    assert np.max(np.abs(qa - qb)) < 1e-13 and np.max(np.abs(qda - qdb)) < 1e-12
    assert fast.info["min_singularity_measure"] == pytest.approx(
        slow.info["min_singularity_measure"], rel=1e-12)
