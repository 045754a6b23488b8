"""The lecture notes' planar closed forms against DH forward kinematics of the same arms."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

from cell.errors import UnreachableError
from cell.kinematics import planar2_fk, planar2_ik, planar3_fk, planar3_ik
from cell.kinematics.arm_types import planar2_arm, planar3_arm

L1, L2, L3 = 0.6, 0.45, 0.2  # link lengths (m), unequal so the annulus has a hole
SEEDS = range(25)


def _angle_diff(a: float, b: float) -> float:
    return abs(math.remainder(a - b, 2 * math.pi))


@pytest.mark.parametrize("seed", SEEDS)
def test_planar2_fk_equals_dh_fk(seed: int) -> None:
    th = np.random.default_rng(seed).uniform(-math.pi, math.pi, 2)
    x, y = planar2_fk(L1, L2, *th)
    T = planar2_arm(L1, L2).fk(th)
    assert (x, y) == pytest.approx((T[0, 3], T[1, 3]), abs=1e-15)


@pytest.mark.parametrize("seed", SEEDS)
def test_planar2_ik_both_elbows_round_trip(seed: int) -> None:
    th = np.random.default_rng(seed).uniform(-math.pi, math.pi, 2)
    robot = planar2_arm(L1, L2)
    T = robot.fk(th)
    branches = planar2_ik(L1, L2, T[0, 3], T[1, 3])
    assert len(branches) == 2
    assert branches[0][1] > 0 > branches[1][1]
    for b in branches:
        assert robot.fk(np.array(b))[:2, 3] == pytest.approx(T[:2, 3], abs=1e-12)
    assert any(_angle_diff(b[0], th[0]) + _angle_diff(b[1], th[1]) < 1e-9 for b in branches)


def test_planar2_cos_theta2_formula_of_the_notes() -> None:
    x, y = 0.7, 0.35
    cos_th2 = (x**2 + y**2 - L1**2 - L2**2) / (2 * L1 * L2)
    assert {round(math.cos(b[1]), 12) for b in planar2_ik(L1, L2, x, y)} == {round(cos_th2, 12)}


def test_planar2_stretched_arm_has_one_branch() -> None:
    assert planar2_ik(L1, L2, L1 + L2, 0.0) == [(0.0, 0.0)]


@pytest.mark.parametrize("x, by", [(L1 + L2 + 0.1, 0.1), (0.05, L1 - L2 - 0.05)])
def test_planar2_unreachable_says_by_how_much(x: float, by: float) -> None:
    with pytest.raises(UnreachableError) as info:
        planar2_ik(L1, L2, x, 0.0)
    reported = float(re.search(r"out of reach by ([-0-9.e]+) m", str(info.value)).group(1))
    assert reported == pytest.approx(by, abs=1e-6)


@pytest.mark.parametrize("seed", SEEDS)
def test_planar2_jacobian_eq_8_of_the_notes(seed: int) -> None:
    th1, th2 = np.random.default_rng(seed).uniform(-math.pi, math.pi, 2)
    J_notes = np.array(
        [
            [-L1 * math.sin(th1) - L2 * math.sin(th1 + th2), -L2 * math.sin(th1 + th2)],
            [L1 * math.cos(th1) + L2 * math.cos(th1 + th2), L2 * math.cos(th1 + th2)],
        ]
    )
    np.testing.assert_allclose(planar2_arm(L1, L2).jacobian(np.array([th1, th2]))[:2], J_notes, atol=1e-15)


@pytest.mark.parametrize("seed", SEEDS)
def test_planar3_fk_equals_dh_fk(seed: int) -> None:
    th = np.random.default_rng(seed).uniform(-math.pi, math.pi, 3)
    x, y, phi = planar3_fk(L1, L2, L3, *th)
    T = planar3_arm(L1, L2, L3).fk(th)
    assert (x, y) == pytest.approx((T[0, 3], T[1, 3]), abs=1e-15)
    assert _angle_diff(phi, math.atan2(T[1, 0], T[0, 0])) < 1e-14


@pytest.mark.parametrize("seed", SEEDS)
def test_planar3_ik_round_trips_with_orientation(seed: int) -> None:
    th = np.random.default_rng(seed).uniform(-math.pi, math.pi, 3)
    robot = planar3_arm(L1, L2, L3)
    T = robot.fk(th)
    phi = math.atan2(T[1, 0], T[0, 0])
    branches = planar3_ik(L1, L2, L3, T[0, 3], T[1, 3], phi)
    assert len(branches) == 2
    for b in branches:
        np.testing.assert_allclose(robot.fk(np.array(b)), T, atol=1e-12)
    assert any(sum(_angle_diff(bi, ti) for bi, ti in zip(b, th)) < 1e-9 for b in branches)


def test_planar3_unreachable_wrist_point() -> None:
    with pytest.raises(UnreachableError, match="wrist point"):
        planar3_ik(L1, L2, L3, L1 + L2 + L3 + 0.01, 0.0, 0.0)
