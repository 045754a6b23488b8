"""The non-synchronous line's Rerun recording, read back with Rerun's own reader: every signal
(the buffers' occupancy `tf1.<st>.buffer_count` among them), every robot's tcp, every carrier's
and every station device's body, and a carrier's recorded pose against MuJoCo's."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from cell.recording.paths import body_entity, signal_entity, tcp_entity
from line_helpers import missing_signals, record_line

DURATION_S = 10.0     # carriers released, the first one at st1


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):  # type: ignore[no-untyped-def]
    return record_line("in_line_nonsync", DURATION_S, tmp_path_factory.mktemp("rrd"))


def test_every_signal_is_recorded(recorded) -> None:  # type: ignore[no-untyped-def]
    cell, rec = recorded
    assert missing_signals(cell, rec) == []
    assert signal_entity("tf1.st1.buffer_count") in rec.entities


def test_every_robot_carrier_and_station_device_is_recorded(recorded) -> None:  # type: ignore[no-untyped-def]
    cell, rec = recorded
    m = cell.cmap.model
    for r in ("r1", "r2"):
        assert tcp_entity(r, "path") in rec.entities
    names = [f"tf1/carrier{k}" for k in range(cell.scenario.transfer.carriers)]
    names += [f"tf1/{dev}_{st}" for dev in ("gate", "lift") for st in ("st1", "st2")]
    names += ["tf1/unit_end", "tf1/unit_start", "tf1/gate_load"]
    for name in names:
        assert body_entity(m, mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, name)) in \
            rec.entities, name


def test_a_recorded_carrier_pose_is_mujocos(recorded) -> None:  # type: ignore[no-untyped-def]
    cell, rec = recorded
    m = cell.cmap.model
    b = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "tf1/carrier0")
    entity = body_entity(m, b)
    comps = [c for c in rec.components(entity) if "translation" in c]
    assert comps, rec.components(entity)
    times, rows = rec.series(entity, comps[0])
    assert times[-1] == pytest.approx(DURATION_S, abs=0.05)
    last = np.asarray(rows[-1], dtype=float).reshape(-1)[:3]
    assert last == pytest.approx(cell.plant.d.xpos[b], abs=0.015)   # up to a frame of travel
