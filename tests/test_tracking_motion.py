"""Conveyor tracking in MuJoCo: missed parts past the window's speed limit, tracking error against
belt speed, the robot blind to the part's true pose, and the moving baseline on a rail.

Figures by hand from the bench (tests/tracking_bench.py): the work is a 0.05 m descent and
departure at 0.5 m/s and 2 m/s^2 (triangular: 2 sqrt(0.05 / 2) = 0.316 s each) and the 0.2 m seam
at the process speed v_p (0.2 / v_p + v_p / 2 s); the sync blend lasts its minimum 0.4 s (home is
0.1 m above the approach point at the window start: 1.875 x 0.12 m / 1 m/s < 0.4 s).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from controllers.tracking_servo import MIN_BLEND_S
from controllers.tracking_station import DONE
from controllers.tracking_window import MISSED_NO_FIT, MISSED_WINDOW_END, TrackingWindow
from tracking_bench import RAIL_LENGTH_M, SCAN_S, BenchStation, build_bench

DESCENT_S = 2.0 * math.sqrt(0.05 / 2.0)


def engaged_s(process_speed):
    return MIN_BLEND_S + 2 * DESCENT_S + 0.2 / process_speed + process_speed / 2.0


def _run(speed, window, *, n_parts=2, pitch=0.8137, x_m=0.0, baseline="stationary",
         process_speed=0.1, until_s=None, hooks=()):
    b = build_bench([BenchStation("st1", x_m, window, process_speed_mps=process_speed)],
                    speed_mps=speed, pitch_m=pitch, n_parts=n_parts, baseline=baseline,
                    first_part_x_m=-1.0)
    b.on_scan.extend(hooks)
    travel = (x_m + window.start_m) - (-1.0) + (n_parts - 1) * pitch
    b.run(until_s or travel / speed + engaged_s(process_speed) + 1.5)
    return b


WINDOW = TrackingWindow(-0.15, 0.0, 0.35)
# 0.5 m of window over 0.4 + 0.632 + 2.05 = 3.082 s on the part: 0.1622 m/s.
LIMIT_MPS = WINDOW.length_m / engaged_s(0.1)


@pytest.mark.parametrize("factor, missed", [(0.92, 0), (1.08, 2)])
def test_missed_parts_above_the_windows_speed_limit_only(factor, missed):
    b = _run(factor * LIMIT_MPS, WINDOW)
    st = b.stations[0]
    assert LIMIT_MPS == pytest.approx(0.1622, abs=1e-4)
    assert st.missed[MISSED_NO_FIT] == missed
    assert st.done == 2 - missed
    assert set(st.outcomes) == {0, 1}      # both parts accounted for: done or missed


def _errors(speed):
    pitch = max(0.3537, speed * 4.5 + 0.0137)   # the robot's cycle fits the arrival interval
    b = _run(speed, TrackingWindow(-0.2, 0.0, 0.5), n_parts=3, pitch=pitch, x_m=-0.35,
             process_speed=0.2)
    st, probe = b.stations[0], b.probes[0]
    assert st.done == 3 and probe.report()["parts_synced"] == 3
    return probe


def test_tracking_error_grows_with_belt_speed_and_stays_within_tolerance():
    """Tolerance 1 mm; the sync latch alone is off by up to half a scan of belt travel (after
    the half-scan correction): 0.25 mm at 0.05 m/s, 1.5 mm at 0.3 m/s."""
    slow, fast = _errors(0.05), _errors(0.3)
    assert fast.report()["tracking_rms_mm"] > 1.5 * slow.report()["tracking_rms_mm"]
    assert slow.report()["tracking_max_mm"] < 1.0
    assert fast.report()["tracking_max_mm"] < 1.0 + 1e3 * 0.3 * SCAN_S / 2


def test_robot_follows_the_latch_not_the_part():
    """A part pushed 4 mm across the belt after the sync sensor latched it: the robot traces
    where the encoder says the part is, so the TCP is 4 mm off in the part's true frame."""
    pushed = []

    def push(bench, t):
        if len(bench.belt.latches) == 1 and not pushed and t > bench.belt.latch_times_s[0] + 0.5:
            adr = int(bench.m.jnt_qposadr[bench.m.body_jntadr[bench.parts[0]]])
            bench.d.qpos[adr + 1] += 0.004
            pushed.append(t)

    errors = []

    def watch(bench, t):
        servo = bench.servos[0]
        if servo.phase == "work" and servo.process_on(t):
            errors.append(bench.probes[0].error_m(t))

    b = _run(0.1, WINDOW, n_parts=1, hooks=(push, watch))
    assert pushed and b.stations[0].outcomes == {0: DONE}
    assert np.median(errors) == pytest.approx(0.004, abs=0.0006)


def test_moving_baseline_carriage_rides_with_the_part():
    """The moving baseline: while the robot works, its carriage (the rail's joint in MuJoCo)
    travels as far as the part does."""
    track: list[tuple[float, float]] = []

    def watch(bench, t):
        if bench.servos[0].phase == "work":
            carriage = float(bench.d.qpos[bench.qadr[0][0]])
            track.append((carriage, float(bench.d.xpos[bench.parts[0]][0])))

    window = TrackingWindow(-0.15, 0.0, 0.35)
    b = _run(0.1, window, n_parts=1, baseline="moving", hooks=(watch,))
    st = b.stations[0]
    assert st.outcomes == {0: DONE}
    c = np.array(track)
    assert c[-1, 0] - c[0, 0] == pytest.approx(c[-1, 1] - c[0, 1], abs=0.002)
    assert c[-1, 0] - c[0, 0] == pytest.approx(0.1 * (engaged_s(0.1) - MIN_BLEND_S), abs=0.02)
    assert c[:, 0].max() < RAIL_LENGTH_M
    assert b.probes[0].report()["tracking_max_mm"] < 1.0


def test_crossing_the_window_end_stops_the_robot_with_an_alarm():
    """A station told the work takes 1 s (it takes 3.1 s) starts a part it cannot finish at
    0.2 m/s: the part crosses the 0.35 m end limit with the robot on it, the station raises its
    alarm and misses the part (`window_end`), and the robot holds still in MuJoCo while the belt
    carries the part on."""
    b = build_bench([BenchStation("st1", 0.0, WINDOW)], speed_mps=0.2, pitch_m=0.8137,
                    n_parts=1, first_part_x_m=-1.0)
    st, servo = b.stations[0], b.servos[0]
    servo.engaged_s = lambda u, v: 1.0
    tcp = b.m.site("r0/torch_tcp").id
    seen = []

    def watch(bench, t):
        if st.state == "alarm":
            seen.append((t, bench.d.site_xpos[tcp].copy(), float(bench.d.xpos[bench.parts[0]][0])))

    b.on_scan.append(watch)
    b.run((0.0 + WINDOW.end_m + 1.0) / 0.2 + 1.0)
    assert st.outcomes == {0: MISSED_WINDOW_END}
    assert b.image["st1.window_alarm"] is True and servo.phase == "stopped"
    t0, p0, x0 = seen[0]
    # the station stands at x = 0: the part's true x is its u when the alarm is raised
    assert x0 == pytest.approx(WINDOW.end_m, abs=0.2 * SCAN_S + 0.002)
    late = [(t, p, x) for t, p, x in seen if t > t0 + 0.5]
    assert np.linalg.norm(late[-1][1] - late[0][1]) < 1e-4        # the tcp stays put
    assert late[-1][2] - late[0][2] == pytest.approx(0.2 * (late[-1][0] - late[0][0]), rel=0.02)
