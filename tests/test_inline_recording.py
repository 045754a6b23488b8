"""The in-line line's Rerun recording, read back with Rerun's own reader: every robot's joints
and tcp, every part's and the walking beam's body poses, and every signal of the run."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from cell.recording.paths import tcp_entity
from line_helpers import missing_bodies, missing_signals, record_line

DURATION_S = 12.0     # the first part at st1 and r1 on its seam


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    return record_line("in_line_intermittent", DURATION_S, tmp_path_factory.mktemp("rrd"))


def test_every_signal_is_recorded(recorded):
    cell, rec = recorded
    assert missing_signals(cell, rec) == []


def test_every_robot_part_and_the_beam_are_recorded(recorded):
    cell, rec = recorded
    m = cell.cmap.model
    for r in ("r1", "r2"):
        assert tcp_entity(r, "path") in rec.entities
    bodies = [int(b) for b in cell.cmap.part_bodies] + [cell.cmap.transfer.beam_body]
    bodies += [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, f"{r}/{link}")
               for r in ("r1", "r2") for link in ("link6", "t/nozzle")]
    assert missing_bodies(cell, rec, bodies) == []


def test_the_recorded_tcp_path_is_mujocos_tcp_site(recorded):
    cell, rec = recorded
    times, rows = rec.series(tcp_entity("r1", "path"), "Points3D:positions")
    last = np.asarray(rows[-1], dtype=float).reshape(-1, 3)[-1]
    site = cell.plant.d.site_xpos[cell.cmap.robots[0].tcp_site]
    assert times[-1] == pytest.approx(DURATION_S, abs=0.05)
    assert last == pytest.approx(site, abs=0.02)   # the last frame, up to a frame's motion
