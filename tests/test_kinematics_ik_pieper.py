"""Closed-form (Pieper) IK: round trips of every branch at seeded random poses, limits, errors."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

from cell.errors import CellError, UnreachableError
from cell.kinematics import DHLink, DHRobot, NoClosedFormError, arm6_robot, pose_error
from cell.kinematics.arm_types import PUMA560_QN, anthropomorphic_arm, puma560
from cell.kinematics.transforms import rotx, roty, rotz, trans

TOL = 1e-9  # pose round-trip tolerance (m and rad)
CHUNKS = 20  # seeds per robot; POSES_PER_CHUNK poses each (2000 poses per robot)
POSES_PER_CHUNK = 100
BASE = trans(0.5, 0.2, 0.3) @ rotz(-0.4)
TOOL = trans(0.0, 0.03, 0.12) @ rotx(0.25)


def _random_q(robot: DHRobot, rng: np.random.Generator, count: int) -> np.ndarray:
    lim = robot.qlim if robot.qlim is not None else np.tile([-math.pi, math.pi], (robot.n, 1))
    return rng.uniform(lim[:, 0], lim[:, 1], size=(count, robot.n))


def _max_pose_error(robot: DHRobot, T: np.ndarray, solutions: list[np.ndarray]) -> float:
    return max(float(np.max(np.abs(pose_error(T, robot.fk(s))))) for s in solutions)


def _same_angles(a: np.ndarray, b: np.ndarray, tol: float = 1e-7) -> bool:
    return bool(np.max(np.abs(np.remainder(a - b + math.pi, 2 * math.pi) - math.pi)) < tol)


ROBOTS = {
    "arm6": lambda: arm6_robot(base=BASE, tool=TOOL),
    "puma560": lambda: puma560(base=BASE, tool=TOOL),
}


@pytest.mark.parametrize("name", sorted(ROBOTS))
@pytest.mark.parametrize("chunk", range(CHUNKS))
def test_every_branch_round_trips_and_generator_is_nearest(name: str, chunk: int) -> None:
    robot = ROBOTS[name]()
    rng = np.random.default_rng(1000 * chunk + len(name))
    qs = _random_q(robot, rng, POSES_PER_CHUNK)
    poses = [robot.fk(q) for q in qs]
    results = [robot.ik(T, q_near=q) for T, q in zip(poses, qs)]
    errors = [_max_pose_error(robot, T, sols) for T, sols in zip(poses, results)]
    nearest = [float(np.max(np.abs(sols[0] - q))) for sols, q in zip(results, qs)]
    inside = [all(robot.within_limits(s) for s in sols) for sols in results]
    assert max(errors) < TOL
    assert max(nearest) < 1e-8
    assert all(inside)


def _arm6_rho(robot: DHRobot, q: np.ndarray) -> float:
    frames = robot.fk_all(q)
    return float(np.linalg.norm(frames[4, :3, 3] - frames[1, :3, 3]))


@pytest.mark.parametrize("chunk", range(10))
def test_eight_distinct_branches_at_generic_poses(chunk: int) -> None:
    """PUMA 560 (a1 = 0) everywhere; arm6 where both shoulder branches keep the wrist in reach."""
    rng = np.random.default_rng(77 + chunk)
    puma = puma560(with_limits=False, base=BASE, tool=TOOL)
    arm6 = arm6_robot(base=BASE, tool=TOOL).with_qlim(None)
    L = arm6.links
    # The other shoulder branch moves the joint-2 axis by 2 a1 in the arm plane.
    lo = abs(L[1].a - math.hypot(L[2].a, L[3].d)) + 2 * L[0].a + 0.02
    hi = L[1].a + math.hypot(L[2].a, L[3].d) - 2 * L[0].a - 0.02
    counts = []
    for robot in (puma, arm6):
        qs = _random_q(robot, rng, 100)
        qs = [q for q in qs if robot is puma or lo < _arm6_rho(robot, q) < hi]
        for q in qs:
            T = robot.fk(q)
            sols = robot.ik(T)
            distinct = sum(
                1 for i, s in enumerate(sols) if not any(_same_angles(s, t, 1e-6) for t in sols[:i])
            )
            counts.append(distinct)
            assert _max_pose_error(robot, T, sols) < TOL
    assert len(counts) > 120  # 100 PUMA poses and about half of the arm6 ones
    assert set(counts) == {8}


def test_puma560_all_eight_branches_of_nominal_configuration() -> None:
    robot = puma560(with_limits=False)
    qn = np.array(PUMA560_QN)
    T = robot.fk(qn)
    sols = robot.ik(T)
    assert len(sols) == 8
    assert _max_pose_error(robot, T, sols) < TOL
    assert any(_same_angles(s, qn, 1e-10) for s in sols)
    # The wrist flip of each arm branch: (q4 + pi, -q5, q6 + pi).
    for s in sols:
        flip = s + np.array([0, 0, 0, math.pi, 0, math.pi])
        flip[4] = -s[4]
        assert any(_same_angles(flip, t) for t in sols)


def test_wrist_singularity_gives_one_solution_for_that_arm_branch() -> None:
    """q5 = 0 on the generating arm branch: one wrist solution there (q4 kept at q_near), two elsewhere."""
    robot = puma560(with_limits=False)
    q = np.array([0.3, 0.5, 0.8, 0.4, 0.0, -0.2])
    T = robot.fk(q)
    sols = robot.ik(T, q_near=q)
    assert len(sols) == 7
    assert _max_pose_error(robot, T, sols) < TOL
    assert sum(1 for s in sols if np.allclose(s[:3], q[:3], atol=1e-9)) == 1
    assert np.allclose(sols[0], q, atol=1e-9)


@pytest.mark.parametrize("delta_m", [0.001, 0.05, 0.4])
def test_arm6_out_of_reach_message_says_by_how_much(delta_m: float) -> None:
    robot = arm6_robot()
    L = robot.links
    reach_x = L[0].a + L[1].a + math.hypot(L[2].a, L[3].d)
    # Flange z along world x, wrist centre on the shoulder's horizontal line beyond full stretch.
    T = trans(reach_x + delta_m + L[5].d, 0.0, L[0].d) @ roty(math.pi / 2)
    with pytest.raises(UnreachableError, match="out of reach by") as info:
        robot.ik(T)
    by = float(re.search(r"out of reach by ([0-9.]+) m", str(info.value)).group(1))
    assert by == pytest.approx(delta_m, abs=1e-6)


def test_puma560_wrist_centre_inside_shoulder_offset_cylinder() -> None:
    robot = puma560()
    T = trans(0.05, 0.0, 0.3)
    with pytest.raises(UnreachableError, match="out of reach by") as info:
        robot.ik(T)
    by = float(re.search(r"out of reach by ([0-9.]+) m", str(info.value)).group(1))
    assert by == pytest.approx(0.15005 - 0.05, abs=1e-6)


@pytest.mark.parametrize("seed", range(10))
def test_qlim_filtering_keeps_exactly_the_solutions_inside_limits(seed: int) -> None:
    limited = puma560(base=BASE, tool=TOOL)
    free = limited.with_qlim(None)
    q = _random_q(limited, np.random.default_rng(seed), 1)[0]
    T = limited.fk(q)
    kept = limited.ik(T)
    assert all(limited.within_limits(s) for s in kept)
    lo, hi = limited.qlim[:, 0], limited.qlim[:, 1]
    shifts = 2 * math.pi * np.arange(-2, 3)[:, None]
    expected = [s for s in free.ik(T) if np.all(np.any((s + shifts >= lo) & (s + shifts <= hi), axis=0))]
    assert len(kept) == len(expected)
    assert all(any(_same_angles(k, e) for e in expected) for k in kept)


def test_all_solutions_violating_limits_raise_unreachable() -> None:
    robot = arm6_robot().with_qlim(np.tile([-0.01, 0.01], (6, 1)))
    T = arm6_robot().fk(np.array([1.0, 0.5, 0.5, 1.0, 1.0, 1.0]))
    with pytest.raises(UnreachableError, match="joint limits"):
        robot.ik(T)


@pytest.mark.parametrize("seed", range(5))
def test_solutions_sorted_by_distance_to_q_near(seed: int) -> None:
    robot = puma560(with_limits=False)
    rng = np.random.default_rng(seed)
    T = robot.fk(rng.uniform(-math.pi, math.pi, 6))
    q_near = rng.uniform(-math.pi, math.pi, 6)
    sols = robot.ik(T, q_near=q_near)
    dist = [np.linalg.norm(s - q_near) for s in sols]
    assert dist == sorted(dist)
    # Each joint is the 2 pi equivalent nearest q_near.
    assert all(np.all(np.abs(s - q_near) <= math.pi + 1e-12) for s in sols)
    target = sols[-1]
    assert np.allclose(robot.ik(T, q_near=target)[0], target, atol=1e-9)


def test_joint_range_over_two_pi_uses_the_equivalent_nearest_q_near() -> None:
    robot = arm6_robot()  # J6 range +-360 deg
    q = np.array([0.2, 0.1, 0.3, 0.4, 0.6, 5.5])
    T = robot.fk(q)
    assert np.allclose(robot.ik(T, q_near=q)[0], q, atol=1e-9)
    assert any(np.allclose(s, q - np.array([0, 0, 0, 0, 0, 2 * math.pi]), atol=1e-9) for s in robot.ik(T))


def test_a_base_or_tool_changed_in_place_is_solved_for() -> None:
    """The solver keeps the inverses of the base and tool; changing them in place (a robot
    moved on its floor plate, a new tool length) must change the answer with them."""
    robot = arm6_robot(base=BASE, tool=TOOL)
    q = np.array([0.3, -0.4, 0.7, 0.2, 0.9, -0.5])
    robot.ik(robot.fk(q), q_near=q)
    robot.base[:3, 3] += (0.05, -0.02, 0.01)
    robot.tool[:3, 3] += (0.0, 0.0, 0.03)
    T = robot.fk(q)
    assert np.allclose(robot.ik(T, q_near=q)[0], q, atol=1e-9)


@pytest.mark.parametrize(
    "robot",
    [
        anthropomorphic_arm(),
        DHRobot([DHLink(0, 0, math.pi / 2), DHLink(0, 0.4, 0.1), *[DHLink(0, 0, math.pi / 2)] * 3,
                 DHLink(0, 0, 0)]),
        DHRobot([DHLink(0, 0, math.pi / 2), DHLink(0, 0.4, 0), DHLink(0, 0, -math.pi / 2),
                 DHLink(0.4, 0.05, math.pi / 2), DHLink(0, 0, -math.pi / 2), DHLink(0, 0, 0)]),
    ],
    ids=["three-joints", "alpha2-not-zero", "wrist-not-spherical"],
)
def test_robot_not_of_pieper_kind_raises(robot: DHRobot) -> None:
    with pytest.raises(NoClosedFormError) as info:
        robot.ik(np.eye(4))
    assert isinstance(info.value, CellError)
