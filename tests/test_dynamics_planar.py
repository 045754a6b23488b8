"""The two-link planar manipulator worked by its closed-form dynamic equations, against
DHRobot.rne and Lagrange-Euler (the arm moves in a vertical plane: gravity along -y of the base).

Closed forms:
- links with centre of mass at lc_i from the joint and inertia I_i about it (Spong, Hutchinson &
  Vidyasagar, Robot Modeling and Control, 2006, sec. 7.4, two-link planar elbow manipulator):
    d11 = m1 lc1^2 + m2 (l1^2 + lc2^2 + 2 l1 lc2 c2) + I1 + I2,  d12 = m2 (lc2^2 + l1 lc2 c2) + I2,
    d22 = m2 lc2^2 + I2,  h = -m2 l1 lc2 s2,
    phi1 = (m1 lc1 + m2 l1) g c1 + m2 lc2 g c12,  phi2 = m2 lc2 g c12,
    tau1 = d11 qdd1 + d12 qdd2 + 2 h qd1 qd2 + h qd2^2 + phi1,
    tau2 = d12 qdd1 + d22 qdd2 - h qd1^2 + phi2;
- uniform rods of equal length l (Fu, Gonzalez & Lee, Robotics, 1987, sec. 3.2.6):
    tau1 = (m1/3 + 4 m2/3 + m2 c2) l^2 qdd1 + (m2/3 + m2 c2/2) l^2 qdd2 - m2 s2 l^2 qd1 qd2
           - m2 s2 l^2 qd2^2 / 2 + (m1/2 + m2) g l c1 + m2 g l c12 / 2,
    tau2 = (m2/3 + m2 c2/2) l^2 qdd1 + m2 l^2 qdd2 / 3 + m2 s2 l^2 qd1^2 / 2 + m2 g l c12 / 2;
- point masses at the link ends (Craig, Introduction to Robotics, 3rd ed., example 6.6).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from cell.kinematics import DHLink, DHRobot, Payload, lagrange_euler

G_MPS2 = 9.81
GRAVITY = (0.0, -G_MPS2, 0.0)  # the arm's plane is x-y of its base, y up


def two_link(  # noqa: PLR0913 (the closed form's parameters)
    m1: float, m2: float, l1: float, l2: float, lc1: float, lc2: float, I1: float, I2: float
) -> DHRobot:
    """DH frame i sits at the far end of link i, x_i along the link: the centre of mass at lc_i
    from joint i is at r_i = (lc_i - l_i, 0, 0); I_i is about z through the centre of mass."""
    def link(m: float, length: float, lc: float, izz: float) -> DHLink:
        return DHLink(0.0, length, 0.0, m=m, r=(lc - length, 0.0, 0.0), I=np.diag([0.0, izz, izz]))

    return DHRobot([link(m1, l1, lc1, I1), link(m2, l2, lc2, I2)], name="planar2")


def spong_tau(p: dict[str, float], q, qd, qdd) -> np.ndarray:
    m1, m2, l1, lc1, lc2, I1, I2 = (p[k] for k in ("m1", "m2", "l1", "lc1", "lc2", "I1", "I2"))
    c1, c2, c12, s2 = math.cos(q[0]), math.cos(q[1]), math.cos(q[0] + q[1]), math.sin(q[1])
    d11 = m1 * lc1**2 + m2 * (l1**2 + lc2**2 + 2 * l1 * lc2 * c2) + I1 + I2
    d12 = m2 * (lc2**2 + l1 * lc2 * c2) + I2
    d22 = m2 * lc2**2 + I2
    h = -m2 * l1 * lc2 * s2
    phi1 = (m1 * lc1 + m2 * l1) * G_MPS2 * c1 + m2 * lc2 * G_MPS2 * c12
    phi2 = m2 * lc2 * G_MPS2 * c12
    tau1 = d11 * qdd[0] + d12 * qdd[1] + 2 * h * qd[0] * qd[1] + h * qd[1] ** 2 + phi1
    tau2 = d12 * qdd[0] + d22 * qdd[1] - h * qd[0] ** 2 + phi2
    return np.array([tau1, tau2])


def _state(seed: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    return rng.uniform(-math.pi, math.pi, 2), rng.uniform(-3, 3, 2), rng.uniform(-5, 5, 2)


SPONG = {"m1": 3.0, "m2": 2.0, "l1": 0.6, "l2": 0.45, "lc1": 0.25, "lc2": 0.2, "I1": 0.09, "I2": 0.035}


@pytest.mark.parametrize("seed", range(8))
def test_two_link_with_centres_of_mass_spong(seed: int) -> None:
    p = SPONG
    robot = two_link(p["m1"], p["m2"], p["l1"], p["l2"], p["lc1"], p["lc2"], p["I1"], p["I2"])
    q, qd, qdd = _state(seed)
    expected = spong_tau(p, q, qd, qdd)
    np.testing.assert_allclose(robot.rne(q, qd, qdd, GRAVITY), expected, rtol=0, atol=1e-10)
    np.testing.assert_allclose(lagrange_euler(robot, q, qd, qdd, GRAVITY), expected, rtol=0, atol=1e-10)


@pytest.mark.parametrize("seed", range(8))
def test_two_link_uniform_rods_fu(seed: int) -> None:
    m1, m2, L = 4.0, 2.5, 0.5
    robot = two_link(m1, m2, L, L, L / 2, L / 2, m1 * L**2 / 12, m2 * L**2 / 12)
    q, qd, qdd = _state(seed)
    c1, c2, c12, s2 = math.cos(q[0]), math.cos(q[1]), math.cos(q[0] + q[1]), math.sin(q[1])
    g = G_MPS2
    tau1 = ((m1 / 3 + 4 * m2 / 3 + m2 * c2) * L**2 * qdd[0] + (m2 / 3 + m2 * c2 / 2) * L**2 * qdd[1]
            - m2 * s2 * L**2 * qd[0] * qd[1] - m2 * s2 * L**2 * qd[1] ** 2 / 2
            + (m1 / 2 + m2) * g * L * c1 + m2 * g * L * c12 / 2)
    tau2 = ((m2 / 3 + m2 * c2 / 2) * L**2 * qdd[0] + m2 * L**2 * qdd[1] / 3
            + m2 * s2 * L**2 * qd[0] ** 2 / 2 + m2 * g * L * c12 / 2)
    np.testing.assert_allclose(robot.rne(q, qd, qdd, GRAVITY), [tau1, tau2], rtol=0, atol=1e-10)
    np.testing.assert_allclose(lagrange_euler(robot, q, qd, qdd, GRAVITY), [tau1, tau2], rtol=0, atol=1e-10)


@pytest.mark.parametrize("seed", range(8))
def test_two_link_point_masses_at_the_ends_craig(seed: int) -> None:
    """Craig's masses at the distal ends, the second one given as a payload at the tool."""
    m1, m2, l1, l2 = 2.0, 1.5, 0.4, 0.3
    robot = DHRobot([DHLink(0.0, l1, 0.0, m=m1), DHLink(0.0, l2, 0.0)], name="planar2")
    q, qd, qdd = _state(seed)
    c1, c2, s2, c12 = math.cos(q[0]), math.cos(q[1]), math.sin(q[1]), math.cos(q[0] + q[1])
    g = G_MPS2
    tau1 = (m2 * l2**2 * (qdd[0] + qdd[1]) + m2 * l1 * l2 * c2 * (2 * qdd[0] + qdd[1])
            + (m1 + m2) * l1**2 * qdd[0] - m2 * l1 * l2 * s2 * qd[1] ** 2
            - 2 * m2 * l1 * l2 * s2 * qd[0] * qd[1] + m2 * l2 * g * c12 + (m1 + m2) * l1 * g * c1)
    tau2 = (m2 * l1 * l2 * c2 * qdd[0] + m2 * l1 * l2 * s2 * qd[0] ** 2 + m2 * l2 * g * c12
            + m2 * l2**2 * (qdd[0] + qdd[1]))
    load = Payload(m2)
    np.testing.assert_allclose(robot.rne(q, qd, qdd, GRAVITY, load), [tau1, tau2], rtol=0, atol=1e-10)
    tau_le = lagrange_euler(robot, q, qd, qdd, GRAVITY, load)
    np.testing.assert_allclose(tau_le, [tau1, tau2], rtol=0, atol=1e-10)


def test_two_link_held_horizontal_by_hand() -> None:
    """Stretched out horizontally at rest: tau1 = g (m1 lc1 + m2 (l1 + lc2)), tau2 = g m2 lc2."""
    p = SPONG
    robot = two_link(p["m1"], p["m2"], p["l1"], p["l2"], p["lc1"], p["lc2"], p["I1"], p["I2"])
    tau = robot.gravload(np.zeros(2), GRAVITY)
    assert tau[0] == pytest.approx(9.81 * (3.0 * 0.25 + 2.0 * (0.6 + 0.2)))  # 23.0445 N m
    assert tau[1] == pytest.approx(9.81 * 2.0 * 0.2)  # 3.924 N m
