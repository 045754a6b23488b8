"""The vectorised path IK (cell.kinematics.ik_pieper_path) against the per-point Pieper solver:
along seeded straight lines of arm6 and the PUMA 560, each point's solution nearest the previous
one is the per-point solver's first answer there, to rounding, and reaches the pose (fk)."""

from __future__ import annotations

import numpy as np
import pytest

from cell.kinematics import pose_error
from cell.kinematics.ik_pieper import ik_pieper
from cell.kinematics.ik_pieper_path import ik_pieper_path, raw_branches
from cell.kinematics.transforms import rotation_exp, rotation_log
from kinematics_cases import ROBOTS

PATHS = 12          # straight lines per robot and seed
POINTS = 40         # path points per line
SAME_RAD = 1e-13    # the two solvers agree to rounding (rad): a few ulps
POSE_TOL = 1e-9     # fk of each solution reaches its pose (m and rad)


def _line(robot, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """A short straight line with a turn of the tool from a random joint vector, as linear_move
    makes its poses: p0 + s dp, R0 exp(s w)."""
    lim = robot.qlim
    q0 = rng.uniform(0.7 * lim[:, 0], 0.7 * lim[:, 1])
    T0 = robot.fk(q0)
    T1 = robot.fk(q0 + rng.normal(0.0, 0.15, 6))
    dp, w = T1[:3, 3] - T0[:3, 3], rotation_log(T0[:3, :3].T @ T1[:3, :3])
    poses = np.repeat(np.eye(4)[None], POINTS, axis=0)
    for k, s in enumerate(np.linspace(0.0, 1.0, POINTS)):
        poses[k, :3, 3] = T0[:3, 3] + s * dp
        poses[k, :3, :3] = T0[:3, :3] @ rotation_exp(s * w)
    return q0, poses


@pytest.mark.parametrize("name", ["arm6", "puma560"])
@pytest.mark.parametrize("seed", [1, 2, 3])
def test_path_ik_is_the_per_point_solvers_nearest_branch(name: str, seed: int) -> None:
    robot = ROBOTS[name]()
    rng = np.random.default_rng(seed)
    solved = 0
    for _ in range(PATHS):
        q0, poses = _line(robot, rng)
        q = ik_pieper_path(robot, poses, q0)
        # The reference: point by point, the per-point solver's first (nearest) solution.
        ref = [q0]
        try:
            for T in poses[1:]:
                ref.append(ik_pieper(robot, T, q_near=ref[-1])[0])
        except Exception:   # out of reach or limits somewhere: the path solver must defer
            assert q is None
            continue
        if q is None:       # a special case of the per-point solver (singular wrist, ...)
            continue
        solved += 1
        assert np.max(np.abs(q - np.array(ref))) < SAME_RAD
        for qk, T in zip(q, poses):
            assert np.max(np.abs(pose_error(T, robot.fk(qk)))) < POSE_TOL
    assert solved >= PATHS // 2


def test_every_branch_is_a_solution_of_the_pose() -> None:
    """Each real branch of raw_branches reaches its pose (fk), as the closed form promises."""
    robot = ROBOTS["arm6"]()
    _, poses = _line(robot, np.random.default_rng(7))
    raw, real = raw_branches(robot, poses)
    assert real.any(axis=1).all()
    for T, rows, ok in zip(poses, raw, real):
        for row in rows[ok]:
            assert np.max(np.abs(pose_error(T, robot.fk(row)))) < POSE_TOL


def test_a_wrist_singular_pose_is_left_to_the_per_point_solver() -> None:
    """q5 = 0 (axes 4 and 6 aligned): the per-point solver keeps q4 from its hint; the path
    solver says None instead of choosing."""
    robot = ROBOTS["arm6"]()
    q = np.array([0.3, -0.4, 0.5, 0.2, 0.0, 0.1])
    poses = np.stack([robot.fk(q), robot.fk(q)])
    assert raw_branches(robot, poses) is None
    assert ik_pieper_path(robot, poses, q) is None


@pytest.mark.parametrize("name", ["arm6", "puma560", "cylindrical", "cartesian"])
def test_jacobians_of_many_rows_are_fk_jacobian_of_each(name: str) -> None:
    robot = ROBOTS[name]()
    rng = np.random.default_rng(5)
    lim = robot.qlim if robot.qlim is not None else np.tile([-3.0, 3.0], (robot.n, 1))
    qs = rng.uniform(lim[:, 0], lim[:, 1], size=(25, robot.n))
    T, J = robot.fk_jacobian_many(qs)
    for qk, Tk, Jk in zip(qs, T, J):
        T1, J1 = robot.fk_jacobian(qk)
        assert np.allclose(Tk, T1, rtol=0.0, atol=1e-14)
        assert np.allclose(Jk, J1, rtol=0.0, atol=1e-14)


def test_without_joint_limits_the_nearest_two_pi_equivalent_is_taken() -> None:
    """No qlim: every joint is the 2 pi equivalent nearest the previous point, as per point."""
    robot = ROBOTS["puma560"]().with_qlim(None)
    rng = np.random.default_rng(11)
    limited = ROBOTS["puma560"]()
    for _ in range(4):
        q0, poses = _line(limited, rng)
        q0 = q0 + 2.0 * np.pi * np.array([1, 0, -1, 2, 0, 1])   # off the principal range
        q = ik_pieper_path(robot, poses, q0)
        ref = [q0]
        for T in poses[1:]:
            ref.append(ik_pieper(robot, T, q_near=ref[-1])[0])
        assert q is not None
        assert np.max(np.abs(q - np.array(ref))) < SAME_RAD
