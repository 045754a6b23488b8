"""Profiles of cell.trajectory against the lecture notes' closed forms, linear solves of their
boundary conditions and finite differences: boundary values, continuity, rate validation."""

from __future__ import annotations

import numpy as np
import pytest

from cell.errors import TrajectoryError
from cell.trajectory import (CubicSegment, DoubleSProfile, QuinticSegment, TrapezoidalProfile,
                             ViaPointSpline, cubic_coefficients, quintic_coefficients)

N_JOINTS = 6


def _random_cubic_case(seed: int) -> tuple[np.ndarray, ...]:
    rng = np.random.default_rng(seed)
    q0, qf = rng.uniform(-3, 3, N_JOINTS), rng.uniform(-3, 3, N_JOINTS)
    v0, vf = rng.uniform(-2, 2, N_JOINTS), rng.uniform(-2, 2, N_JOINTS)
    return q0, qf, float(rng.uniform(0.1, 5.0)), v0, vf


@pytest.mark.parametrize("seed", range(5))
def test_cubic_coefficients_zero_velocity_match_notes_eq6(seed: int) -> None:
    q0, qf, tf, _, _ = _random_cubic_case(seed)
    a0, a1, a2, a3 = cubic_coefficients(q0, qf, tf)
    # Notes eq. (6): a0 = theta0, a1 = 0, a2 = 3/tf^2 (thf - th0), a3 = -2/tf^3 (thf - th0).
    np.testing.assert_allclose(a0, q0, rtol=0, atol=0)
    np.testing.assert_allclose(a1, 0.0, rtol=0, atol=0)
    np.testing.assert_allclose(a2, 3.0 * (qf - q0) / tf**2, rtol=1e-14)
    np.testing.assert_allclose(a3, -2.0 * (qf - q0) / tf**3, rtol=1e-14)


