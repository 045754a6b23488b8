"""DH tables of the textbook arm anatomies as DHRobot factories (lengths m, angles rad).

Tables from the lecture notes (DIRECT KINEMATICS: "Three-link planar arm", "Spherical arm",
"Anthropomorphic arm"; classification "Polar configuration", "Cylindrical configuration") and
Siciliano et al., Robotics (2009) sec. 2.9 for the cylindrical arm; the PUMA 560 from Corke &
Armstrong-Helouvry, "A search for consensus among model parameters reported for the PUMA 560
robot", ICRA 1994 (standard DH as in Corke's Robotics Toolbox, joint limits from Wang & Chen 1991).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from cell.kinematics.dh import DHLink, DHRobot

_DEG = math.pi / 180.0

# PUMA 560 standard DH (Corke & Armstrong-Helouvry 1994): d3 = 150.05 mm, a3 = 20.3 mm.
PUMA560_D = (0.0, 0.0, 0.15005, 0.4318, 0.0, 0.0)
PUMA560_A = (0.0, 0.4318, 0.0203, 0.0, 0.0, 0.0)
PUMA560_ALPHA = (math.pi / 2, 0.0, -math.pi / 2, math.pi / 2, -math.pi / 2, 0.0)
PUMA560_QLIM_DEG = ((-160, 160), (-110, 110), (-135, 135), (-266, 266), (-100, 100), (-266, 266))
# Corke's nominal non-singular "table top picking" configuration qn (rad).
PUMA560_QN = (0.0, math.pi / 4, math.pi, 0.0, math.pi / 4, 0.0)


def planar2_arm(L1: float, L2: float, base: ArrayLike = np.eye(4)) -> DHRobot:
    """Two-link planar arm: a = (L1, L2), alpha = d = 0; moves in the x-y plane of its base."""
    return DHRobot([DHLink(0.0, L1, 0.0), DHLink(0.0, L2, 0.0)], base=base, name="planar2")


def planar3_arm(L1: float, L2: float, L3: float, base: ArrayLike = np.eye(4)) -> DHRobot:
    """Three-link planar arm (notes' table: a_i = L_i, alpha_i = d_i = 0); phi = rotation about z."""
    return DHRobot([DHLink(0.0, L, 0.0) for L in (L1, L2, L3)], base=base, name="planar3")


def cylindrical_arm(
    d1: float = 0.5,
    stroke_z_m: tuple[float, float] = (0.0, 1.0),
    stroke_r_m: tuple[float, float] = (0.2, 1.0),
) -> DHRobot:
    """Cylindrical arm R-P-P: column rotation theta1, vertical slide d2, radial slide d3.

    Siciliano table 2.9: (a, alpha, d, theta) = (0, 0, d1, q1), (0, -pi/2, q2, 0), (0, 0, q3, 0).
    """
    links = [
        DHLink(d1, 0.0, 0.0),
        DHLink(0.0, 0.0, -math.pi / 2, prismatic=True),
        DHLink(0.0, 0.0, 0.0, prismatic=True),
    ]
    qlim = [(-math.pi, math.pi), stroke_z_m, stroke_r_m]
    return DHRobot(links, qlim=qlim, name="cylindrical")


def spherical_arm(d2: float = 0.1, stroke_m: tuple[float, float] = (0.2, 1.0)) -> DHRobot:
    """Polar (spherical) arm R-R-P of the notes: (0, -pi/2, 0, q1), (0, pi/2, d2, q2), (0, 0, q3, 0)."""
    links = [
        DHLink(0.0, 0.0, -math.pi / 2),
        DHLink(d2, 0.0, math.pi / 2),
        DHLink(0.0, 0.0, 0.0, prismatic=True),
    ]
    qlim = [(-math.pi, math.pi), (-math.pi, math.pi), stroke_m]
    return DHRobot(links, qlim=qlim, name="spherical")


def anthropomorphic_arm(a2: float = 0.45, a3: float = 0.45) -> DHRobot:
    """Anthropomorphic arm R-R-R of the notes: (0, pi/2, 0, q1), (a2, 0, 0, q2), (a3, 0, 0, q3)."""
    links = [DHLink(0.0, 0.0, math.pi / 2), DHLink(0.0, a2, 0.0), DHLink(0.0, a3, 0.0)]
    return DHRobot(links, name="anthropomorphic")


def puma560(with_limits: bool = True, base: ArrayLike = np.eye(4), tool: ArrayLike = np.eye(4)) -> DHRobot:
    """PUMA 560 with its published standard DH table (frame 0 at the shoulder)."""
    links = [DHLink(d, a, al) for d, a, al in zip(PUMA560_D, PUMA560_A, PUMA560_ALPHA)]
    qlim = np.array(PUMA560_QLIM_DEG, dtype=float) * _DEG if with_limits else None
    return DHRobot(links, base=base, tool=tool, qlim=qlim, name="puma560")


def cartesian_arm(
    stroke_z_m: tuple[float, float] = (0.0, 1.0),
    stroke_y_m: tuple[float, float] = (0.0, 1.0),
    stroke_x_m: tuple[float, float] = (0.0, 1.0),
) -> DHRobot:
    """Cartesian arm P-P-P: three perpendicular slides along z0, then y0, then x0 of the base.

    Spong, Hutchinson & Vidyasagar, Robot Modeling and Control (2006) sec. 3.3, cartesian
    manipulator: (a, alpha, d, theta) = (0, -pi/2, q1, 0), (0, -pi/2, q2, -pi/2), (0, 0, q3, 0).
    """
    links = [
        DHLink(0.0, 0.0, -math.pi / 2, prismatic=True),
        DHLink(0.0, 0.0, -math.pi / 2, offset=-math.pi / 2, prismatic=True),
        DHLink(0.0, 0.0, 0.0, prismatic=True),
    ]
    return DHRobot(links, qlim=[stroke_z_m, stroke_y_m, stroke_x_m], name="cartesian")
