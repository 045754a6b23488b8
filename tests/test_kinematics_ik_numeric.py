"""Damped least squares IK against closed forms (planar, cylindrical, arm6) and forward kinematics."""

from __future__ import annotations

import math

import numpy as np
import pytest

from cell.errors import UnreachableError
from cell.kinematics import arm6_robot, ik_numeric, planar3_ik
from cell.kinematics.arm_types import cylindrical_arm, planar3_arm, spherical_arm
from cell.kinematics.transforms import trans

SEEDS = range(12)
PLANAR_MASK = (1, 1, 0, 0, 0, 1)  # x, y and rotation about z
POSITION_MASK = (1, 1, 1, 0, 0, 0)
L1, L2, L3 = 0.6, 0.45, 0.2


def _wrapped(q: np.ndarray) -> np.ndarray:
    return np.remainder(q + math.pi, 2 * math.pi) - math.pi


@pytest.mark.parametrize("seed", SEEDS)
def test_planar3_with_orientation_lands_on_a_closed_form_branch(seed: int) -> None:
    rng = np.random.default_rng(seed)
    robot = planar3_arm(L1, L2, L3)
    q_true = rng.uniform(-math.pi, math.pi, 3)
    T = robot.fk(q_true)
    q = ik_numeric(robot, T, q_true + rng.normal(0, 0.3, 3), mask=PLANAR_MASK)
    branches = planar3_ik(L1, L2, L3, T[0, 3], T[1, 3], math.atan2(T[1, 0], T[0, 0]))
    assert min(np.max(np.abs(_wrapped(q - np.array(b)))) for b in branches) < 1e-8


@pytest.mark.parametrize("seed", SEEDS)
def test_cylindrical_arm_position_matches_closed_form(seed: int) -> None:
    rng = np.random.default_rng(seed)
    robot = cylindrical_arm(d1=0.5)
    q_true = rng.uniform(robot.qlim[:, 0] + 0.05, robot.qlim[:, 1] - 0.05)
    x, y, z = robot.fk(q_true)[:3, 3]
    # Siciliano's cylindrical arm: p = (-d3 sin q1, d3 cos q1, d1 + d2).
    q_closed = np.array([math.atan2(-x, y), z - 0.5, math.hypot(x, y)])
    q = robot.ik_numeric(robot.fk(q_true), robot.qlim.mean(axis=1), mask=POSITION_MASK)
    np.testing.assert_allclose(_wrapped(q - q_closed), 0.0, atol=1e-8)
    assert robot.within_limits(q)


@pytest.mark.parametrize("seed", SEEDS)
def test_spherical_arm_position_matches_notes_formula(seed: int) -> None:
    rng = np.random.default_rng(seed)
    d2 = 0.1
    robot = spherical_arm(d2=d2)
    q_true = rng.uniform(robot.qlim[:, 0] + 0.05, robot.qlim[:, 1] - 0.05)
    target = robot.fk(q_true)
    q = ik_numeric(robot, target, q_true + rng.normal(0, 0.2, 3) * [1, 1, 0.1], mask=POSITION_MASK)
    c1, s1, c2, s2, d3 = math.cos(q[0]), math.sin(q[0]), math.cos(q[1]), math.sin(q[1]), q[2]
    p_notes = np.array([c1 * s2 * d3 - s1 * d2, s1 * s2 * d3 + c1 * d2, c2 * d3])  # notes' T_3^0
    np.testing.assert_allclose(p_notes, target[:3, 3], atol=1e-9)


@pytest.mark.parametrize("seed", SEEDS)
def test_arm6_full_pose_matches_closed_form(seed: int) -> None:
    rng = np.random.default_rng(seed)
    robot = arm6_robot(tool=trans(0, 0, 0.15))
    q_true = rng.uniform(robot.qlim[:, 0] * 0.8, robot.qlim[:, 1] * 0.8)
    T = robot.fk(q_true)
    q = robot.ik_numeric(T, q_true + rng.normal(0, 0.1, 6))
    q_closed = robot.ik(T, q_near=q)[0]
    np.testing.assert_allclose(q, q_closed, atol=1e-8)


def test_arm6_position_only_reaches_point() -> None:
    robot = arm6_robot()
    target = trans(0.6, 0.2, 0.5)
    q = ik_numeric(robot, target, np.array([0, 0.3, 0.3, 0, 0.5, 0]), mask=POSITION_MASK)
    np.testing.assert_allclose(robot.fk(q)[:3, 3], target[:3, 3], atol=1e-10)


def test_out_of_reach_raises_with_residual() -> None:
    robot = arm6_robot()
    with pytest.raises(UnreachableError, match="residual"):
        ik_numeric(robot, trans(3.0, 0.0, 0.5), np.zeros(6), mask=POSITION_MASK)


def test_joint_limits_are_respected_when_target_needs_more_stroke() -> None:
    robot = cylindrical_arm(stroke_r_m=(0.2, 1.0))
    target = trans(0.0, 1.3, 0.8)  # radius 1.3 m beyond the 1.0 m stroke
    with pytest.raises(UnreachableError, match="position"):
        robot.ik_numeric(target, robot.qlim.mean(axis=1), mask=POSITION_MASK)


def test_bad_mask_is_rejected() -> None:
    with pytest.raises(ValueError, match="mask"):
        ik_numeric(arm6_robot(), np.eye(4), np.zeros(6), mask=(1, 1, 1))
