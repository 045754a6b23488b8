"""Kinematic calibration of a RealRobot: measure, identify the DH errors, show AP before and after.

The procedure of the lecture notes ("Kinematic calibration"), as a cell would run it:
1. move the robot to l configurations (seeded, uniform in the middle RANGE_FRACTION of each
   joint's range) and record the joint values its encoders report (the commanded counts);
2. measure the measuring point at each with a laser tracker: the MuJoCo `tcp` site position plus
   normal noise of the stated standard deviation on each axis (the tracker registered to the base
   frame);
3. identify the DH parameter errors by least squares on the identification Jacobian
   (cell.precision.identification);
4. run the ISO 9283 pose test with the joint commands from the nominal model (before) and from the
   identified model (after).
The AP expected after calibration follows from the covariance of the identified parameters:
  sigma_k = s sqrt(trace(Phi_k (Phi_bar^T Phi_bar)^-1 Phi_k^T))
at pose k, with s the noise estimated from the residuals (s^2 = |r|^2 / (3 l - p), p parameters).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from cell.errors import CellError
from cell.kinematics.dh import DHRobot
from cell.precision.identification import Identification, identification_jacobian, identify, stacked_jacobian
from cell.precision.pose_test import PoseTest, joint_commands, run_pose_test
from cell.precision.real_robot import RealRobot

# Middle fraction of each joint's range the calibration configurations are drawn from (chosen: away
# from the joint stops, where a real robot's cables and hard stops load the joints).
RANGE_FRACTION = 0.8


@dataclass(frozen=True)
class Calibration:
    """Measurements, the identification and the pose test before and after."""

    q_measured: NDArray[np.float64]      # (l, n) joint values the encoders reported
    measured_p: NDArray[np.float64]      # (l, 3) tracker positions, m
    noise_m: float                       # tracker noise (standard deviation per axis), m
    identification: Identification
    before: PoseTest
    after: PoseTest
    expected_ap_after_m: NDArray[np.float64]  # (5,) sigma_k of the module docstring


def calibration_configurations(robot: DHRobot, count: int, rng: np.random.Generator) -> NDArray[np.float64]:
    """(count, n) joint values, uniform in the middle RANGE_FRACTION of each joint's range."""
    if robot.qlim is None:
        raise CellError(f"{robot.name}: calibration configurations need joint limits")
    mid = robot.qlim.mean(axis=1)
    half = 0.5 * RANGE_FRACTION * (robot.qlim[:, 1] - robot.qlim[:, 0])
    return mid + (2.0 * rng.random((count, robot.n)) - 1.0) * half


def measure(real: RealRobot, qs: ArrayLike, noise_m: float,
            rng: np.random.Generator) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """(encoder joint values (l, n), tracker positions (l, 3)) with the robot commanded to qs."""
    q_cmd = np.asarray(qs, dtype=float)
    counts = np.round(q_cmd / real.control_resolution) * real.control_resolution
    positions = np.array([real.move(q, rng)[:3, 3] for q in q_cmd])
    return counts, positions + rng.standard_normal(positions.shape) * noise_m


def expected_ap_m(result: Identification, robot: DHRobot, qs: ArrayLike,
                  q_poses: ArrayLike) -> NDArray[np.float64]:
    """sigma_k at each pose's joints q_poses (k, n) after identifying from measurements at qs."""
    keep = result.identifiable.ravel()
    phi = stacked_jacobian(robot, qs)[:, keep]
    dof = phi.shape[0] - phi.shape[1]
    s2 = result.residual_rms_after_m ** 2 * phi.shape[0] / max(dof, 1)
    cov = s2 * np.linalg.inv(phi.T @ phi)
    out = []
    for q in np.asarray(q_poses, dtype=float):
        phi_k = identification_jacobian(robot, q)[:, keep]
        out.append(float(np.sqrt(np.trace(phi_k @ cov @ phi_k.T))))
    return np.array(out)


def calibrate(nominal: DHRobot, real: RealRobot, poses: ArrayLike, q_near: ArrayLike, count: int,
              noise_m: float, rng: np.random.Generator, cycles: int) -> Calibration:
    """The whole procedure (module docstring) with `count` measured configurations."""
    if count < 1:
        raise CellError(f"calibrate: poses: expected at least 1 measured configuration, got {count}")
    if not np.isfinite(noise_m) or noise_m < 0.0:
        raise CellError(f"calibrate: noise: expected a standard deviation >= 0 m, got {noise_m}")
    qs = calibration_configurations(nominal, count, rng)
    q_read, measured = measure(real, qs, noise_m, rng)
    result = identify(nominal, q_read, measured)
    identified = result.robot(nominal)
    q_before = joint_commands(nominal, poses, q_near)
    q_after = joint_commands(identified, poses, q_near, closed_form_model=nominal)
    before = run_pose_test(real, q_before, poses, rng, cycles)
    after = run_pose_test(real, q_after, poses, rng, cycles)
    return Calibration(q_measured=q_read, measured_p=measured, noise_m=noise_m, identification=result,
                       before=before, after=after,
                       expected_ap_after_m=expected_ap_m(result, identified, q_read, q_after))
