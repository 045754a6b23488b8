"""The continuous transfer's belt in MuJoCo: it never stops, its encoder is its own travel, the
sync eye latches each part once; checked against the parts' true motion in MuJoCo."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from cell.errors import ModelError
from cell.sim.blocks.tracking_belt import TrackingBeltIO
from tracking_bench import (BELT_HALF_WIDTH_M, BELT_TOP_M, PART_HALF_M, SCAN_S, SYNC_M,
                                  BenchStation, build_bench)
from controllers.tracking_window import TrackingWindow

FAR = TrackingWindow(-0.1, 0.0, 0.3)   # of a station at x = 5 m: the robot stays home


@pytest.mark.parametrize("speed", [0.1, 0.25])
def test_encoder_matches_the_parts_true_travel(speed):
    """Over 2 s of riding (after the part has caught up with the belt), the part's travel in
    MuJoCo equals encoder counts x resolution within one count plus the part's creep."""
    res = 1e-4
    b = build_bench([BenchStation("st1", 5.0, FAR)], speed_mps=speed, pitch_m=0.5, n_parts=1,
                    resolution_m=res, first_part_x_m=-2.0)
    part = b.parts[0]
    b.run(0.5)
    x0, n0 = float(b.d.xpos[part][0]), b.belt.count
    b.run(2.5)
    x1, n1 = float(b.d.xpos[part][0]), b.belt.count
    assert (n1 - n0) * res == pytest.approx(speed * 2.0, abs=res)
    assert x1 - x0 == pytest.approx((n1 - n0) * res, abs=2 * res)
    assert b.belt.belt_speed_mps() == speed   # the drive never stopped


def test_sync_eye_latches_each_part_once_where_it_is():
    """Three parts 0.4137 m apart at 0.2 m/s: three latches; at each latch the part's true
    position (MuJoCo) is the sensor less half a part length plus up to one scan of travel."""
    speed = 0.2
    b = build_bench([BenchStation("st1", 5.0, FAR)], speed_mps=speed, pitch_m=0.4137,
                    n_parts=3, first_part_x_m=-1.0)
    seen: dict[int, float] = {}

    def at_latch(bench, t):
        n = len(bench.belt.latches)
        if n and n - 1 not in seen:
            seen[n - 1] = float(bench.d.xpos[bench.parts[n - 1]][0])

    b.on_scan.append(at_latch)
    b.run((0.2 + 2 * 0.4137 + 0.2) / speed)
    assert len(b.belt.latches) == 3
    lead_edge = SYNC_M - PART_HALF_M[0]
    for k, x in seen.items():
        assert lead_edge <= x <= lead_edge + speed * SCAN_S + 1e-3, (k, x)
    gaps = np.diff(b.belt.latches) * 1e-4
    np.testing.assert_allclose(gaps, 0.4137, atol=speed * SCAN_S + 2e-4)


def test_a_belt_compiled_without_its_speed_is_refused():
    spec = mujoco.MjSpec()
    spec.worldbody.add_geom(name="belt", type=mujoco.mjtGeom.mjGEOM_BOX, size=[1, 0.2, 0.01])
    m = spec.compile()
    with pytest.raises(ModelError, match="compiled without a surface velocity"):
        TrackingBeltIO("tf1", m, mujoco.MjData(m), belt_geoms=(0,), speed_mps=0.1,
                       encoder_resolution_m=1e-4, world_x_dir=[1, 0, 0],
                       eye_origin=[0, 0, BELT_TOP_M], half_width_m=BELT_HALF_WIDTH_M)
