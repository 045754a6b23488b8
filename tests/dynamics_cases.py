"""Shared test helpers for the dynamics tests: random physical link parameters and states."""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from cell.kinematics import DHRobot
from cell.kinematics.transforms import rotation_exp


def random_inertia(rng: np.random.Generator, scale_kgm2: float = 0.05) -> np.ndarray:
    """A physical inertia tensor: R diag(p) R^T with principal moments obeying the triangle
    inequality (p_i <= p_j + p_k), R a random rotation."""
    while True:
        p = rng.uniform(0.1, 1.0, 3) * scale_kgm2
        if np.all(p <= np.sum(p) - p):
            break
    R = rotation_exp(rng.normal(size=3))
    return R @ np.diag(p) @ R.T


def with_random_dynamics(robot: DHRobot, seed: int) -> DHRobot:
    """A copy of `robot` whose links carry random mass (0.5-5 kg), COM (within 0.2 m of the
    frame origin) and inertia, all in their own DH frames."""
    rng = np.random.default_rng(seed)
    links = [
        dataclasses.replace(
            lk, m=float(rng.uniform(0.5, 5.0)), r=tuple(rng.uniform(-0.2, 0.2, 3)), I=random_inertia(rng)
        )
        for lk in robot.links
    ]
    return DHRobot(links, robot.base, robot.tool, robot.qlim, robot.name)


def random_state(robot: DHRobot, seed: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(q, qd, qdd): q inside the limits (or in [-pi, pi]), qd and qdd of order 1-2 per s."""
    rng = np.random.default_rng(seed)
    if robot.qlim is None:
        q = rng.uniform(-math.pi, math.pi, robot.n)
    else:
        q = rng.uniform(robot.qlim[:, 0], robot.qlim[:, 1])
    return q, rng.uniform(-2.0, 2.0, robot.n), rng.uniform(-3.0, 3.0, robot.n)


def cylinder_inertia(mass_kg: float, radius_m: float, length_m: float, axis: int) -> np.ndarray:
    """Solid cylinder about its centre: m r^2 / 2 about its axis, m (3 r^2 + l^2) / 12 across."""
    across = mass_kg * (3.0 * radius_m**2 + length_m**2) / 12.0
    diag = np.full(3, across)
    diag[axis] = mass_kg * radius_m**2 / 2.0
    return np.diag(diag)


def box_inertia(mass_kg: float, sx_m: float, sy_m: float, sz_m: float) -> np.ndarray:
    """Solid box about its centre: m (b^2 + c^2) / 12 about each axis."""
    return np.diag(mass_kg / 12.0 * np.array([sy_m**2 + sz_m**2, sx_m**2 + sz_m**2, sx_m**2 + sy_m**2]))
