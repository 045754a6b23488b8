"""Dynamic parameters: DHLink(m, r, I) and Payload stay frozen and hashable and check their
input; payloads combine by the parallel-axis theorem; Lagrange-Euler's dD/dq equals central
differences of D(q); D(q) is symmetric positive definite."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from dynamics_cases import random_state, with_random_dynamics

from cell.kinematics import DHLink, Payload, arm6_robot, lagrange_terms
from cell.kinematics.arm_types import cylindrical_arm, spherical_arm
from cell.kinematics.payload import combine

H = 1e-6  # finite-difference step (rad or m)


def test_default_link_is_massless_and_hashable() -> None:
    link = DHLink(0.4, 0.05, -1.2)
    assert link.m == 0.0 and link.r == (0.0, 0.0, 0.0) and not link.has_mass
    heavy = DHLink(0.4, 0.05, -1.2, m=2.0, r=np.array([0.0, 0.1, 0.0]), I=np.diag([0.1, 0.2, 0.3]))
    assert isinstance(heavy.r, tuple) and isinstance(heavy.I[0], tuple)
    assert heavy == dataclasses.replace(link, m=2.0, r=(0, 0.1, 0), I=((0.1, 0, 0), (0, 0.2, 0), (0, 0, 0.3)))
    assert len({link, heavy, DHLink(0.4, 0.05, -1.2)}) == 2
    with pytest.raises(dataclasses.FrozenInstanceError):
        heavy.m = 3.0  # type: ignore[misc]


def test_massless_arm_needs_no_torque() -> None:
    robot = arm6_robot()
    q, qd, qdd = random_state(robot, 0)
    np.testing.assert_array_equal(robot.rne(q, qd, qdd), np.zeros(6))


@pytest.mark.parametrize(
    "kwargs",
    [
        {"m": -1.0},
        {"m": float("nan")},
        {"r": (0.0, 0.0)},
        {"I": np.eye(2)},
        {"I": [[1, 2, 0], [0, 1, 0], [0, 0, 1]]},
    ],
)
def test_link_rejects_bad_parameters(kwargs: dict) -> None:
    with pytest.raises(ValueError, match="DHLink"):
        DHLink(0.0, 0.1, 0.0, **kwargs)


def test_payload_rejects_bad_parameters() -> None:
    with pytest.raises(ValueError, match="mass_kg"):
        Payload(-0.1)
    with pytest.raises(ValueError, match="com_tool_m"):
        Payload(1.0, (0.0, 0.1))


def test_combine_two_point_masses_by_hand() -> None:
    """1 kg at x = +0.1 m and 3 kg at x = -0.1 m: 4 kg at x = -0.05 m; about that point
    Iyy = Izz = 1 (0.15)^2 + 3 (0.05)^2 = 0.03 kg m^2, Ixx = 0."""
    both = combine([Payload(1.0, (0.1, 0.0, 0.0)), Payload(3.0, (-0.1, 0.0, 0.0))])
    assert both.mass_kg == pytest.approx(4.0)
    np.testing.assert_allclose(both.com, [-0.05, 0.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(both.inertia_mat, np.diag([0.0, 0.03, 0.03]), atol=1e-15)


@pytest.mark.parametrize(
    "factory", [arm6_robot, spherical_arm, cylindrical_arm], ids=["arm6", "polar", "cylindrical"]
)
@pytest.mark.parametrize("seed", range(2))
def test_lagrange_dD_equals_central_differences(factory, seed: int) -> None:
    robot = with_random_dynamics(factory(), seed)
    q, qd, _ = random_state(robot, seed + 10)
    load = Payload(1.2, (0.0, 0.02, 0.1))
    terms = lagrange_terms(robot, q, qd, payload=load)
    for m in range(robot.n):
        step = np.zeros(robot.n)
        step[m] = H
        plus = lagrange_terms(robot, q + step, qd, payload=load).D
        minus = lagrange_terms(robot, q - step, qd, payload=load).D
        fd = (plus - minus) / (2 * H)
        np.testing.assert_allclose(terms.dD[:, :, m], fd, rtol=0, atol=1e-7)


@pytest.mark.parametrize("seed", range(3))
def test_inertia_symmetric_positive_definite(seed: int) -> None:
    robot = with_random_dynamics(arm6_robot(), seed)
    q, _, _ = random_state(robot, seed)
    D = robot.inertia(q, payload=Payload(3.0, (0.0, 0.0, 0.1)))
    np.testing.assert_allclose(D, D.T, rtol=0, atol=1e-12)
    assert np.all(np.linalg.eigvalsh(D) > 0.0)
