"""The continuous transfer's logic without MuJoCo: work path timing, tracking window, analytic
limits, the encoder estimate and the station's start / miss decisions, each against figures
worked by hand."""

from __future__ import annotations

import math

import numpy as np
import pytest

from cell.errors import ScenarioError
from cell.signals import SignalImage
from cell.tracking_io import tracking_belt_signals
from controllers.belt_estimate import BeltEstimate
from controllers.tracking_path import WorkPath, split_at_corners, trapezoid_distance_m, \
    trapezoid_time_s
from controllers.tracking_station import DONE, TrackingStation
from controllers.tracking_window import (MISSED_NO_FIT, MISSED_PASSED, MISSED_WINDOW_END,
                                         TrackingWindow, analytic_line)


@pytest.mark.parametrize("length, v, a, expected", [
    (0.20, 0.10, 2.0, 0.20 / 0.10 + 0.10 / 2.0),     # cruise: L/v + v/a = 2.05 s
    (0.01, 0.50, 2.0, 2.0 * math.sqrt(0.01 / 2.0)),  # triangular: 2 sqrt(L/a)
    (0.0, 0.5, 2.0, 0.0)])
def test_trapezoid_time_closed_form(length, v, a, expected):
    assert trapezoid_time_s(length, v, a) == pytest.approx(expected, rel=1e-12)
    total = trapezoid_time_s(length, v, a)
    assert trapezoid_distance_m(total, length, v, a) == pytest.approx(length)
    assert trapezoid_distance_m(0.0, length, v, a) == 0.0


def test_trapezoid_speed_by_finite_difference():
    """The distance's slope is the cruise speed in the middle and a t at the start."""
    L, v, a, h = 0.2, 0.1, 2.0, 1e-6
    mid = trapezoid_time_s(L, v, a) / 2
    slope = (trapezoid_distance_m(mid + h, L, v, a) - trapezoid_distance_m(mid - h, L, v, a)) / 2 / h
    assert slope == pytest.approx(v, rel=1e-6)
    t = 0.02
    assert (trapezoid_distance_m(t + h, L, v, a) - trapezoid_distance_m(t - h, L, v, a)) / 2 / h \
        == pytest.approx(a * t, rel=1e-6)


def test_work_path_times_and_points():
    """Descent 0.05 m at 0.5 m/s, seam 0.2 m at 0.1 m/s, depart 0.05 m, all at 2 m/s^2."""
    seam = np.array([[-0.1, 0.0, 0.015], [0.1, 0.0, 0.015]])
    path = WorkPath(seam, approach_m=0.05, process_speed_mps=0.1, approach_speed_mps=0.5,
                    accel_mps2=2.0)
    descend = 2.0 * math.sqrt(0.05 / 2.0)             # triangular: 0.05 < 0.5^2 / 2
    weld = 0.2 / 0.1 + 0.1 / 2.0
    assert path.duration_s == pytest.approx(2 * descend + weld)
    np.testing.assert_allclose(path.point(0.0), [-0.1, 0.0, 0.065])
    np.testing.assert_allclose(path.point(descend), seam[0], atol=1e-12)
    np.testing.assert_allclose(path.point(path.duration_s), [0.1, 0.0, 0.065])
    assert not path.process_on(descend / 2)
    assert path.process_on(descend + weld / 2)
    assert not path.process_on(path.duration_s - descend / 2)
    assert path.seam_length_m == pytest.approx(0.2)


def test_seam_split_at_corners_only():
    """An L-shaped seam stops at its corner; a finely sampled arc is one run."""
    ell = np.array([[0, 0, 0], [0.1, 0, 0], [0.1, 0.1, 0]], dtype=float)
    assert len(split_at_corners(ell)) == 2
    a = np.linspace(0, math.pi / 2, 46)
    arc = np.stack([0.1 * np.cos(a), 0.1 * np.sin(a), np.zeros_like(a)], axis=1)
    assert len(split_at_corners(arc)) == 1


def test_window_order_is_checked():
    with pytest.raises(ScenarioError, match="window_start_m <= window_max_start_m < window_end_m"):
        TrackingWindow(0.1, 0.0, 0.5)


def test_analytic_limits_by_hand():
    """Window 0.5 m long, on the part 3.15 s: 0.5 / 3.15 = 0.1587 m/s; pitch 0.6 m over a 4.5 s
    cycle: 0.1333 m/s, the lower, so the pitch limits station st2."""
    w = TrackingWindow(-0.15, 0.0, 0.35)
    est = analytic_line(0.1, 0.6, {"st1": (w, lambda v: 3.15, lambda v: 3.9),
                                   "st2": (w, lambda v: 3.15, lambda v: 4.5)})
    assert est["parts_per_s"] == pytest.approx(0.1 / 0.6)
    assert est["per_station"]["st1"]["window_mps"] == pytest.approx(0.5 / 3.15)
    assert est["holds_up_to_mps"] == pytest.approx(0.6 / 4.5)
    assert (est["limited_by"], est["limit"], est["holds"]) == ("st2", "pitch", True)


