"""Run-time time scaling (speed override, stop): the path rate ramps at its bound, the path time
integrates it exactly, the commanded velocity and acceleration are the chain rule of the planned
profile (checked by finite differences), and a stop brakes in r / ramp seconds."""

from __future__ import annotations

import numpy as np
import pytest

from cell.errors import TrajectoryError
from cell.trajectory import PathTimeScaler, QuinticSegment

DT = 0.004


def _run(scaler: PathTimeScaler, targets: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    s, r = np.empty(targets.shape[0]), np.empty(targets.shape[0])
    for k, target in enumerate(targets):
        s[k] = scaler.step(DT, float(target))
        r[k] = scaler.rate
    return s, r


@pytest.mark.parametrize("ramp", [1.0, 4.0, 10.0])
def test_rate_ramps_at_its_bound_and_path_time_integrates_it(ramp: float) -> None:
    rng = np.random.default_rng(int(ramp))
    targets = np.repeat(rng.uniform(0.0, 1.0, 20), 50)
    scaler = PathTimeScaler(ramp)
    s, r = _run(scaler, targets)
    assert np.all(np.abs(np.diff(np.concatenate([[0.0], r]))) <= ramp * DT * (1 + 1e-12))
    # Path time: trapezoidal integral of the rate (exact for a rate that ramps linearly per step).
    expected = np.cumsum(0.5 * (np.concatenate([[0.0], r[:-1]]) + r) * DT)
    np.testing.assert_allclose(s, expected, rtol=1e-12, atol=1e-12)
    # Each step either reaches its target or moves toward it by exactly the ramp bound.
    prev = np.concatenate([[0.0], r[:-1]])
    reached = np.abs(r - targets) < 1e-12
    full_step = np.isclose(np.abs(r - prev), ramp * DT, rtol=1e-9) & (
        np.sign(r - prev) == np.sign(targets - prev))
    assert np.all(reached | full_step)
    assert reached.any() and full_step.any()


@pytest.mark.parametrize("rate0", [1.0, 0.6, 0.2])
def test_stop_brakes_in_rate_over_ramp(rate0: float) -> None:
    ramp = 4.0
    scaler = PathTimeScaler(ramp)
    scaler.reset(0.0, rate0)
    assert scaler.braking_time_s() == pytest.approx(rate0 / ramp)
    s, r = _run(scaler, np.zeros(200))
    steps_to_zero = int(np.argmax(r == 0.0)) + 1
    assert steps_to_zero * DT == pytest.approx(rate0 / ramp, abs=DT)
    # Distance along the path while braking: r0^2 / (2 ramp) (area of the ramp-down triangle).
    assert s[-1] == pytest.approx(rate0**2 / (2.0 * ramp), abs=rate0 * DT)
    assert np.all(np.diff(s) >= 0.0) and np.all(s[steps_to_zero:] == s[-1])


def test_commanded_state_is_the_chain_rule_of_the_profile() -> None:
    prof = QuinticSegment([0.0, 1.0], [2.0, -1.0], 3.0)
    scaler = PathTimeScaler(2.0)
    scaler.reset(0.5, 0.3)
    times, states = [], []
    for k in range(150):
        scaler.step(DT, 0.9 if k < 100 else 0.1)
        times.append((k + 1) * DT)
        states.append(scaler.state(prof))
    q = np.array([st[0] for st in states])
    qd = np.array([st[1] for st in states])
    qdd = np.array([st[2] for st in states])
    t = np.array(times)
    # Finite differences of the commanded positions against the commanded velocity/acceleration.
    np.testing.assert_allclose(np.gradient(q, t, axis=0)[2:-2], qd[2:-2], atol=2e-3)
    fd = np.gradient(qd, t, axis=0)
    # The rate's own corners (0.3 -> 0.9 at 2 /s ends at step 74; the drop starts at step 100)
    # make dr/dt jump: compare away from them.
    k = np.arange(t.shape[0])
    smooth = (k > 2) & (k < t.shape[0] - 3) & (np.abs(k - 74) > 2) & (np.abs(k - 100) > 2)
    np.testing.assert_allclose(fd[smooth], qdd[smooth], atol=1e-2)


def test_path_time_stops_at_the_end_of_the_trajectory() -> None:
    scaler = PathTimeScaler()
    scaler.reset(0.0, 1.0)
    for _ in range(100):
        scaler.step(DT, 1.0, s_end=0.2)
    assert scaler.s == 0.2


@pytest.mark.parametrize("bad", [0.0, -1.0, float("nan")])
def test_bad_ramp_is_refused(bad: float) -> None:
    with pytest.raises(TrajectoryError, match="ramp"):
        PathTimeScaler(bad)


def test_time_going_backwards_is_refused() -> None:
    with pytest.raises(TrajectoryError, match="backwards"):
        PathTimeScaler().step(-0.001, 1.0)
