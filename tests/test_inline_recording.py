"""The in-line line's Rerun recording, read back with Rerun's own reader: every robot's joints
and tcp, every part's and the walking beam's body poses, and every signal of the run."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from cell.recording.paths import body_entity, signal_entity, tcp_entity
from cell.recording.readback import read_recording
from cell.recording.session import attach_recorder, finish_recording, make_recorder
from cell.runner import build_cell, run_cell, scenario_with
from cell.scenario import load

DURATION_S = 12.0     # the first part at st1 and r1 on its seam


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    scenario = scenario_with(load("in_line_intermittent"), 0, DURATION_S, None)
    path = tmp_path_factory.mktemp("rrd") / "line.rrd"
    recorder = make_recorder(scenario, path)
    cell = build_cell(scenario, recorder=recorder)
    attach_recorder(cell, recorder)
    report = run_cell(cell, 0, DURATION_S)
    finish_recording(cell, recorder, report, path)
    return cell, read_recording(path)


def test_every_signal_is_recorded(recorded):
    cell, rec = recorded
    missing = [n for n in cell.image.names() if signal_entity(n) not in rec.entities]
    assert missing == []


def test_every_robot_part_and_the_beam_are_recorded(recorded):
    cell, rec = recorded
    m = cell.cmap.model
    for r in ("r1", "r2"):
        assert tcp_entity(r, "path") in rec.entities
    bodies = [int(b) for b in cell.cmap.part_bodies] + [cell.cmap.transfer.beam_body]
    bodies += [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, f"{r}/{link}")
               for r in ("r1", "r2") for link in ("link6", "t/nozzle")]
    for b in bodies:
        assert body_entity(m, b) in rec.entities, mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_BODY, b)


def test_the_recorded_tcp_path_is_mujocos_tcp_site(recorded):
    cell, rec = recorded
    times, rows = rec.series(tcp_entity("r1", "path"), "Points3D:positions")
    last = np.asarray(rows[-1], dtype=float).reshape(-1, 3)[-1]
    site = cell.plant.d.site_xpos[cell.cmap.robots[0].tcp_site]
    assert times[-1] == pytest.approx(DURATION_S, abs=0.05)
    assert last == pytest.approx(site, abs=0.02)   # the last frame, up to a frame's motion
