"""Stopping time and distance measured in the arm6 model, checked against kinematics."""

from __future__ import annotations

import math
from functools import cache

import mujoco
import numpy as np
import pytest

from cell.errors import ModelError
from cell.kinematics.arm6 import load_arm6
from cell.safety_distance import check_curtain_distance, minimum_distance_mm
from cell.safety_stopping import (
    ARM6_SCENE,
    StoppingMeasurement,
    curtain_stopping_time,
    measure_arm6_axis,
    measure_stopping,
)

SERVO_LAG_MAX_S = 0.15  # the position servos may add at most this to the commanded ramp (chosen)


@cache
def _axis(axis: int, speed_fraction: float) -> StoppingMeasurement:
    return measure_arm6_axis(axis, speed_fraction)


@pytest.mark.parametrize("axis", [0, 1, 2])
def test_stop_takes_the_ramp_plus_a_bounded_servo_lag(axis: int) -> None:
    r = _axis(axis, 1.0)
    spec = load_arm6()
    assert r.setpoint_ramp_s == pytest.approx(spec.vmax[axis] / spec.amax[axis])
    assert r.setpoint_ramp_s <= r.stopping_time_s <= r.setpoint_ramp_s + SERVO_LAG_MAX_S
    assert r.tcp_speed_at_trigger_mps > 1.0  # a full-speed main-axis test


def test_slower_test_stops_sooner_and_shorter() -> None:
    fast, slow = _axis(0, 1.0), _axis(0, 0.5)
    assert slow.stopping_time_s < fast.stopping_time_s
    assert slow.stopping_distance_m < fast.stopping_distance_m


def test_j1_stop_distance_is_the_arc_of_the_joint_travel() -> None:
    """J1 alone turns the TCP on a circle: path = radius x joint travel (MuJoCo FK as reference)."""
    r = _axis(0, 1.0)
    m = mujoco.MjModel.from_xml_path(str(ARM6_SCENE))
    d = mujoco.MjData(m)
    d.qpos[:6] = r.q_trigger
    mujoco.mj_forward(m, d)
    tcp = d.site("tcp").xpos
    radius = math.hypot(tcp[0], tcp[1])  # the J1 axis is the world z axis of the scene
    travel = abs(r.q_stop[0] - r.q_trigger[0])
    # to 3 %: the other axes' servos give a little (about 1 mrad) under the J1 deceleration
    assert r.stopping_distance_m == pytest.approx(radius * travel, rel=0.03)
    # at least the constant-deceleration distance v0 T / 2 of the commanded ramp
    assert r.stopping_distance_m >= r.tcp_speed_at_trigger_mps * r.setpoint_ramp_s / 2.0 * 0.98
    np.testing.assert_allclose(r.q_stop[1:], r.q_trigger[1:], atol=2e-3)


def test_curtain_check_uses_the_measured_stopping_time() -> None:
    r = _axis(0, 1.0)
    stop = curtain_stopping_time(r, sensor_response_s=0.010, controller_response_s=0.020)
    assert stop.total_s == pytest.approx(r.stopping_time_s + 0.030)
    s = minimum_distance_mm(30.0, stop.total_s)
    verdict = check_curtain_distance("lc1", s + 1.0, 30.0, stop)
    assert verdict.ok and verdict.required_mm == pytest.approx(s)
    assert not check_curtain_distance("lc1", s - 1.0, 30.0, stop).ok


def test_bad_test_inputs_are_model_errors() -> None:
    with pytest.raises(ModelError, match="decelerations > 0"):
        measure_stopping(np.zeros(6), np.zeros(6))
    with pytest.raises(ModelError, match="non-zero joint speed"):
        measure_stopping(np.zeros(6), np.ones(6))


def test_worst_stop_is_the_longest_main_axis_test() -> None:
    from cell.safety_stopping import arm6_worst_stop

    worst = arm6_worst_stop()
    assert worst.stopping_time_s == pytest.approx(max(_axis(a, 1.0).stopping_time_s
                                                      for a in range(3)))


@pytest.mark.parametrize("braking_time_s", [0.25, 0.4])
def test_stop_with_the_robot_controllers_path_rate_ramp(braking_time_s: float) -> None:
    r = measure_arm6_axis(0, braking_time_s=braking_time_s)
    assert r.setpoint_ramp_s == pytest.approx(braking_time_s)
    assert braking_time_s <= r.stopping_time_s <= braking_time_s + SERVO_LAG_MAX_S
