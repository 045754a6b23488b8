"""The moving-baseline continuous line's Rerun recording, read back with Rerun's own reader:
every signal (the encoder, the sync latches, each station's tracking state), every robot's tcp,
the parts, the rails' carriages, and the carriage's recorded pose is MuJoCo's."""

from __future__ import annotations

import numpy as np
import pytest

from cell.recording.paths import body_entity, tcp_entity
from line_helpers import missing_bodies, missing_signals, record_line

DURATION_S = 9.0     # the first part latched, r1 riding with it on its seam


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    return record_line("in_line_continuous_moving", DURATION_S, tmp_path_factory.mktemp("rrd"))


def test_every_signal_is_recorded(recorded):
    cell, rec = recorded
    assert {"tf1.encoder", "tf1.sync_latches", "st1.track_state", "st1.in_sync"} \
        <= set(cell.image.names())
    assert missing_signals(cell, rec) == []


def test_every_robot_part_and_carriage_is_recorded(recorded):
    cell, rec = recorded
    for r in ("r1", "r2"):
        assert tcp_entity(r, "path") in rec.entities
    bodies = [int(b) for b in cell.cmap.part_bodies] + [r.carriage_body for r in cell.cmap.rails]
    assert missing_bodies(cell, rec, bodies) == []


def test_the_recorded_carriage_rides_where_mujoco_has_it(recorded):
    cell, rec = recorded
    carriage = cell.cmap.rails[0].carriage_body
    times, rows = rec.series(body_entity(cell.cmap.model, carriage), "Transform3D:translation")
    last = np.asarray(rows[-1], dtype=float).reshape(-1)[:3]
    assert times[-1] == pytest.approx(DURATION_S, abs=0.05)
    assert last == pytest.approx(cell.plant.d.xpos[carriage], abs=0.01)
    assert cell.stations[0].robot.phase in ("sync", "work")   # r1 on the part at the end
    assert cell.plant.d.qpos[cell.cmap.rails[0].qpos_adr] > 0.12   # moved off its 0.1 m home
