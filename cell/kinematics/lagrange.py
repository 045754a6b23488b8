"""Inverse dynamics of a DHRobot by the Lagrange-Euler formulation, independent of Newton-Euler.

Fu, Gonzalez & Lee, Robotics: Control, Sensing, Vision and Intelligence (1987), sec. 3.2, in
4x4 homogeneous matrices. With ^bT_i = base A_1 ... A_i and the derivative operator Q_j of joint
j (revolute: the z-rotation generator; prismatic: the z-translation generator):
    U_ij  = d(^bT_i)/dq_j  = ^bT_{j-1} Q_j ^{j-1}T_i                      (j <= i, else 0)
    U_ijk = dU_ij/dq_k      = ^bT_{j-1} Q_j ^{j-1}T_{k-1} Q_k ^{k-1}T_i    (i >= k >= j)
                            = ^bT_{k-1} Q_k ^{k-1}T_{j-1} Q_j ^{j-1}T_i    (i >= j >= k)
    J_i = integral of r r^T dm over link i in frame i (pseudo-inertia; r = [x, y, z, 1])
The kinetic energy K = 1/2 qd^T D(q) qd gives the inertia matrix, its derivative and from them
the Christoffel symbols; the potential energy P = -sum m_j g . p_cj gives the gravity term:
    D_ik      = sum_{j >= max(i,k)} Tr(U_jk J_j U_ji^T)
    dD_ik/dq_m = sum_j Tr(U_jkm J_j U_ji^T) + Tr(U_jk J_j U_jim^T)
    h_i       = sum_{k,m} 1/2 (dD_ik/dq_m + dD_im/dq_k - dD_km/dq_i) qd_k qd_m
    c_i       = - sum_{j >= i} g^T U_ji J_j e_4      (g = [g_x, g_y, g_z, 0] in the base frame)
    tau       = D(q) qdd + h(q, qd) + c(q)
A payload at the tool adds its pseudo-inertia, carried into frame n by the tool transform
(J' = T J T^T), to link n's. Costs O(n^4) 4x4 products: for checks and teaching, not the cell.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from cell.kinematics.dh import DHLink, DHRobot
from cell.kinematics.payload import Payload

_Q_REVOLUTE = np.zeros((4, 4))
_Q_REVOLUTE[0, 1], _Q_REVOLUTE[1, 0] = -1.0, 1.0
_Q_PRISMATIC = np.zeros((4, 4))
_Q_PRISMATIC[2, 3] = 1.0


class LagrangeTerms(NamedTuple):
    """The terms of tau = D qdd + h + c at one state (units: kg m^2, N m; kg, N for prismatic)."""

    D: NDArray[np.float64]  # (n, n) inertia matrix
    dD: NDArray[np.float64]  # (n, n, n) dD[i, k, m] = dD_ik / dq_m
    h: NDArray[np.float64]  # (n,) Coriolis and centrifugal torques
    c: NDArray[np.float64]  # (n,) gravity torques


def pseudo_inertia(mass_kg: float, com_m: ArrayLike, inertia_com: ArrayLike) -> NDArray[np.float64]:
    """J = [[S, m r], [m r^T, m]] with S = integral r r^T dm = tr(I_c)/2 E - I_c + m r r^T."""
    r = np.asarray(com_m, dtype=float)
    Ic = np.asarray(inertia_com, dtype=float)
    J = np.empty((4, 4))
    J[:3, :3] = 0.5 * np.trace(Ic) * np.eye(3) - Ic + mass_kg * np.outer(r, r)
    J[:3, 3] = J[3, :3] = mass_kg * r
    J[3, 3] = mass_kg
    return J


def _link_pseudo_inertia(link: DHLink) -> NDArray[np.float64]:
    return pseudo_inertia(link.m, link.r_vec, link.I_mat)


def _derivatives(robot: DHRobot, q: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """U (n, n, 4, 4) with U[i, j] = U_{i+1, j+1}, and U3 (n, n, n, 4, 4) likewise."""
    n = robot.n
    T = robot.fk_all(q)  # T[i] = ^bT_i, i = 0..n
    Tinv = np.linalg.inv(T)
    Qs = [_Q_PRISMATIC if lk.prismatic else _Q_REVOLUTE for lk in robot.links]

    def rel(a: int, b: int) -> NDArray[np.float64]:
        """^aT_b for a <= b."""
        return Tinv[a] @ T[b]

    U = np.zeros((n, n, 4, 4))
    U3 = np.zeros((n, n, n, 4, 4))
    for i in range(1, n + 1):
        for j in range(1, i + 1):
            U[i - 1, j - 1] = T[j - 1] @ Qs[j - 1] @ rel(j - 1, i)
            for k in range(1, i + 1):
                lo, hi = (j, k) if k >= j else (k, j)
                U3[i - 1, j - 1, k - 1] = (
                    T[lo - 1] @ Qs[lo - 1] @ rel(lo - 1, hi - 1) @ Qs[hi - 1] @ rel(hi - 1, i)
                )
    return U, U3


def lagrange_terms(
    robot: DHRobot,
    q: ArrayLike,
    qd: ArrayLike,
    gravity: ArrayLike = (0.0, 0.0, -9.81),
    payload: Payload | None = None,
) -> LagrangeTerms:
    """D(q), dD/dq, h(q, qd) from the Christoffel symbols, and c(q), for one state."""
    n = robot.n
    q = np.asarray(q, dtype=float)
    qd = np.asarray(qd, dtype=float)
    if q.shape != (n,) or qd.shape != (n,):
        raise ValueError(f"{robot.name}: q and qd must have shape ({n},), got {q.shape}, {qd.shape}")
    U, U3 = _derivatives(robot, q)
    J = np.stack([_link_pseudo_inertia(lk) for lk in robot.links])
    if payload is not None:
        J[-1] += robot.tool @ pseudo_inertia(payload.mass_kg, payload.com, payload.inertia_mat) @ robot.tool.T
    # Tr(A J B^T) = sum_ab (A J)_ab B_ab; the zero blocks of U make the sums start at max(i, k).
    D = np.einsum("jkab,jbc,jiac->ik", U, J, U)
    dD = np.einsum("jkmab,jbc,jiac->ikm", U3, J, U) + np.einsum("jkab,jbc,jimac->ikm", U, J, U3)
    christoffel = 0.5 * (dD + np.swapaxes(dD, 1, 2) - np.transpose(dD, (2, 0, 1)))
    h = np.einsum("ikm,k,m->i", christoffel, qd, qd)
    g = np.zeros(4)
    g[:3] = np.asarray(gravity, dtype=float)
    c = -np.einsum("a,jiab,jb->i", g, U, J[:, :, 3])
    return LagrangeTerms(D=D, dD=dD, h=h, c=c)


def lagrange_euler(
    robot: DHRobot,
    q: ArrayLike,
    qd: ArrayLike,
    qdd: ArrayLike,
    gravity: ArrayLike = (0.0, 0.0, -9.81),
    payload: Payload | None = None,
) -> NDArray[np.float64]:
    """Joint torques tau = D(q) qdd + h(q, qd) + c(q), (n,), by Lagrange-Euler."""
    terms = lagrange_terms(robot, q, qd, gravity, payload)
    return terms.D @ np.asarray(qdd, dtype=float) + terms.h + terms.c
