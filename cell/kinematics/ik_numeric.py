"""Numerical inverse kinematics by damped least squares (Levenberg-Marquardt, adaptive damping).

For chains without a closed form (the notes' 3-link planar arm with orientation, cylindrical and
polar arms) or as a refinement. Each step solves
  (J_W^T J_W + lambda I) dq = J_W^T e_W,   e = [p* - p; log(R* R^T)],  J_W = W J,  e_W = W e
(Wampler 1986; Chan & Lawrence 1988), accepts it when the weighted error drops (then lambda /= 3)
and otherwise rejects it and raises lambda tenfold. q stays clamped into qlim.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from cell.errors import UnreachableError
from cell.kinematics.dh import DHRobot
from cell.kinematics.transforms import pose_error

# Initial damping relative to the largest diagonal entry of J_W^T J_W (dimensionless).
_LAMBDA0_REL = 1e-3
# Damping factors on success / failure of a step (Nielsen 1999 uses similar ratios).
_LAMBDA_DOWN = 3.0
_LAMBDA_UP = 10.0
# Damping bounds relative to the scale of J_W^T J_W: below, Gauss-Newton; above, the search stalled.
_LAMBDA_MIN_REL = 1e-15
_LAMBDA_MAX_REL = 1e12


def ik_numeric(
    robot: DHRobot,
    T: ArrayLike,
    q0: ArrayLike,
    mask: ArrayLike | None = None,
    tol: float = 1e-10,
    max_iter: int = 200,
) -> NDArray[np.float64]:
    """Joint vector q with robot.fk(q) = T on the axes weighted by mask, starting from q0.

    mask: 6 non-negative weights on the error [x, y, z, rx, ry, rz] (world frame; m and rad),
    e.g. (1, 1, 0, 0, 0, 1) for a planar task with orientation, (1, 1, 1, 0, 0, 0) for position
    only; default all ones. Converged when |W e| < tol. Raises UnreachableError with the final
    residual when it does not converge in max_iter iterations (accepted or rejected steps).
    """
    W = np.ones(6) if mask is None else np.asarray(mask, dtype=float)
    if W.shape != (6,) or np.any(W < 0.0):
        raise ValueError(f"mask must be 6 non-negative weights [x, y, z, rx, ry, rz], got {W.tolist()}")
    T_target = np.asarray(T, dtype=float)
    q = robot.clip_to_limits(q0)
    if q.shape != (robot.n,):
        raise ValueError(f"{robot.name}: q0 must have shape ({robot.n},), got {q.shape}")
    T_q, J = robot.fk_jacobian(q)
    e = W * pose_error(T_target, T_q)
    cost = float(e @ e)
    lam = None
    eye = np.eye(robot.n)
    for _ in range(max_iter):
        if np.sqrt(cost) < tol:
            return q
        Jw = W[:, None] * J
        H = Jw.T @ Jw
        scale = max(float(np.max(np.diag(H))), 1e-12)
        if lam is None:
            lam = _LAMBDA0_REL * scale
        dq = np.linalg.solve(H + lam * eye, Jw.T @ e)
        q_new = robot.clip_to_limits(q + dq)
        T_new, J_new = robot.fk_jacobian(q_new)
        e_new = W * pose_error(T_target, T_new)
        cost_new = float(e_new @ e_new)
        if cost_new < cost:
            q, J, e, cost = q_new, J_new, e_new, cost_new
            lam = max(lam / _LAMBDA_DOWN, _LAMBDA_MIN_REL * scale)
        else:
            lam *= _LAMBDA_UP
            if lam > _LAMBDA_MAX_REL * scale:
                break
    if np.sqrt(cost) < tol:
        return q
    raise UnreachableError(
        f"{robot.name}: numerical IK did not converge: weighted residual {np.sqrt(cost):.3e} "
        f"(position {np.linalg.norm(e[:3]):.3e} m, orientation {np.linalg.norm(e[3:]):.3e} rad) "
        f"> tol {tol:g} at q = {np.round(q, 4).tolist()}"
    )
