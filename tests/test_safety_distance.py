"""ISO 13855 and ISO/TS 15066 formulas against worked examples computed by hand."""

from __future__ import annotations

import pytest

from cell.errors import ScenarioError
from cell.safety_distance import (
    SeparationParameters,
    StoppingTime,
    allowed_robot_speed_mps,
    check_curtain_distance,
    intrusion_distance_mm,
    mat_minimum_distance_mm,
    minimum_distance_mm,
    protective_separation_distance_m,
    separation_distance_m,
)


@pytest.mark.parametrize(
    ("d_mm", "c_mm"),
    [(14.0, 0.0), (10.0, 0.0), (20.0, 48.0), (30.0, 128.0), (40.0, 208.0), (41.0, 850.0)],
)
def test_intrusion_distance_is_8_times_d_minus_14_or_850(d_mm: float, c_mm: float) -> None:
    assert intrusion_distance_mm(d_mm) == pytest.approx(c_mm)


# Worked by hand from S = K T + C (ISO 13855:2010 clause 6):
@pytest.mark.parametrize(
    ("d_mm", "t_s", "s_mm"),
    [
        (14.0, 0.100, 200.0),  # 2000 * 0.1 + 0
        (14.0, 0.030, 100.0),  # 60 < 100: the lower limit
        (30.0, 0.100, 328.0),  # 200 + 8 * 16
        (30.0, 0.200, 500.0),  # 528 > 500 -> 1600 * 0.2 + 128 = 448 -> limited to 500
        (30.0, 0.400, 768.0),  # 928 > 500 -> 640 + 128
        (40.0, 0.100, 408.0),  # 200 + 208
        (40.0, 0.150, 500.0),  # 508 > 500 -> 448 -> 500
        (20.0, 0.500, 848.0),  # 1048 > 500 -> 800 + 48
        (50.0, 0.300, 1330.0),  # d > 40: 1600 * 0.3 + 850
        (40.0, 0.186, 505.6),  # 580 > 500 -> 297.6 + 208 = 505.6 (K = 1600 result above 500)
    ],
)
def test_minimum_distance_worked_examples(d_mm: float, t_s: float, s_mm: float) -> None:
    assert minimum_distance_mm(d_mm, t_s) == pytest.approx(s_mm)


def test_mat_distance_is_1600_t_plus_1200_minus_04h() -> None:
    assert mat_minimum_distance_mm(0.3) == pytest.approx(1680.0)
    assert mat_minimum_distance_mm(0.3, step_height_mm=200.0) == pytest.approx(1600.0)


@pytest.mark.parametrize("bad", [(30.0, -0.1), (0.0, 0.1)])
def test_bad_inputs_raise(bad: tuple[float, float]) -> None:
    with pytest.raises(ScenarioError):
        minimum_distance_mm(*bad)


STOP = StoppingTime(robot_s=0.250, sensor_s=0.010, controller_s=0.020)  # T = 0.28 s


def test_check_passes_at_and_beyond_s() -> None:
    # d = 30: 2000 * 0.28 + 128 = 688 > 500 -> 1600 * 0.28 + 128 = 576 mm
    v = check_curtain_distance("lc1", 576.0, 30.0, STOP)
    assert v.ok and v.required_mm == pytest.approx(576.0)
    v.raise_if_error()


def test_check_too_close_is_an_error_that_prints_s_and_distance() -> None:
    v = check_curtain_distance("lc1", 450.0, 30.0, STOP)
    assert not v.ok
    assert "576 mm" in v.message and "450 mm" in v.message and "lc1" in v.message
    with pytest.raises(ScenarioError, match="576 mm"):
        v.raise_if_error()


def test_check_too_close_as_warning_does_not_raise() -> None:
    v = check_curtain_distance("lc1", 450.0, 30.0, STOP, severity="warning")
    assert not v.ok and "warning" in v.message
    v.raise_if_error()


def test_check_rejects_unknown_severity() -> None:
    with pytest.raises(ScenarioError, match="'error' or 'warning'"):
        check_curtain_distance("lc1", 450.0, 30.0, STOP, severity="fatal")  # type: ignore[arg-type]


def test_protective_separation_distance_hand_example() -> None:
    # v_h 1.6, T_r 0.1, T_s 0.5, v_r 1.0, S_s 0.25, C 0.1, Z_d 0.05, Z_r 0.02:
    # S_h = 1.6 * 0.6 = 0.96, S_r = 0.1 -> 0.96 + 0.1 + 0.25 + 0.17 = 1.48 m
    s = protective_separation_distance_m(1.0, 1.6, 0.1, 0.5, 0.25, 0.1, 0.05, 0.02)
    assert s == pytest.approx(1.48)


SSM = SeparationParameters(
    reaction_time_s=0.1, braking_decel_mps2=2.0, intrusion_m=0.1,
    human_uncertainty_m=0.05, robot_uncertainty_m=0.02,
)


def test_separation_with_constant_deceleration_matches_hand_example() -> None:
    assert separation_distance_m(1.0, SSM) == pytest.approx(1.48)


@pytest.mark.parametrize("v", [0.0, 0.1, 0.25, 0.5, 1.0, 2.0])
def test_allowed_speed_inverts_the_separation_distance(v: float) -> None:
    assert allowed_robot_speed_mps(separation_distance_m(v, SSM), SSM) == pytest.approx(v, abs=1e-9)


def test_allowed_speed_is_zero_inside_the_standing_distance() -> None:
    # v_r = 0: S_p = v_h T_r + C + Z_d + Z_r = 0.16 + 0.17 = 0.33 m
    assert allowed_robot_speed_mps(0.33, SSM) == 0.0
    assert allowed_robot_speed_mps(0.20, SSM) == 0.0
    assert allowed_robot_speed_mps(0.34, SSM) > 0.0
