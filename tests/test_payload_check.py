"""The payload check: torques along a planned move against the ratings, and the time scaling
that fits an overloaded move (checked with MuJoCo's inverse dynamics on the DH model with the
payload, and by finite differences of the slowed trajectory)."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from cell.kinematics import Payload, dh_model
from cell.kinematics.arm6 import load_arm6
from cell.kinematics.arm6_dynamics import arm6_dynamic_robot
from cell.payload_report import payload_section
from cell.trajectory import joint_move, linear_move
from cell.trajectory.payload_check import PayloadCheck
from cell.trajectory.time_scaled import time_scaled
from controllers.robot_jobs import Job, Move
from controllers.robot_planner import LoadLog, PlannedMove

ROBOT = arm6_dynamic_robot()
SPEC = load_arm6()
Q_FROM = np.array([0.3, 0.1, 0.4, 0.0, 1.07, 0.0])
Q_TO = np.array([-1.9, 0.5, -0.2, 1.2, 0.6, -2.0])
HEAVY = Payload(12.0, (0.0, 0.0, 0.12), np.diag([0.05, 0.05, 0.02]))


def _move():
    return joint_move(Q_FROM, Q_TO, SPEC.vmax, SPEC.amax)


def _mujoco_torques(traj, payload: Payload, t: np.ndarray | None = None) -> np.ndarray:
    """qfrc_inverse of the DH model carrying `payload` at times t of `traj` (default 500 Hz)."""
    model = dh_model(ROBOT, payload=payload)
    data = mujoco.MjData(model)
    if t is None:
        t = np.linspace(0.0, traj.duration, max(2, math.ceil(traj.duration * 500.0) + 1))
    q, qd, qdd = traj.evaluate(t)
    out = np.empty_like(q)
    for k in range(len(t)):
        data.qpos[:], data.qvel[:], data.qacc[:] = q[k], qd[k], qdd[k]
        mujoco.mj_inverse(model, data)
        out[k] = data.qfrc_inverse
    return out


def test_a_move_within_the_ratings_is_left_as_planned() -> None:
    traj = _move()
    check = PayloadCheck(ROBOT, SPEC.torque, Payload(1.0, (0.0, 0.0, 0.05)))
    fitted, load = check.fit(traj)
    assert fitted is traj and load.factor == 1.0 and load.fits
    peak = np.max(np.abs(_mujoco_torques(traj, check.payload, check.sample_times(traj))), axis=0)
    np.testing.assert_allclose(load.peak_torque_nm, peak, rtol=0, atol=1e-6)
    np.testing.assert_allclose(load.margin, 1.0 - peak / SPEC.torque, atol=1e-5)


def test_an_overloaded_move_is_slowed_until_it_just_fits() -> None:
    traj = _move()
    check = PayloadCheck(ROBOT, SPEC.torque, HEAVY)
    assert np.any(np.abs(_mujoco_torques(traj, HEAVY)) > SPEC.torque)  # over as planned
    fitted, load = check.fit(traj)
    assert load.fits and 1.0 < load.factor < 10.0
    assert fitted.duration == pytest.approx(load.factor * traj.duration)
    np.testing.assert_allclose(fitted.q_end, traj.q_end, atol=1e-12)
    tau = np.abs(_mujoco_torques(fitted, HEAVY, check.sample_times(fitted)))
    assert np.all(tau <= SPEC.torque * (1.0 + 1e-6))
    # Tight: the worst joint reaches its rating (to the sampling), so no slower than needed.
    assert np.max(tau / SPEC.torque) > 0.99


def test_gravity_alone_over_a_rating_cannot_be_fitted() -> None:
    traj = _move()
    check = PayloadCheck(ROBOT, SPEC.torque, Payload(80.0, (0.0, 0.0, 0.2)))
    fitted, load = check.fit(traj)
    assert fitted is traj and load.factor == 1.0 and not load.fits


def test_time_scaled_trajectory_by_finite_differences() -> None:
    """q_k(t) = q(t / k): qd_k and qdd_k equal central differences of q_k, and q_k(k t) = q(t)."""
    robot = ROBOT.with_tool(np.eye(4))
    T0 = robot.fk(Q_FROM)
    T1 = T0.copy()
    T1[:3, 3] += [0.05, -0.1, -0.08]
    for traj in (_move(), linear_move(robot, Q_FROM, T1, 1.0, 4.0, vmax=SPEC.vmax, amax=SPEC.amax)):
        k, h = 1.7, 1e-5
        slow = time_scaled(traj, k)
        for t in np.linspace(0.05, traj.duration - 0.05, 7) * k:
            q, qd, qdd = slow.at_time(t)
            qm, qp = slow.at_time(t - h)[0], slow.at_time(t + h)[0]
            np.testing.assert_allclose(q, traj.at_time(t / k)[0], atol=1e-12)
            np.testing.assert_allclose(qd, (qp - qm) / (2 * h), atol=1e-6)
            np.testing.assert_allclose(qdd, traj.at_time(t / k)[2] / k**2, atol=1e-9)


def test_payload_section_has_every_key_and_the_worst_margins() -> None:
    empty = payload_section(LoadLog(), None, SPEC.torque)
    keys = {"checked", "payload_kg", "payload_com_flange_m", "rated_torque_nm",
            "min_torque_margin", "torque_margin_per_job", "slowed_moves", "overloaded_moves"}
    assert set(empty) == keys and empty["slowed_moves"] == [] and empty["min_torque_margin"] is None
    check = PayloadCheck(ROBOT, SPEC.torque, HEAVY)
    traj = _move()
    fitted, load = check.fit(traj)
    log = LoadLog()
    job = Job("transfer", (Move("joint", "a"), Move("joint", "b")))
    small = joint_move(Q_TO, Q_TO + 0.05, SPEC.vmax, SPEC.amax)
    light = PayloadCheck(ROBOT, SPEC.torque, Payload(0.5)).fit(small)[1]
    assert light.factor == 1.0
    log.note(job, [PlannedMove(job.moves[0], fitted, 0.0, load),
                   PlannedMove(job.moves[1], small, 0.0, light)])
    section = payload_section(log, HEAVY, SPEC.torque)
    assert set(section) == keys and section["payload_kg"] == 12.0
    assert section["slowed_moves"] == [{"job": "transfer", "move": 1, "motion": "joint a",
                                        "factor": round(load.factor, 6)}]
    margin = section["torque_margin_per_job"]["transfer"]
    expected = np.minimum(load.margin, light.margin)
    np.testing.assert_allclose(margin["per_joint"], expected, atol=1e-6)
    assert margin["worst_joint"] == int(np.argmin(expected)) + 1
    assert section["min_torque_margin"] == pytest.approx(float(expected.min()), abs=1e-6)
