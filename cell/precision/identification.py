"""Least-squares identification of DH parameter errors (lecture notes, "Kinematic calibration").

The direct kinematics as a function of all parameters, x = k(a, alpha, d, theta); near the
nominal parameters zeta_n a small parameter error moves the measured tool position by
  Delta x = dk/da Delta a + dk/dalpha Delta alpha + dk/dd Delta d + dk/dtheta Delta theta
          = Phi(zeta_n) Delta zeta
and l measurements stacked give Delta x_bar = Phi_bar Delta zeta, solved as
  Delta zeta = (Phi_bar^T Phi_bar)^-1 Phi_bar^T Delta x_bar
(here by a least-squares solve of the column-scaled system, iterated as Gauss-Newton from the
nominal parameters until the step vanishes).

Phi is analytic, per link i with frame i-1 = (o_{i-1}, z_{i-1}), frame i = (o_i, x_i) and the
measured point p (position rows; orientation rows for pose measurements):
  d_i: z_{i-1}, 0          offset_i: z_{i-1} x (p - o_{i-1}), z_{i-1}
  a_i: x_i, 0              alpha_i:  x_i x (p - o_i), x_i
since A_i = Rz(theta) Tz(d) Tx(a) Rx(alpha): d and theta move along and about z_{i-1}, a and
alpha along and about x_i. Parameters whose columns are linearly dependent on earlier ones (a
rank test of the unit-scaled columns, in the order d, a, alpha, offset of links 1..n) cannot be
told apart by the measurements; they are left at their nominal values and reported.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import ArrayLike, NDArray

from cell.errors import CellError
from cell.kinematics.dh import DHRobot

PARAMETERS = ("d", "a", "alpha", "offset")   # per link, in this order; m, m, rad, rad
# A column is dependent when the smallest singular value of the unit-scaled kept columns with
# it falls below this (dimensionless; round-off of exactly dependent columns is ~1e-15).
RANK_TOL = 1e-7
# Gauss-Newton: stop when the scaled step is below this (m-equivalent), or after MAX_ITER steps.
STEP_TOL = 1e-12
MAX_ITER = 20


@dataclass(frozen=True)
class Identification:
    """Result of the identification: parameters as (n, 4) arrays [d, a, alpha, offset] per link."""

    identified: NDArray[np.float64]       # the identified parameters
    error: NDArray[np.float64]            # identified - nominal
    identifiable: NDArray[np.bool_]       # (n, 4) False where the column is dependent
    std_per_noise: NDArray[np.float64]    # (n, 4) std of each identified error per 1 m of
                                          # measurement noise (sqrt diag (Phi^T Phi)^-1); 0 if dropped
    residual_rms_before_m: float          # rms of measured - nominal prediction
    residual_rms_after_m: float           # rms of measured - identified prediction
    iterations: int

    def robot(self, nominal: DHRobot) -> DHRobot:
        """The nominal robot with the identified DH parameters."""
        return with_dh_parameters(nominal, self.identified)


def parameter_names(n: int) -> list[str]:
    """['d1', 'a1', 'alpha1', 'offset1', 'd2', ...] in the order of the flattened (n, 4) arrays."""
    return [f"{p}{i + 1}" for i in range(n) for p in PARAMETERS]


def dh_parameters(robot: DHRobot) -> NDArray[np.float64]:
    """(n, 4) [d, a, alpha, offset] of every link."""
    return np.array([[lk.d, lk.a, lk.alpha, lk.offset] for lk in robot.links])


def with_dh_parameters(robot: DHRobot, params: ArrayLike) -> DHRobot:
    """A copy of `robot` (base, tool, limits, joint kinds, masses) with other DH parameters (n, 4)."""
    p = np.asarray(params, dtype=float)
    if p.shape != (robot.n, 4):
        raise ValueError(f"{robot.name}: DH parameters must be ({robot.n}, 4), got {p.shape}")
    links = [replace(lk, d=float(row[0]), a=float(row[1]), alpha=float(row[2]), offset=float(row[3]))
             for lk, row in zip(robot.links, p)]
    return DHRobot(links, robot.base, robot.tool, robot.qlim, robot.name)


def identification_jacobian(robot: DHRobot, q: ArrayLike, orientation: bool = False) -> NDArray[np.float64]:
    """Phi (3 or 6, 4n): d(tool position[, orientation]) / d(d, a, alpha, offset of each link) at q."""
    frames = robot.fk_all(q)
    p = (frames[-1] @ robot.tool)[:3, 3]
    z_prev, o_prev = frames[:-1, :3, 2], frames[:-1, :3, 3]
    x_i, o_i = frames[1:, :3, 0], frames[1:, :3, 3]
    rows = 6 if orientation else 3
    phi = np.zeros((rows, robot.n, 4))
    phi[:3, :, 0] = z_prev.T
    phi[:3, :, 1] = x_i.T
    phi[:3, :, 2] = np.cross(x_i, p - o_i).T
    phi[:3, :, 3] = np.cross(z_prev, p - o_prev).T
    if orientation:
        phi[3:, :, 2] = x_i.T
        phi[3:, :, 3] = z_prev.T
    return phi.reshape(rows, 4 * robot.n)


def stacked_jacobian(robot: DHRobot, qs: ArrayLike, orientation: bool = False) -> NDArray[np.float64]:
    """Phi_bar: the identification Jacobians at the l configurations qs (l, n), stacked."""
    return np.vstack([identification_jacobian(robot, q, orientation) for q in np.asarray(qs, dtype=float)])


def identifiable_columns(phi: ArrayLike, rank_tol: float = RANK_TOL) -> NDArray[np.bool_]:
    """Mask of the columns kept, in order: each one that is not (near) a combination of those
    already kept (smallest singular value of the unit-scaled kept set >= rank_tol)."""
    phi = np.asarray(phi, dtype=float)
    norms = np.linalg.norm(phi, axis=0)
    keep = np.zeros(phi.shape[1], dtype=bool)
    if not np.any(norms > 0.0):
        return keep
    floor = rank_tol * float(norms.max())
    for j in range(phi.shape[1]):
        if norms[j] <= floor:
            continue
        trial = keep.copy()
        trial[j] = True
        unit = phi[:, trial] / norms[trial]
        if np.linalg.svd(unit, compute_uv=False)[-1] >= rank_tol:
            keep = trial
    return keep


def _predict(robot: DHRobot, qs: NDArray[np.float64]) -> NDArray[np.float64]:
    """Tool positions at qs, flattened (3 l,)."""
    return robot.fk_many(qs)[:, :3, 3].ravel()


def identify(nominal: DHRobot, qs: ArrayLike, measured_p: ArrayLike) -> Identification:
    """Identify the DH parameters from tool positions measured_p (l, 3) at joint values qs (l, n)."""
    qs = np.asarray(qs, dtype=float)
    measured = np.asarray(measured_p, dtype=float)
    if qs.ndim != 2 or qs.shape[1] != nominal.n or measured.shape != (len(qs), 3):
        raise CellError(f"{nominal.name}: identification needs qs (l, {nominal.n}) and positions "
                        f"(l, 3), got {qs.shape} and {measured.shape}")
    if 3 * len(qs) < 4 * nominal.n:
        raise CellError(f"{nominal.name}: {len(qs)} measured positions give {3 * len(qs)} equations "
                        f"for {4 * nominal.n} DH parameters; measure at least {-(-4 * nominal.n // 3)}")
    zeta_n = dh_parameters(nominal).ravel()
    keep = identifiable_columns(stacked_jacobian(nominal, qs))
    zeta = zeta_n.copy()
    target = measured.ravel()
    rms_before = float(np.sqrt(np.mean((target - _predict(nominal, qs)) ** 2)))
    iterations = 0
    for iterations in range(1, MAX_ITER + 1):
        robot = with_dh_parameters(nominal, zeta.reshape(-1, 4))
        phi = stacked_jacobian(robot, qs)[:, keep]
        scale = np.linalg.norm(phi, axis=0)
        step, *_ = np.linalg.lstsq(phi / scale, target - _predict(robot, qs), rcond=None)
        zeta[keep] += step / scale
        if float(np.linalg.norm(step)) < STEP_TOL:
            break
    robot = with_dh_parameters(nominal, zeta.reshape(-1, 4))
    phi = stacked_jacobian(robot, qs)[:, keep]
    std = np.zeros_like(zeta)
    std[keep] = np.sqrt(np.diag(np.linalg.inv(phi.T @ phi)))
    rms_after = float(np.sqrt(np.mean((target - _predict(robot, qs)) ** 2)))
    return Identification(
        identified=zeta.reshape(-1, 4), error=(zeta - zeta_n).reshape(-1, 4),
        identifiable=keep.reshape(-1, 4), std_per_noise=std.reshape(-1, 4),
        residual_rms_before_m=rms_before, residual_rms_after_m=rms_after, iterations=iterations)
