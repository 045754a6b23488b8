"""The continuous in-line line (scenarios/in_line_continuous.toml, stationary baseline, and
in_line_continuous_moving.toml, moving baseline) run in MuJoCo, against figures worked by hand
from the scenarios and against MuJoCo's own state.

By hand (both scenarios): st1's seam is 0.13 + pi 0.02 / 2 + 0.09 + pi 0.02 / 2 + 0.13 =
0.4128 m, traced at 0.1 m/s with 2 m/s^2 in 0.4128 / 0.1 + 0.1 / 2 = 4.178 s; the descent onto it
and the departure, 0.05 m each at the robot's 0.5 m/s and 2 m/s^2, are triangular: 2 sqrt(0.05 /
2) = 0.316 s each; the sync blend takes its minimum 0.4 s (home is 0.1 m above the approach
point: 1.875 x 0.11 m / 0.5 m/s < 0.4 s). So st1 is on a part for 5.211 s, and its window of
-0.20 .. +0.25 m (0.45 m) holds a part started at its start distance up to
0.45 / 5.211 = 0.0864 m/s. Above that st1 misses every part, `cannot_finish`; st2's shorter bead
(0.16 m: on the part 2.68 s) fits up to 0.168 m/s and misses none. The robot's return home
(1 m/s) keeps its cycle inside the 0.6 m pitch up to 0.097 m/s, above the window's limit.
"""

from __future__ import annotations

import dataclasses
import math

import pytest
from cli_helpers import check_edited_scenario

from cell.report import make_report
from cell.runner import build_cell, run_cell
from cell.scenario import load

SEAM_ST1_M = 0.13 + math.pi * 0.02 / 2 + 0.09 + math.pi * 0.02 / 2 + 0.13
ENGAGED_ST1_S = 0.4 + 2 * 2 * math.sqrt(0.05 / 2) + SEAM_ST1_M / 0.1 + 0.1 / 2
WINDOW_M = 0.25 - (-0.20)
LIMIT_MPS = WINDOW_M / ENGAGED_ST1_S
ST1_START_M = 0.6 - 0.20            # st1's window start along the belt (load end x = 0)


def _run(name: str, speed: float, duration_s: float):
    sc = load(name)
    sc = dataclasses.replace(sc, transfer=dataclasses.replace(sc.transfer, speed_mps=speed))
    cell = build_cell(sc)
    return cell, run_cell(cell, 0, duration_s)


def _accounted(report) -> None:
    states = ("parts_completed", "parts_in_process", "parts_waiting", "parts_scrapped",
              "parts_missed")
    assert sum(report[k] for k in states) == report["parts_released"]


@pytest.mark.parametrize("factor, missed", [(0.95, 0), (1.05, 3)])
def test_st1_misses_parts_only_above_its_windows_speed_limit(factor, missed):
    """Three parts through st1's window below and above 0.0864 m/s (the pitch allows 0.0918)."""
    speed = factor * LIMIT_MPS
    # part 2 reaches st1's window start at (0.4 + 2 x 0.6) / v, then 5.2 s of work
    cell, report = _run("in_line_continuous", speed, (ST1_START_M + 1.2) / speed + 6.0)
    est = report["transfer"]["analytic"]
    assert LIMIT_MPS == pytest.approx(0.0864, abs=1e-4)
    assert est["holds_up_to_mps"] == pytest.approx(LIMIT_MPS, rel=1e-3)
    assert (est["limited_by"], est["limit"], est["holds"]) == ("st1", "window", missed == 0)
    st1 = report["transfer"]["per_station"]["st1"]
    assert st1["missed_by_cause"]["cannot_finish"] == missed
    assert report["stations"]["st1"]["parts_missed"] == missed
    assert report["stations"]["st1"]["parts_done"] == 3 - missed
    assert report["stations"]["st2"]["parts_missed"] == 0
    assert report["parts_missed"] == missed
    _accounted(report)
    if not missed:   # and at a speed the line holds, the work is within its tolerances
        assert st1["tracking_max_mm"] <= cell.scenario.transfer.sync_tolerance_mm
        assert report["stations"]["st1"]["seam_max_mm"] <= cell.scenario.stations[0].tolerance_mm
        assert report["stations"]["st1"]["parts_rejected"] == 0


def test_a_part_pushed_after_its_latch_is_traced_off_its_seam_and_rejected():
    """Part 0 pushed 3 mm across the belt once the sync sensor has latched it: the robot traces
    where the latch and the encoder put it, so the seam gauge (the tcp in the part body's true
    frame, from MuJoCo) finds about 3 mm off the seam, past st1's 1.5 mm tolerance."""
    sc = load("in_line_continuous")
    cell = build_cell(sc)
    belt, plant = cell.transfer.belt, cell.plant
    cell.sim.advance(0.5)
    while not belt.latches:
        cell.sim.advance(cell.sim.t + 0.1)
    part = plant.part_by_latch(0)
    body = plant.body_of(part)
    dof = int(cell.cmap.part_qpos[part.body])
    plant.d.qpos[dof + 1] += 0.003
    speed = sc.transfer.speed_mps
    cell.sim.advance((ST1_START_M + 0.6) / speed + 6.0)   # part 1 through st1 as well
    results = {r.part: r for r in cell.stations[0].gauge.results}
    assert results[0].max_mm == pytest.approx(3.0, abs=0.5)
    assert results[0].rms_mm == pytest.approx(3.0, abs=0.5)
    assert results[0].rejected and part.state == "scrapped" and part.scrap_reason == "seam_deviation"
    assert not results[1].rejected and results[1].max_mm < 1.0
    assert abs(float(plant.d.xpos[body][1]) - 0.003) < 0.001   # it rode on where it was pushed


