"""Speed shortcuts of the controllers (the speed specification) against their plain forms.

- The robot controller's zone flags skip FK while a Lipschitz bound shows no point can have
  reached a zone face: along random joint-space walks (small and large steps, through the zone
  faces) the flags equal FK at every scan, and the bound R_i holds for the real displacements;
  also for the arm on a floor track (a prismatic first joint, the mobile cell's robot).
- The run-time powers of cubic and quadratic path pieces equal the general form bit for bit.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cell.kinematics import arm6_robot
from cell.kinematics.arm6 import load_arm6
from cell.kinematics.track import TrackRobot
from cell.trajectory.piecewise import PiecewisePolynomial
from cell.trajectory.timescale import PathTimeScaler
from controllers.robot import RobotController
from controllers.robot_jobs import Job, Move

ARM = load_arm6()
ROBOT = arm6_robot()
TOOL = np.eye(4)
TOOL[2, 3] = 0.16
HOME = np.array([0.0, 0.1, 0.4, 0.0, 1.0707963267948966, 0.0])
# The arm on a 4 m track along world y, from 0.5 m behind its base to 3.5 m ahead.
TRACK = TrackRobot.on_track(ROBOT, (0.0, 1.0, 0.0), (-0.5, 3.5))
TRACK_HOME = np.concatenate([[1.0], HOME])
ROBOTS = {"arm": (ROBOT, HOME), "track": (TRACK, TRACK_HOME)}


def _zone_around(robot: object, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A 0.3 m box whose centre is the TCP at q: walks from q cross its faces."""
    p = robot.with_tool(TOOL).fk(q)[:3, 3]   # type: ignore[attr-defined]
    return p - 0.15, p + 0.15


def _controllers(robot: object, home: np.ndarray, zone: tuple[np.ndarray, np.ndarray]
                 ) -> tuple[RobotController, RobotController]:
    n = len(home)
    args = dict(name="r1", robot=robot, vmax=np.concatenate([[1.0] * (n - 6), ARM.vmax]),
                amax=np.concatenate([[2.0] * (n - 6), ARM.amax]), points={"home": home},
                jobs={"home": Job("home", (Move("joint", "home"),))}, tools={"gA": TOOL},
                zones={"z": zone})
    fast, plain = RobotController(**args), RobotController(**args)   # type: ignore[arg-type]
    plain.zone_bound = False
    plain.status_q_tol_rad = 0.0
    return fast, plain


@pytest.mark.parametrize("kind", ROBOTS)
@settings(max_examples=40, deadline=None, derandomize=True)
@given(seed=st.integers(0, 2**31 - 1), step=st.sampled_from([1e-4, 3e-3, 2e-2, 0.1]))
def test_zone_flags_equal_fk_at_every_scan(kind: str, seed: int, step: float) -> None:
    robot, home = ROBOTS[kind]
    rng = np.random.default_rng(seed)
    q = home + rng.normal(0.0, 0.3, len(home))
    fast, plain = _controllers(robot, home, _zone_around(robot, q))
    assert fast.zone_bound
    fk_calls = [0]
    tcp_points = fast.planner.tcp_points

    def counted(qq: np.ndarray) -> np.ndarray:
        fk_calls[0] += 1
        return tcp_points(qq)

    fast.planner.tcp_points = counted   # type: ignore[method-assign]
    for _ in range(400):
        q = q + rng.normal(0.0, step, len(home))
        fast.q_measured = q.copy()
        plain.q_measured = q.copy()
        got, want = fast.in_zones(), plain.in_zones()
        assert got == want
    if step <= 3e-3:   # small steps: most scans are decided by the bound, without FK
        assert fk_calls[0] < 400


@pytest.mark.parametrize("kind", ROBOTS)
def test_zone_walks_cross_the_faces(kind: str) -> None:
    """The walks above do go in and out of the zone (the test can fail)."""
    robot, home = ROBOTS[kind]
    rng = np.random.default_rng(7)
    q = home + rng.normal(0.0, 0.3, len(home))
    _, plain = _controllers(robot, home, _zone_around(robot, q))
    seen = set()
    for _ in range(400):
        q = q + rng.normal(0.0, 2e-2, len(home))
        plain.q_measured = q
        seen.add(plain.in_zones()["z"])
    assert seen == {True, False}


def test_a_track_without_limits_has_no_bound_and_fk_decides() -> None:
    free = TRACK.with_qlim(None)
    with pytest.raises(ValueError, match="prismatic joint 1 has no limits"):
        free.axis_reach_bound_m(np.zeros((1, 3)))
    fast, _ = _controllers(free, TRACK_HOME, _zone_around(free, TRACK_HOME))
    assert not fast.zone_bound


@pytest.mark.parametrize("kind", ROBOTS)
def test_reach_bound_covers_real_displacements(kind: str) -> None:
    """|p(q + e_i h) - p(q)| <= R_i |h| for the flange and the TCP, over random configurations
    (the track's carriage anywhere on its travel)."""
    robot, home = ROBOTS[kind]
    n = len(home)
    offsets = np.array([[0.0, 0.0, 0.0], TOOL[:3, 3]])
    R = robot.axis_reach_bound_m(offsets)
    flange = robot.with_tool(np.eye(4))
    rng = np.random.default_rng(3)
    worst = np.zeros(n)
    for _ in range(300):
        q = rng.uniform(-np.pi, np.pi, n)
        if n > 6:
            q[0] = rng.uniform(-0.5, 3.5)
        T = flange.fk(q)
        pts = T[:3, 3] + offsets @ T[:3, :3].T
        for i in range(n):
            h = 1e-3
            dq = np.zeros(n)
            dq[i] = h
            T2 = flange.fk(q + dq)
            pts2 = T2[:3, 3] + offsets @ T2[:3, :3].T
            moved = float(np.max(np.linalg.norm(pts2 - pts, axis=1)))
            assert moved <= R[i] * h * (1 + 1e-9)
            worst[i] = max(worst[i], moved / (R[i] * h))
    assert worst.max() > 0.3   # the bound is not vacuous: some configurations come near it
    if n > 6:   # a slide moves every point by its own travel: the bound is reached
        assert R[0] == 1.0 and worst[0] == pytest.approx(1.0, abs=1e-9)


@pytest.mark.parametrize("degree", [2, 3])
def test_fast_powers_equal_the_general_form_bitwise(degree: int) -> None:
    rng = np.random.default_rng(degree)
    pp = PiecewisePolynomial(np.array([0.0, 5.0]), rng.normal(size=(1, degree + 1, 6)))
    taus = np.concatenate([rng.uniform(0.0, 5.0, 5000), [0.0, 1e-300, 1e-9, 0.004, 5.0]])
    for tau in taus.tolist():
        assert pp._powers(tau).tobytes() == pp._powers_general(tau).tobytes()


def test_q_qd_is_state_without_the_acceleration() -> None:
    pp = PiecewisePolynomial(np.array([0.0, 1.0, 2.0]), np.random.default_rng(1).normal(size=(2, 4, 6)))
    sc = PathTimeScaler()
    sc.reset(0.0, 0.3)
    for _ in range(50):
        sc.step(0.004, 1.0, 2.0)
        q, qd, _ = sc.state(pp)
        q2, qd2 = sc.q_qd(pp)
        assert q.tobytes() == q2.tobytes() and qd.tobytes() == qd2.tobytes()
