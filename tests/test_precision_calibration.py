"""Kinematic calibration of arm6 as built (cell.precision.calibration), measured in MuJoCo.

The identified DH errors equal the injected ones (exactly without noise and quantisation,
within their standard deviation with noise), and AP after calibration falls to the bound that
the measurement noise and the servo's resolution leave.
"""

from __future__ import annotations

import numpy as np
import pytest

from cell.errors import CellError
from cell.precision.calibration import calibrate
from cell.precision.real_robot import RealRobot
from cell.precision.resolution import control_resolution, spatial_resolution
from cell.precision.setup import arm6_precision_setup

SETUP = arm6_precision_setup()
SR = spatial_resolution(SETUP.nominal, SETUP.spec.encoder_counts, SETUP.spec.servo_error_counts)
NOISE_M = 2e-5   # 0.02 mm per axis


def _identifiable_error(seed: int) -> np.ndarray:
    """The spec's error sizes on every parameter but d3 and offset6 (dependent from positions)."""
    rng = np.random.default_rng(seed)
    sd = np.array([SETUP.spec.dh_length_error_m] * 2 + [SETUP.spec.dh_angle_error_rad] * 2)
    error = rng.standard_normal((6, 4)) * sd
    error[2, 0] = error[5, 3] = 0.0
    return error


def _calibrate(real: RealRobot, count: int, noise_m: float, seed: int, cycles: int = 30):
    return calibrate(SETUP.nominal, real, SETUP.poses, SETUP.q_home, count, noise_m,
                     np.random.default_rng(seed), cycles)


def test_exact_measurements_identify_the_injected_errors() -> None:
    # Encoders of 2^40 counts and a noiseless servo and tracker: only the DH error is left.
    counts = np.full(6, 2.0 ** 40)
    error = _identifiable_error(5)
    real = RealRobot(SETUP.nominal, error, control_resolution(SETUP.nominal, counts), np.zeros(6))
    cal = _calibrate(real, 30, 0.0, 6, cycles=2)
    assert cal.identification.error == pytest.approx(error, abs=1e-9)
    assert max(p.ap_m for p in cal.after.poses) < 1e-9
    assert min(p.ap_m for p in cal.before.poses) > 1e-4


@pytest.mark.parametrize("seed", [1, 2])
def test_identified_errors_are_the_injected_ones_within_the_noise(seed: int) -> None:
    error = _identifiable_error(seed)
    real = RealRobot(SETUP.nominal, error, SETUP.control_resolution, SETUP.spec.servo_error_counts)
    count = 60
    cal = _calibrate(real, count, NOISE_M, seed + 10, cycles=2)
    ident = cal.identification
    keep = ident.identifiable
    # the noise the fit saw: the tracker's and the servo's, from the residual (3 l - 22 dof)
    s = ident.residual_rms_after_m * np.sqrt(3 * count / (3 * count - keep.sum()))
    assert NOISE_M * 0.8 < s < NOISE_M * 1.5
    assert np.all(np.abs(ident.error - error)[keep] <= 4.5 * s * ident.std_per_noise[keep])
    assert np.all(ident.error[~keep] == 0.0)


@pytest.mark.parametrize("seed", [1, 3])
def test_ap_improves_to_what_noise_and_resolution_leave(seed: int) -> None:
    cal = _calibrate(SETUP.real, 50, NOISE_M, seed)
    before = np.array([p.ap_m for p in cal.before.poses])
    after = np.array([p.ap_m for p in cal.after.poses])
    # after: the identified model's error at the pose (expected sigma_k, 3 sigma) plus at most
    # the accuracy that the servo's resolution allows (half the spatial resolution)
    assert np.all(after <= 3 * cal.expected_ap_after_m + SR.accuracy_m)
    assert np.all(after <= 3 * NOISE_M + SR.accuracy_m)
    assert np.all(before > 2 * (3 * NOISE_M + SR.accuracy_m))
    assert before.max() / after.max() >= 5
    # calibration changes the model, not the servo: RP stays below the spatial resolution
    assert all(p.rp_m <= SR.spatial_resolution_m for p in cal.after.poses)


def test_more_measurements_shrink_the_expected_ap() -> None:
    few = _calibrate(SETUP.real, 15, NOISE_M, 4, cycles=2)
    many = _calibrate(SETUP.real, 120, NOISE_M, 4, cycles=2)
    assert np.all(many.expected_ap_after_m < few.expected_ap_after_m)


@pytest.mark.parametrize(("count", "noise", "words"), [(0, NOISE_M, "at least 1"),
                                                       (20, -1e-5, ">= 0"),
                                                       (20, float("nan"), ">= 0")])
def test_bad_calibration_input(count: int, noise: float, words: str) -> None:
    with pytest.raises(CellError, match=words):
        _calibrate(SETUP.real, count, noise, 1)
