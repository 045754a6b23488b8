"""The ISO 9283 pose test on arm6 as built in MuJoCo (cell.precision.pose_test, real_robot).

The MuJoCo tcp site of the robot as built against the DH forward kinematics of its table; with
no DH error AP stays within the quantisation bound; with the stated DH error AP is the
nominal-vs-real fk difference; RP of a quantisation-only servo stays below the spatial resolution.
"""

from __future__ import annotations

import numpy as np
import pytest

from cell.kinematics.ik_pieper import ik_pieper
from cell.precision.identification import dh_parameters, with_dh_parameters
from cell.precision.pose_test import joint_commands, run_pose_test
from cell.precision.real_robot import RealRobot, quantise
from cell.precision.resolution import spatial_resolution
from cell.precision.setup import arm6_precision_setup

SETUP = arm6_precision_setup()
SR = spatial_resolution(SETUP.nominal, SETUP.spec.encoder_counts, SETUP.spec.servo_error_counts)
Q_CMD = joint_commands(SETUP.nominal, SETUP.poses, SETUP.q_home)


def _robot(dh_error: np.ndarray, servo_counts: float | None = None) -> RealRobot:
    servo = SETUP.spec.servo_error_counts if servo_counts is None else np.full(6, servo_counts)
    return RealRobot(SETUP.nominal, dh_error, SETUP.control_resolution, servo)


@pytest.mark.parametrize("seed", [0, 1, 2, 3])
def test_mujoco_tcp_site_is_the_fk_of_the_table_as_built(seed: int) -> None:
    real = SETUP.real
    as_built = with_dh_parameters(SETUP.nominal, dh_parameters(SETUP.nominal) + SETUP.dh_error)
    q = SETUP.nominal.qlim[:, 0] + np.random.default_rng(seed).random(6) * np.ptp(SETUP.nominal.qlim, axis=1)
    assert real.tcp_pose(q) == pytest.approx(as_built.fk(q), abs=1e-12)
    assert not np.allclose(real.tcp_pose(q), SETUP.nominal.fk(q), atol=1e-4)


def test_servo_rests_inside_the_commanded_count() -> None:
    real = _robot(np.zeros((6, 4)), servo_counts=0.0)
    rng = np.random.default_rng(4)
    cr = SETUP.control_resolution
    q = np.array([real.joint_positions(Q_CMD[0], rng) for _ in range(2000)])
    assert np.all(np.abs(q - quantise(Q_CMD[0], cr)) <= 0.5 * cr * (1 + 1e-9))
    # uniform over one count: standard deviation CR / sqrt(12)
    assert q.std(axis=0) == pytest.approx(cr / np.sqrt(12), rel=0.1)
    noisy = _robot(np.zeros((6, 4)), servo_counts=2.0)
    q = np.array([noisy.joint_positions(Q_CMD[0], rng) for _ in range(2000)])
    assert q.std(axis=0) == pytest.approx(cr * np.sqrt(1 / 12 + 4.0), rel=0.1)


@pytest.mark.parametrize("seed", [1, 2])
def test_without_dh_error_ap_is_within_the_quantisation_bound(seed: int) -> None:
    test = run_pose_test(_robot(np.zeros((6, 4))), Q_CMD, SETUP.poses, np.random.default_rng(seed))
    for pose in test.poses:
        assert pose.ap_m <= SR.control_part_m
        assert pose.ap_m <= SR.accuracy_m
        assert pose.rp_m <= SR.spatial_resolution_m
        assert np.all(np.abs(pose.ap_abc_rad) < 1e-4)


@pytest.mark.parametrize("seed", [1, 2])
def test_repeatability_of_a_quantisation_only_servo_is_below_the_spatial_resolution(seed: int) -> None:
    real = _robot(SETUP.dh_error, servo_counts=0.0)
    test = run_pose_test(real, Q_CMD, SETUP.poses, np.random.default_rng(seed))
    quantisation_only = spatial_resolution(SETUP.nominal, SETUP.spec.encoder_counts, np.zeros(6))
    for pose in test.poses:
        assert 0.0 < pose.rp_m <= quantisation_only.spatial_resolution_m


def test_ap_is_the_difference_of_nominal_and_real_kinematics() -> None:
    # Independently: the exact joint values of each pose on the nominal table, then the DH fk of
    # the table as built at those joints; the barycentre differs from it by quantisation only.
    as_built = with_dh_parameters(SETUP.nominal, dh_parameters(SETUP.nominal) + SETUP.dh_error)
    test = run_pose_test(SETUP.real, Q_CMD, SETUP.poses, np.random.default_rng(7))
    for T, pose in zip(SETUP.poses, test.poses):
        q_exact = ik_pieper(SETUP.nominal, T, SETUP.q_home)[0]
        offset = as_built.fk(q_exact)[:3, 3] - T[:3, 3]
        assert np.linalg.norm(offset) > 5 * SR.control_part_m     # the DH error dominates
        assert np.linalg.norm(pose.ap_xyz_m - offset) <= SR.control_part_m
        assert pose.ap_m == pytest.approx(np.linalg.norm(offset), abs=SR.control_part_m)
        assert pose.rp_m <= SR.spatial_resolution_m


def test_the_same_seed_gives_the_same_figures() -> None:
    a = run_pose_test(SETUP.real, Q_CMD, SETUP.poses, np.random.default_rng(3), cycles=5)
    b = run_pose_test(SETUP.real, Q_CMD, SETUP.poses, np.random.default_rng(3), cycles=5)
    assert np.array_equal(a.attained, b.attained)
