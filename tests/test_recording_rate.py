"""Frame timing of the recorder: a frame at the first step at or after each k / rate.

Reference: exact rational arithmetic (fractions.Fraction) on the step grid, while the recorder
sees the sim clock as MuJoCo keeps it, a float accumulated step by step.
"""

from __future__ import annotations

import math
from fractions import Fraction

import mujoco
import pytest

from cell.recording import Recorder

XML = "<mujoco><worldbody><body><joint type='hinge'/><geom size='0.1'/></body></worldbody></mujoco>"


def expected_frames(dt: Fraction, rate: Fraction, n_steps: int) -> list[int]:
    """Steps i whose time i*dt reaches a frame instant k/rate not reached at step i-1."""
    frames, reached = [], -1
    for i in range(n_steps):
        k = math.floor(i * dt * rate)          # last frame instant at or before t_i
        if k > reached:
            frames.append(i)
            reached = k
    return frames


@pytest.mark.parametrize("dt_s, rate_hz, duration_s", [
    ("0.002", "30", 2.0), ("0.005", "30", 2.0), ("0.001", "60", 1.0), ("0.002", "7.5", 3.0),
    ("0.004", "25", 2.0), ("0.05", "30", 1.0),   # last: the step is longer than the frame period
])
def test_frames_on_the_step_grid(dt_s: str, rate_hz: str, duration_s: float) -> None:
    model = mujoco.MjModel.from_xml_string(XML)
    data = mujoco.MjData(model)
    dt = float(dt_s)
    n_steps = round(duration_s / dt) + 1
    rec = Recorder(model, recording_id_seed="rate", rate_hz=float(rate_hz))
    got, t = [], 0.0
    for i in range(n_steps):
        if rec.due(t):
            rec.frame(t, data)
            got.append(i)
        t += dt                                 # as mj_step advances d.time
    assert got == expected_frames(Fraction(dt_s), Fraction(rate_hz), n_steps)
    assert rec.frame_count == len(got)


@pytest.mark.parametrize("rate_hz, duration_s", [(30.0, 2.0), (30.0, 60.0), (10.0, 5.0)])
def test_frame_count_is_duration_times_rate_plus_one(rate_hz: float, duration_s: float) -> None:
    """A frame period longer than the 2 ms step: every instant k / rate in [0, duration] gets
    its own frame, floor(duration * rate) + 1 of them."""
    model = mujoco.MjModel.from_xml_string(XML)
    data = mujoco.MjData(model)
    rec = Recorder(model, recording_id_seed="count", rate_hz=rate_hz)
    t = 0.0
    for _ in range(round(duration_s / 0.002) + 1):
        if rec.due(t):
            rec.frame(t, data)
        t += 0.002
    assert rec.frame_count == math.floor(duration_s * rate_hz) + 1
