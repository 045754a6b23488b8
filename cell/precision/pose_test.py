"""The ISO 9283 pose test run on a RealRobot: 30 cycles to P1..P5, AP and RP per pose.

The controller knows only its own model of the robot (the nominal DH table, or an identified
one after calibration): it turns each commanded pose into joint values by inverse kinematics on
that model, so the difference between the model and the robot as built shows up as pose
accuracy, and the servo's quantisation and random error as pose repeatability.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from cell.kinematics.dh import DHRobot
from cell.kinematics.ik_numeric import ik_numeric
from cell.kinematics.ik_pieper import NoClosedFormError, ik_pieper
from cell.precision.iso9283 import CYCLE_ORDER, CYCLES, PoseCharacteristics, pose_characteristics
from cell.precision.real_robot import RealRobot

# Convergence of the numerical IK on a model without a closed form (an identified table), m / rad.
IK_TOL = 1e-12


@dataclass(frozen=True)
class PoseTest:
    """Commanded poses (5, 4, 4), joint commands (5, n), attained poses (cycles, 5, 4, 4) and the
    ISO 9283 figures of each pose."""

    commanded: NDArray[np.float64]
    q_commanded: NDArray[np.float64]
    attained: NDArray[np.float64]
    poses: tuple[PoseCharacteristics, ...]


def joint_commands(controller_model: DHRobot, poses: ArrayLike, q_near: ArrayLike,
                   closed_form_model: DHRobot | None = None) -> NDArray[np.float64]:
    """Joint values (k, n) that reach each pose (k, 4, 4) on `controller_model`.

    The closed form (Pieper) on `closed_form_model` (default the controller's model) picks the
    branch nearest q_near; when the controller's model has no closed form (an identified table
    with its axes no longer exactly at right angles) that solution is refined numerically on it.
    """
    reference = closed_form_model if closed_form_model is not None else controller_model
    out = []
    for T in np.asarray(poses, dtype=float):
        try:
            q = ik_pieper(reference, T, q_near)[0]
        except NoClosedFormError:
            q = ik_numeric(reference, T, q_near, tol=IK_TOL)
        if reference is not controller_model:
            q = ik_numeric(controller_model, T, q, tol=IK_TOL)
        out.append(q)
    return np.array(out)


def run_pose_test(real: RealRobot, q_commanded: ArrayLike, commanded: ArrayLike,
                  rng: np.random.Generator, cycles: int = CYCLES) -> PoseTest:
    """`cycles` cycles visiting the poses in ISO order; the figures per pose (P1..P5 order)."""
    q_cmd = np.asarray(q_commanded, dtype=float)
    poses = np.asarray(commanded, dtype=float)
    attained = np.empty((cycles, len(poses), 4, 4))
    for c in range(cycles):
        for k in CYCLE_ORDER:
            attained[c, k] = real.move(q_cmd[k], rng)
    figures = tuple(pose_characteristics(poses[k], attained[:, k]) for k in range(len(poses)))
    return PoseTest(commanded=poses, q_commanded=q_cmd, attained=attained, poses=figures)