def test_analytic_limit_is_the_fixed_point_when_times_grow_with_speed():
    """A cycle of 4 s + 10 s/m x v (the return grows with how far the part went): the pitch
    limit solves v = 0.6 / (4 + 10 v), i.e. 10 v^2 + 4 v - 0.6 = 0: v = (-4 + sqrt(16 + 24)) / 20."""
    w = TrackingWindow(-0.15, 0.0, 0.35)
    est = analytic_line(0.05, 0.6, {"st1": (w, lambda v: 3.0, lambda v: 4.0 + 10.0 * v)})
    assert est["per_station"]["st1"]["pitch_mps"] == pytest.approx((-4 + math.sqrt(40)) / 20)
    assert est["per_station"]["st1"]["cycle_s"] == pytest.approx(4.5)


@pytest.mark.parametrize("speed", [0.05, 0.2])
def test_belt_estimate_speed_and_extrapolation(speed):
    """Counts of a belt at `speed` (0.1 mm each) read every 10 ms: speed to a count per window,
    position between scans extrapolated."""
    res = 1e-4
    est = BeltEstimate(res)
    for k in range(60):
        t = 0.01 * k
        est.observe(t, math.floor(speed * t / res + 1e-6))
    assert est.speed_mps == pytest.approx(speed, abs=2 * res / 0.2)
    assert est.position_m(0.595) == pytest.approx(speed * 0.595, abs=3 * res)


class FakeServo:
    """The station's view of a servo: on the part for `engaged_s`, then back home at once."""

    def __init__(self, engaged_s: float, overrun_s: float = 0.0) -> None:
        self.engaged_for, self.overrun = engaged_s, overrun_s
        self.phase, self.part, self.fault_reason, self.t0 = "idle", -1, "", 0.0
        self.starts: list[tuple[float, int]] = []

    def engaged_s(self, u, v):
        return self.engaged_for

    def engage(self, t, part, u_latch, count):
        self.phase, self.part, self.t0 = "sync", part, t
        self.starts.append((t, part))

    def stop(self, reason):
        self.phase, self.fault_reason = "stopped", reason

    @property
    def fault(self):
        return self.phase == "stopped"

    @property
    def engaged(self):
        return self.phase in ("sync", "work")

    def process_on(self, t):
        return False

    def tick(self, t):
        if self.engaged and t - self.t0 >= self.engaged_for + self.overrun:
            self.phase, self.part = "idle", -1


def _run_station(speed, pitch, n_parts, servo, window, until_s):
    """Encoder and sync latches of parts `pitch` apart at `speed` (0.1 mm counts, 10 ms scans)."""
    res, scan = 1e-4, 0.01
    img = SignalImage()
    for s in tracking_belt_signals("tf1"):
        img.declare(s.name, s.kind, s.initial, s.doc)
    est = BeltEstimate(res)
    st = TrackingStation("st1", "tf1", 1.0, window, servo, est, u_latch_m=0.0)
    st.declare(img)
    latches = 0
    for k in range(round(until_s / scan)):
        t = k * scan
        img.set_time(t)
        count = math.floor(speed * t / res + 1e-6)
        img["tf1.encoder"] = count
        # part i's origin passes the sync sensor (u = 0) at i pitch / speed (+ 0.5 s lead-in)
        while latches < n_parts and t >= 0.5 + latches * pitch / speed:
            latches += 1
            img["tf1.sync_count"] = count
            img["tf1.sync_latches"] = latches
        servo.tick(t)
        st.scan(t, img)
    return st


def test_station_starts_every_part_that_fits():
    """Window -0.1..0.3 m at 0.1 m/s: on the part 3 s, so a part started at -0.1 ends at 0.2."""
    servo = FakeServo(3.0)
    st = _run_station(0.1, 0.6, 3, servo, TrackingWindow(-0.1, 0.0, 0.3), until_s=40.0)
    assert st.outcomes == {0: DONE, 1: DONE, 2: DONE}
    # part 0 reaches u = -0.1 (station at 1.0 m) after 0.9 m of travel: 0.5 + 9 s
    assert servo.starts[0][0] == pytest.approx(9.5, abs=0.011)


def test_station_misses_part_that_cannot_finish():
    """On the part 5 s at 0.1 m/s is 0.5 m, more than the 0.4 m window: every part missed."""
    st = _run_station(0.1, 0.6, 2, FakeServo(5.0), TrackingWindow(-0.1, 0.0, 0.3), until_s=40.0)
    assert st.outcomes == {0: MISSED_NO_FIT, 1: MISSED_NO_FIT}


def test_station_misses_part_passed_while_busy():
    """A 3 s job and parts 0.15 m (1.5 s) apart: when the robot is free the second part is at
    -0.1 + 0.1 x (3 - 1.5) = 0.05 m, past the maximum start distance 0.0: passed unserved."""
    st = _run_station(0.1, 0.15, 2, FakeServo(3.0), TrackingWindow(-0.1, 0.0, 0.3), until_s=30.0)
    assert st.outcomes == {0: DONE, 1: MISSED_PASSED}


def test_station_alarm_when_the_robot_overruns_the_window_end():
    """The station believes 3 s; the robot takes 5 s: the part crosses 0.3 m at 4 s, alarm."""
    servo = FakeServo(3.0, overrun_s=2.0)
    st = _run_station(0.1, 0.6, 2, servo, TrackingWindow(-0.1, 0.0, 0.3), until_s=40.0)
    assert st.outcomes[0] == MISSED_WINDOW_END
    assert st.state == "alarm" and servo.phase == "stopped"
    assert st.report()["missed_by_cause"][MISSED_WINDOW_END] == 1
    assert sum(st.report()["missed_by_cause"].values()) == 2   # part 1 passes the stopped station