def test_moving_baseline_tracking_error_grows_with_belt_speed_within_tolerance():
    """Robots on rails: two parts at 0.03 m/s and at 0.12 m/s (below st1's limit, its cycle
    against the 0.8 m pitch: 0.1245 m/s): the tracking error while in sync grows with the belt speed and stays within the
    sync tolerance (1 mm) and the seam within st1's tolerance (1.5 mm)."""
    out = {}
    for speed in (0.03, 0.12):
        cell, report = _run("in_line_continuous_moving", speed, (ST1_START_M + 0.8) / speed + 6.0)
        st1 = report["transfer"]["per_station"]["st1"]
        assert st1["parts_synced"] == 2 and report["parts_missed"] == 0
        assert st1["tracking_max_mm"] <= cell.scenario.transfer.sync_tolerance_mm
        assert report["stations"]["st1"]["seam_max_mm"] <= cell.scenario.stations[0].tolerance_mm
        assert report["devices"]["r1_rail"]["distance_m"] > 2 * speed * (ENGAGED_ST1_S - 0.4)
        out[speed] = st1["tracking_rms_mm"]
    assert out[0.12] > 1.5 * out[0.03]


BAD = [
    ("window_order", (("window_end_m = 0.25", "window_end_m = -0.15"),),
     ("stations[0].window_end_m", "window_max_start_m")),
    ("window_before_latch", (("window_start_m = -0.20", "window_start_m = -0.45"),),
     ("stations[0].window_start_m", "latches")),
    ("window_past_unload", (("window_end_m = 0.25\n\n[[seams]]", "window_end_m = 0.55\n\n[[seams]]"),),
     ("stations[1].window_end_m", "unload")),
    ("sync_at_load", (("sync_sensor_m = 0.3", "sync_sensor_m = 0.05"),),
     ("transfer.sync_sensor_m",)),
    ("pitch_under_part", (("pitch_m = 0.6 ", "pitch_m = 0.15 "),), ("transfer.pitch_m",)),
    ("baseline_kind", (('baseline = "stationary"', 'baseline = "flying"'),), ("transfer.baseline",)),
    ("pedestal_on_belt", (("base_xyz = [-0.6, -0.60, 0.45]", "base_xyz = [-0.6, -0.20, 0.45]"),),
     ("robots[0].base_xyz", "belt")),
    ("window_out_of_reach", (("window_max_start_m = -0.10", "window_max_start_m = 0.45"),
                             ("window_end_m = 0.25", "window_end_m = 0.8")),
     ("stations[0].window_max_start_m", "reach")),
]


@pytest.mark.parametrize("case, edits, words", BAD, ids=[b[0] for b in BAD])
def test_bad_continuous_keys_are_one_line_errors(case, edits, words, tmp_path, capsys):
    check_edited_scenario("in_line_continuous", edits, words, tmp_path, capsys)


MOVING_BAD = [
    ("rail_too_short", (("rail_length_m = 1.0", "rail_length_m = 0.5"),),
     ("transfer.rail_length_m", "station st1")),
    ("rails_overlap", (("base_xyz = [1.2, -0.60, 0.45]", "base_xyz = [0.8, -0.60, 0.45]"),),
     ("robots[1].base_xyz", "r1's rail")),
]


@pytest.mark.parametrize("case, edits, words", MOVING_BAD, ids=[b[0] for b in MOVING_BAD])
def test_bad_moving_baseline_keys_are_one_line_errors(case, edits, words, tmp_path, capsys):
    check_edited_scenario("in_line_continuous_moving", edits, words, tmp_path, capsys)


def test_a_part_knocked_off_the_belt_is_scrapped_and_accounted_for():
    """The first part lifted off the belt onto the floor beside it, before the sync sensor:
    the plant scraps it as `fell_off_line` and takes it out; the sensor's first latch is the
    next part's, which st1 works, and the ledger still accounts for every part."""
    sc = load("in_line_continuous")
    cell = build_cell(sc)
    cell.sim.advance(1.0)
    plant = cell.plant
    first = plant.ledger.parts[0]
    adr = int(cell.cmap.part_qpos[first.body])
    plant.d.qpos[adr:adr + 3] = [plant.d.qpos[adr], -0.5, 0.05]
    # the second part is loaded after 0.6 m of belt and reaches st1's window start 0.4 m later
    cell.sim.advance((0.6 + ST1_START_M) / sc.transfer.speed_mps + 6.0)
    assert first.state == "scrapped" and first.scrap_reason == "fell_off_line"
    assert first.where == "out"
    assert plant.part_by_latch(0) is plant.ledger.parts[1]
    assert cell.stations[0].controller.outcomes[0] == "done"
    assert [r.part for r in cell.stations[0].gauge.results] == [1]
    report = make_report(cell, 1.0)
    assert report["parts_scrapped"] == 1
    _accounted(report)
