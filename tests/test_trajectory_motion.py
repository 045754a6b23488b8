"""Slew and joint-interpolated motion: durations from the trapezoid's closed form, limits never
exceeded in a seeded sweep of thousands of random cases, boundary values, no NaN."""

from __future__ import annotations

import numpy as np
import pytest

from cell.errors import TrajectoryError
from cell.kinematics.arm6 import load_arm6
from cell.trajectory import (DoubleSProfile, Profile, TrapezoidalProfile, joint_move,
                             joint_move_duration, minimum_durations, slew)

SWEEP_CASES = 4000
RTOL_LIMIT = 1e-9


def _closed_form_time(d: float, v: float, a: float) -> float:
    """Shortest rest-to-rest time: trapezoid if it reaches v, else triangle."""
    return d / v + v / a if d >= v * v / a else 2.0 * np.sqrt(d / a)


def _sweep(seed: int, n: int) -> tuple[np.ndarray, ...]:
    rng = np.random.default_rng(seed)
    q0 = rng.uniform(-3.0, 3.0, n)
    # Mix long moves (reach vmax), short ones (triangular) and nearly null ones.
    scale = rng.choice([1e-6, 1e-2, 0.3, 2.0], n)
    q1 = q0 + rng.uniform(-1.0, 1.0, n) * scale
    vmax = rng.uniform(0.5, 8.0, n)
    amax = rng.uniform(2.0, 40.0, n)
    return q0, q1, vmax, amax


def _check_limits(prof: Profile, q0: np.ndarray, q1: np.ndarray, vmax: np.ndarray,
                  amax: np.ndarray) -> None:
    rate = 60.0  # the lowest path-update rate keeps 4000 joints x 4 s to 1e6 samples
    t, q, qd, qdd = prof.sample(rate)
    assert np.all(np.isfinite(q)) and np.all(np.isfinite(qd)) and np.all(np.isfinite(qdd))
    assert np.all(np.abs(qd) <= vmax * (1 + RTOL_LIMIT))
    assert np.all(np.abs(qdd) <= amax * (1 + RTOL_LIMIT))
    np.testing.assert_allclose(q[0], q0, atol=1e-12)
    np.testing.assert_allclose(q[-1], q1, atol=1e-9)
    np.testing.assert_allclose(qd[0], 0.0, atol=1e-12)
    # Positions stay between the two ends (no overshoot).
    lo, hi = np.minimum(q0, q1), np.maximum(q0, q1)
    assert np.all(q >= lo - 1e-9) and np.all(q <= hi + 1e-9)
    # The velocity integrates to the position (trapezoidal rule, exact within sampling error).
    integrated = q0 + np.concatenate([np.zeros((1, q.shape[1])),
                                      np.cumsum(0.5 * (qd[1:] + qd[:-1]) * np.diff(t)[:, None], 0)])
    # The rule is exact for a velocity linear in a step; each of the 4 corners adds <= a dt^2 / 8.
    assert np.all(np.abs(integrated - q) <= 0.5 * amax / rate**2 + 1e-9)


@pytest.mark.parametrize("seed", [1, 2])
def test_slew_sweep_limits_never_exceeded(seed: int) -> None:
    # Slew joints are independent, so every case is one "joint" of one vectorised profile.
    q0, q1, vmax, amax = _sweep(seed, SWEEP_CASES)
    prof = TrapezoidalProfile(q0, q1, vmax, amax)
    _check_limits(prof, q0, q1, vmax, amax)
    expected = [_closed_form_time(abs(b - a), v, acc) for a, b, v, acc in
                zip(q0[:50], q1[:50], vmax[:50], amax[:50])]
    np.testing.assert_allclose(prof.joint_durations[:50], expected, rtol=1e-12)


@pytest.mark.parametrize("seed", [3, 4])
def test_synchronised_sweep_limits_never_exceeded(seed: int) -> None:
    # 4000 joints in groups of 6: each group stretched to its slowest member, as joint_move does.
    q0, q1, vmax, amax = _sweep(seed, SWEEP_CASES - SWEEP_CASES % 6)
    groups = minimum_durations(q1 - q0, vmax, amax).reshape(-1, 6).max(axis=1)
    prof = TrapezoidalProfile(q0, q1, vmax, amax, durations=np.repeat(groups, 6))
    _check_limits(prof, q0, q1, vmax, amax)
    np.testing.assert_allclose(prof.joint_durations.reshape(-1, 6), groups[:, None] * np.ones(6))
    # Stretched joints cruise below their own limit: D = v (T - v / a) holds for each.
    v, T = prof.cruise_velocity, prof.joint_durations
    np.testing.assert_allclose(v * (T - v / amax), np.abs(q1 - q0), rtol=1e-7, atol=1e-12)


def test_stretching_below_the_shortest_time_is_refused() -> None:
    with pytest.raises(TrajectoryError, match="needs at least"):
        TrapezoidalProfile([0.0, 0.0], [1.0, 1.0], [1.0, 1.0], [1.0, 1.0], durations=[1.5, 2.5])


@pytest.mark.parametrize("seed", range(6))
def test_slew_durations_differ_per_joint(seed: int) -> None:
    arm = load_arm6()
    rng = np.random.default_rng(seed)
    q0 = rng.uniform(arm.qlim[:, 0], arm.qlim[:, 1]) * 0.5
    q1 = rng.uniform(arm.qlim[:, 0], arm.qlim[:, 1]) * 0.5
    tr = slew(q0, q1, arm.vmax, arm.amax)
    expected = [_closed_form_time(abs(b - a), v, acc) for a, b, v, acc in
                zip(q0, q1, arm.vmax, arm.amax)]
    np.testing.assert_allclose(tr.joint_durations, expected, rtol=1e-12)
    assert len(np.unique(np.round(tr.joint_durations, 9))) == 6
    assert tr.duration == pytest.approx(max(expected))
    # Each joint is at rest on its target from its own arrival on.
    t, q, qd, _ = tr.sample(250.0)
    for_joint = t[:, None] >= tr.joint_durations + 1e-9
    assert np.all(qd[for_joint] == 0.0)
    np.testing.assert_allclose(np.where(for_joint, q, q1), np.broadcast_to(q1, q.shape), atol=1e-12)
    assert tr.kind == "slew"