@pytest.mark.parametrize("seed", range(5))
def test_cubic_coefficients_solve_notes_eq8(seed: int) -> None:
    q0, qf, tf, v0, vf = _random_cubic_case(seed)
    coeffs = np.stack(cubic_coefficients(q0, qf, tf, v0, vf))
    # Eq. (8) as a linear system M a = b, solved independently for every joint.
    M = np.array([[1, 0, 0, 0], [1, tf, tf**2, tf**3], [0, 1, 0, 0], [0, 1, 2 * tf, 3 * tf**2]])
    expected = np.linalg.solve(M, np.stack([q0, qf, v0, vf]))
    np.testing.assert_allclose(coeffs, expected, rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize("tf", [0.0, -1.0, float("nan")])
def test_cubic_refuses_bad_duration(tf: float) -> None:
    with pytest.raises(TrajectoryError, match="tf"):
        cubic_coefficients(0.0, 1.0, tf)


@pytest.mark.parametrize("seed", range(4))
def test_quintic_coefficients_solve_boundary_system(seed: int) -> None:
    rng = np.random.default_rng(100 + seed)
    q0, qf, v0, vf, a0, af = rng.uniform(-2, 2, (6, N_JOINTS))
    T = float(rng.uniform(0.2, 3.0))
    powers = np.arange(6)
    row = lambda t, d: np.array([np.prod(np.arange(k - d + 1, k + 1)) * t ** max(k - d, 0)  # noqa: E731
                                 if k >= d else 0.0 for k in powers])
    M = np.stack([row(0.0, 0), row(0.0, 1), row(0.0, 2), row(T, 0), row(T, 1), row(T, 2)])
    expected = np.linalg.solve(M, np.stack([q0, v0, a0, qf, vf, af]))
    np.testing.assert_allclose(quintic_coefficients(q0, qf, T, v0, vf, a0, af), expected,
                               rtol=1e-8, atol=1e-10)


def _profiles(seed: int) -> dict[str, tuple[object, np.ndarray, np.ndarray, np.ndarray, np.ndarray]]:
    """name -> (profile, q0, qf, v0, vf)."""
    q0, qf, tf, v0, vf = _random_cubic_case(seed)
    rng = np.random.default_rng(200 + seed)
    times = np.concatenate([[0.0], np.cumsum(rng.uniform(0.3, 1.5, 4))])
    pts = np.vstack([q0, rng.uniform(-3, 3, (3, N_JOINTS)), qf])
    zero = np.zeros(N_JOINTS)
    vmax, amax = rng.uniform(0.5, 4.0, N_JOINTS), rng.uniform(1.0, 20.0, N_JOINTS)
    return {
        "cubic": (CubicSegment(q0, qf, tf, v0, vf), q0, qf, v0, vf),
        "quintic": (QuinticSegment(q0, qf, tf, v0, vf), q0, qf, v0, vf),
        "spline": (ViaPointSpline(times, pts, "spline", v0, vf), q0, qf, v0, vf),
        "heuristic": (ViaPointSpline(times, pts, "heuristic", v0, vf), q0, qf, v0, vf),
        "trapezoid": (TrapezoidalProfile(q0, qf, vmax, amax), q0, qf, zero, zero),
        "double_s": (DoubleSProfile(q0, qf, vmax, amax, amax * 10.0), q0, qf, zero, zero),
    }


PROFILE_NAMES = ("cubic", "quintic", "spline", "heuristic", "trapezoid", "double_s")


@pytest.mark.parametrize("seed", range(3))
@pytest.mark.parametrize("name", PROFILE_NAMES)
def test_boundary_conditions(name: str, seed: int) -> None:
    prof, q0, qf, v0, vf = _profiles(seed)[name]
    q, qd, _ = prof.at_time(0.0)
    np.testing.assert_allclose(q, q0, atol=1e-12)
    np.testing.assert_allclose(qd, v0, atol=1e-12)
    # Sampling the last instant from inside the profile (the end itself holds at rest outside).
    q, qd, _ = prof.evaluate(np.array([prof.duration]))
    np.testing.assert_allclose(q[0], qf, atol=1e-9)
    np.testing.assert_allclose(qd[0], vf, atol=1e-9)
    t, qs, _, _ = prof.sample(250.0)
    assert t[0] == 0.0 and t[-1] == prof.duration
    np.testing.assert_allclose(qs[-1], qf, atol=1e-9)


@pytest.mark.parametrize("name", PROFILE_NAMES)
def test_clamped_outside_duration(name: str) -> None:
    prof, q0, qf, _, _ = _profiles(7)[name]
    q, qd, qdd = prof.at_time(-1.0)
    np.testing.assert_allclose(q, q0, atol=1e-12)
    assert np.all(qd == 0.0) and np.all(qdd == 0.0)
    q, qd, qdd = prof.at_time(prof.duration + 3.0)
    np.testing.assert_allclose(q, qf, atol=1e-9)
    assert np.all(qd == 0.0) and np.all(qdd == 0.0)


@pytest.mark.parametrize("name", PROFILE_NAMES)
def test_derivatives_match_finite_differences(name: str) -> None:
    prof, *_ = _profiles(3)[name]
    h = 1e-6
    t = np.linspace(h, prof.duration - h, 301)
    q_p, qd_p, qdd_p = prof.evaluate(t + h)
    q_m, qd_m, qdd_m = prof.evaluate(t - h)
    _, qd, qdd = prof.evaluate(t)
    np.testing.assert_allclose((q_p - q_m) / (2 * h), qd, atol=1e-5)
    # Acceleration jumps at the corners of a trapezoid and at the knots of the heuristic:
    # compare away from those instants only.
    fd = (qd_p - qd_m) / (2 * h)
    smooth = np.abs(qdd_p - qdd_m) < 1e-3
    assert smooth.mean() > 0.9
    np.testing.assert_allclose(fd[smooth], qdd[smooth], atol=1e-3)


@pytest.mark.parametrize("rule", ["spline", "heuristic"])
@pytest.mark.parametrize("seed", range(3))
def test_spline_continuity_at_via_points(rule: str, seed: int) -> None:
    prof, *_ = _profiles(seed)[rule]
    eps = 1e-9
    knots = prof.times[1:-1]
    before = prof.evaluate(knots - eps)
    after = prof.evaluate(knots + eps)
    np.testing.assert_allclose(before[0], after[0], atol=1e-7)   # position
    np.testing.assert_allclose(before[1], after[1], atol=1e-6)   # velocity
    np.testing.assert_allclose(before[0], prof.points[1:-1], atol=1e-7)
    if rule == "spline":
        np.testing.assert_allclose(before[2], after[2], atol=1e-5)   # acceleration too
    else:
        # Craig's heuristic: zero velocity where the slope changes sign, else the mean slope.
        slopes = np.diff(prof.points, axis=0) / np.diff(prof.times)[:, None]
        same = np.sign(slopes[:-1]) == np.sign(slopes[1:])
        expected = np.where(same, 0.5 * (slopes[:-1] + slopes[1:]), 0.0)
        np.testing.assert_allclose(prof.velocities[1:-1], expected, atol=1e-12)


def test_spline_matches_natural_sampling_continuity() -> None:
    prof, *_ = _profiles(11)["spline"]
    t, q, qd, qdd = prof.sample(2000.0)
    dt = np.diff(t)[:, None]
    # qdd is linear on each segment, so its extremes are at the via points.
    qdd_max = np.maximum(np.abs(qdd).max(0), np.abs(prof.evaluate(prof.times)[2]).max(0))
    # Largest step of each quantity is bounded by the next derivative times the step: no jumps.
    assert np.all(np.abs(np.diff(q, axis=0)) <= (np.abs(qd).max(0) + qdd_max * dt) * dt + 1e-12)
    assert np.all(np.abs(np.diff(qd, axis=0)) <= qdd_max * dt + 1e-12)


@pytest.mark.parametrize("rate", [59.9, 2000.1, 0.0, float("inf")])
def test_rate_outside_60_to_2000_hz_is_refused(rate: float) -> None:
    prof, *_ = _profiles(0)["cubic"]
    with pytest.raises(TrajectoryError, match="60..2000 Hz"):
        prof.sample(rate)


@pytest.mark.parametrize("rate", [60.0, 250.0, 2000.0])
def test_sample_spacing_is_the_path_update_period(rate: float) -> None:
    prof, *_ = _profiles(0)["trapezoid"]
    t, q, qd, qdd = prof.sample(rate)
    np.testing.assert_allclose(np.diff(t)[:-1], 1.0 / rate, rtol=1e-9)
    assert 0.0 < t[-1] - t[-2] <= 1.0 / rate + 1e-12
    assert q.shape == qd.shape == qdd.shape == (t.shape[0], N_JOINTS)
    assert np.all(np.isfinite(q)) and np.all(np.isfinite(qd)) and np.all(np.isfinite(qdd))


@pytest.mark.parametrize("bad", [
    dict(times=[0.0, 1.0, 1.0], points=[[0.0], [1.0], [2.0]]),
    dict(times=[0.5, 1.0], points=[[0.0], [1.0]]),
    dict(times=[0.0, 1.0], points=[[0.0], [1.0], [2.0]]),
    dict(times=[0.0, 1.0], points=[[0.0], [1.0]], velocities="bezier"),
])
def test_spline_refuses_bad_input(bad: dict) -> None:
    with pytest.raises(TrajectoryError):
        ViaPointSpline(**bad)


@pytest.mark.parametrize("name", PROFILE_NAMES)
def test_piecewise_form_equals_the_profile(name: str) -> None:
    prof, *_ = _profiles(5)[name]
    pp = prof.to_piecewise()
    rng = np.random.default_rng(300)
    t = np.concatenate([rng.uniform(-0.2, prof.duration + 0.2, 400), [0.0, prof.duration]])
    q, qd, qdd = prof.evaluate(t)
    fast = [pp.at_time(float(tk)) for tk in t]
    np.testing.assert_allclose(np.array([f[0] for f in fast]), q, atol=1e-12)
    np.testing.assert_allclose(np.array([f[1] for f in fast]), qd, atol=1e-11)
    # Acceleration is discontinuous at the pieces' joins (either side is right); compare inside.
    inside = np.min(np.abs(t[:, None] - pp.breaks[None, :]), axis=1) > 1e-9
    np.testing.assert_allclose(np.array([f[2] for f in fast])[inside], qdd[inside], atol=1e-10)
