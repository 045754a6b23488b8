"""Seam quality measured in MuJoCo on the in-line line: a seam moved off the robot's reachable
area, a part pushed off its registered place, or a tolerance tighter than the parts'
registration, rejects the parts with the reason, and a rejected part is not worked again
downstream.

The seam gauge takes the tcp site and the part body from MjData (cell.sim.blocks.seam_gauge);
the figures compared are the robot's reach (arm6: shoulder to wrist centre 0.85 m at most,
models/arm6/dh.toml) and the stops' registration clearance (0.5 mm each way,
cell.devices.walking_beam), neither computed by the gauge.
"""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pytest

from cell.runner import build_cell, run_cell, scenario_with
from cell.scenario import load
from cell.scenario.loader import SCENARIOS_DIR

DURATION_S = 40.0      # the first part reaches st2 (the fourth nest) after three indexes, ~27 s
ARM6_REACH_M = 1.2     # no tcp of arm6 with the nozzle gets farther than this from its base


def _run(tmp_path: Path, edits: tuple[tuple[str, str], ...]):
    text = (SCENARIOS_DIR / "in_line_intermittent.toml").read_text()
    for old, new in edits:
        assert old in text
        text = text.replace(old, new, 1)
    path = tmp_path / "line.toml"
    path.write_text(text)
    scenario = scenario_with(load(path), 0, DURATION_S, None)
    cell = build_cell(scenario)
    return cell, run_cell(cell, 0, DURATION_S)


@pytest.fixture(scope="module")
def off_reach(tmp_path_factory):
    """st2's bead runs 0.9 m across the line, away from its robot."""
    return _run(tmp_path_factory.mktemp("reach"),
                (("{ kind = \"line\", to = [0.08, 0.0, 0.025] }",
                  "{ kind = \"line\", to = [0.08, 0.9, 0.025] }"),))


def test_a_seam_off_the_reachable_area_rejects_the_part_with_the_reason(off_reach):
    cell, report = off_reach
    st2 = next(s for s in cell.stations if s.spec.name == "st2")
    end_world = st2.frame.at(0.0) @ np.array([0.08, 0.9, 0.025, 1.0])
    base = np.array(cell.scenario.robots[1].base_xyz)
    assert np.linalg.norm(end_world[:3] - base) > ARM6_REACH_M     # beyond reach, by hand
    assert st2.robot.unreachable_points > 0
    section = report["stations"]["st2"]
    assert section["parts_rejected"] >= 1 and section["first_pass_yield"] == 0.0
    assert section["seam_max_mm"] > st2.spec.tolerance_mm
    assert {s["reason"] for s in report["scrapped"]} == {"seam_deviation"}
    assert report["parts_scrapped"] == section["parts_rejected"]
    assert report["stations"]["st1"]["parts_rejected"] == 0
    assert any(e["kind"] == "part_scrapped" and "st2" in e["detail"] for e in report["events"])


def test_the_tcp_stops_where_the_seam_leaves_the_reach(off_reach):
    cell, _ = off_reach
    gauge = next(s.gauge for s in cell.stations if s.spec.name == "st2")
    # The bead runs on the seam as far as the arm reaches (the tcp on the seam line), then the
    # part of the seam out of reach is left bare: the maximum is that uncovered stretch.
    result = gauge.results[0]
    assert result.rms_mm < 5.0 < 100.0 < result.max_mm


def test_a_tolerance_below_the_registration_clearance_rejects_and_st2_skips(tmp_path):
    cell, report = _run(tmp_path, (("tolerance_mm = 1.5", "tolerance_mm = 0.1"),))
    st1, st2 = report["stations"]["st1"], report["stations"]["st2"]
    assert st1["parts_done"] >= 3 and st1["parts_rejected"] == st1["parts_done"]
    assert 0.1 < st1["seam_max_mm"] < 1.5
    assert st2["parts_done"] == 0            # marked rejected parts: nothing to do at st2
    skipped = next(s.controller for s in cell.stations if s.spec.name == "st2").parts_skipped
    assert skipped >= 1
    assert report["parts_scrapped"] == st1["parts_rejected"]


def test_a_part_displaced_on_its_nest_is_measured_off_the_seam_and_rejected():
    """The gauge measures in the part's own frame from MjData: a part pushed 3 mm across the
    line on its nest after it was registered (the robot traces the nest's nominal seam) sits
    3 mm off the seam's lines along x, more than the 1.5 mm tolerance."""
    scenario = scenario_with(load("in_line_intermittent"), 0, DURATION_S, None)
    cell = build_cell(scenario)
    sim, d = cell.sim, cell.plant.d
    while cell.image["st1.state"] != "working":
        sim.advance(sim.t + 0.01)
    part, _ = cell.plant.part_at(1)
    adr = int(cell.cmap.part_qpos[part.body])
    d.qpos[adr + 1] += 0.003
    mujoco.mj_forward(cell.cmap.model, d)
    report = run_cell(cell, 0, DURATION_S)
    first = next(s.gauge for s in cell.stations if s.spec.name == "st1").results[0]
    assert first.part == part.id and first.rejected
    assert 3.0 - 0.6 < first.max_mm < 3.0 + 0.6     # the shift, give or take the registration
    assert report["scrapped"][0] == {"part": part.id, "reason": "seam_deviation"}
    assert report["stations"]["st1"]["parts_rejected"] == 1


def test_check_counts_the_seam_points_out_of_reach(tmp_path):
    from cell.check import check_scenario
    text = (SCENARIOS_DIR / "in_line_intermittent.toml").read_text().replace(
        "{ kind = \"line\", to = [0.08, 0.0, 0.025] }", "{ kind = \"line\", to = [0.08, 0.9, 0.025] }")
    path = tmp_path / "reach.toml"
    path.write_text(text)
    out = check_scenario(str(path))
    line = next(row for row in out.splitlines() if "station st2" in row)
    unreachable = int(line.split(", ")[-1].split()[0])
    # the bead's 0.92 m at 0.1 m/s is 9.2 s of path points at 250 Hz; some are out of reach
    assert 0 < unreachable < 9.3 * 250
    assert "station st1 (r1): seam lid_round 413 mm at 100 mm/s, 0 seam points out of reach" in out