@pytest.mark.parametrize("speed", [1.0, 0.5, 0.1])
@pytest.mark.parametrize("seed", range(4))
def test_joint_move_all_joints_stop_together(seed: int, speed: float) -> None:
    arm = load_arm6()
    rng = np.random.default_rng(50 + seed)
    q0 = rng.uniform(arm.qlim[:, 0], arm.qlim[:, 1]) * 0.5
    q1 = rng.uniform(arm.qlim[:, 0], arm.qlim[:, 1]) * 0.5
    tr = joint_move(q0, q1, arm.vmax, arm.amax, speed=speed)
    slew_times = slew(q0, q1, arm.vmax, arm.amax, speed=speed).joint_durations
    np.testing.assert_allclose(tr.joint_durations, np.full(6, slew_times.max()), rtol=1e-12)
    assert tr.duration == pytest.approx(joint_move_duration(q0, q1, arm.vmax, arm.amax, speed))
    t, q, qd, qdd = tr.sample(250.0)
    assert np.all(np.abs(qd) <= speed * arm.vmax * (1 + RTOL_LIMIT))
    assert np.all(np.abs(qdd) <= arm.amax * (1 + RTOL_LIMIT))
    # Every joint that moves is still moving one sample before the end.
    moving = np.abs(q1 - q0) > 1e-6
    assert np.all(np.abs(qd[-2][moving]) > 0.0)
    np.testing.assert_allclose(tr.q_end, q1, atol=1e-12)
    assert tr.kind == "joint"


@pytest.mark.parametrize("speed", [0.0, -0.5, 1.5])
def test_speed_fraction_outside_0_1_is_refused(speed: float) -> None:
    with pytest.raises(TrajectoryError, match="speed fraction"):
        joint_move([0.0], [1.0], [1.0], [1.0], speed=speed)


def test_triangular_profile_peaks_at_half_time() -> None:
    # D = 0.5 rad, a = 2 rad/s^2, vmax large: T = 2 sqrt(D / a) = 1 s, peak speed a T / 2 = 1 rad/s.
    prof = TrapezoidalProfile([0.0], [0.5], [10.0], [2.0])
    assert prof.duration == pytest.approx(1.0)
    q, qd, _ = prof.at_time(0.5)
    assert q[0] == pytest.approx(0.25) and qd[0] == pytest.approx(1.0)


@pytest.mark.parametrize("seed", [5, 6])
def test_double_s_sweep_limits_never_exceeded(seed: int) -> None:
    q0, q1, vmax, amax = _sweep(seed, SWEEP_CASES)
    jmax = np.random.default_rng(seed).uniform(10.0, 400.0, SWEEP_CASES)
    prof = DoubleSProfile(q0, q1, vmax, amax, jmax)
    _check_limits(prof, q0, q1, vmax, amax)
    # Jerk: the acceleration changes by at most jmax per unit time (continuous, no steps).
    rate = 60.0
    _, _, _, qdd = prof.sample(rate)
    assert np.all(np.abs(np.diff(qdd, axis=0)) <= jmax / rate * (1 + 1e-9) + 1e-12)


@pytest.mark.parametrize("h, v, a, j, expected", [
    # Biagiotti & Melchiorri sec. 3.4, rest to rest. Reaches vmax: V J >= A^2, T = h / V + Ta,
    # Ta = A / J + V / A.
    (1.0, 1.0, 3.0, 20.0, 1.0 + 3.0 / 20.0 + 1.0 / 3.0),
    # Neither vmax nor amax reached: T = 4 Tj, Tj = (h / (2 J))^(1/3).
    (0.01, 1.0, 3.0, 20.0, 4.0 * (0.01 / 40.0) ** (1.0 / 3.0)),
    # amax reached, vmax not: T = 2 Ta, Ta = (A^2 / J + sqrt(A^4 / J^2 + 4 h A)) / (2 A).
    (0.2, 5.0, 3.0, 20.0, (9.0 / 20.0 + np.sqrt(81.0 / 400.0 + 2.4)) / 3.0),
])
def test_double_s_durations_match_closed_forms(h: float, v: float, a: float, j: float,
                                               expected: float) -> None:
    prof = DoubleSProfile([0.0], [h], [v], [a], [j])
    assert prof.duration == pytest.approx(expected, rel=1e-12)


def test_double_s_stretched_keeps_limits_and_arrives_together() -> None:
    prof = DoubleSProfile([0.0, 0.0], [1.0, -0.01], [1.0, 1.0], [3.0, 3.0], [20.0, 20.0],
                          durations=3.0)
    np.testing.assert_allclose(prof.joint_durations, 3.0)
    _, q, qd, qdd = prof.sample(500.0)
    np.testing.assert_allclose(q[-1], [1.0, -0.01], atol=1e-12)
    assert np.all(np.abs(qd) <= 1.0) and np.all(np.abs(qdd) <= 3.0)
    with pytest.raises(TrajectoryError, match="needs at least"):
        DoubleSProfile([0.0], [1.0], [1.0], [3.0], [20.0], durations=1.0)
