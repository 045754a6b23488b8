"""The in-line scenario's keys: a bad one is one line naming the file and the key, exit 2
(tests/cli_helpers.check_edited_scenario); `workcell check` and `workcell sequence` of the ready
line; the same scenario and seed give the same run."""

from __future__ import annotations

import pytest
from cli_helpers import check_edited_scenario

from cell.cli import main
from cell.runner import build_cell, run_cell, scenario_with
from cell.scenario import load

BASE = "in_line_intermittent"
WALL_CLOCK_KEYS = {"wall_time_s", "realtime_factor", "timing_s"}
DURATION_S = 20.0


@pytest.mark.parametrize("edits, words", [
    ((("length_m = 2.4", "length_m = 2.5"),), ("transfer.length_m", "whole number")),
    ((("x_m = 0.6", "x_m = 0.7"),), ("stations[0].x_m", "nest")),
    ((("x_m = 1.8", "x_m = 2.4"),), ("stations[1].x_m", "unload")),
    ((('robot = "r1"', 'robot = "r9"'),), ("stations[0].robot", "r9")),
    ((('robot = "r2"', 'robot = "r1"'),), ("stations[1].robot", "already works")),
    ((('seam = "lid_round"', 'seam = "lid_square"'),), ("stations[0].seam", "lid_round")),
    ((("tolerance_mm = 1.5", "tolerance_m = 1.5"),), ("stations[0].tolerance_m", "unknown key")),
    ((("process_speed_mps = 0.10", "process_speed_mps = 5.0"),),
     ("stations[0].process_speed_mps", "[0.005, 1.0]")),
    ((('{ kind = "arc", via = [0.0791, -0.0591, 0.025], to = [0.085, -0.045, 0.025] }',
       '{ kind = "arc", to = [0.085, -0.045, 0.025] }'),), ("seams[0].segments[1].via", "three")),
    ((('{ kind = "arc", via = [0.0791, -0.0591, 0.025], to = [0.085, -0.045, 0.025] }',
       '{ kind = "arc", via = [0.075, -0.055, 0.025], to = [0.085, -0.045, 0.025] }'),),
     ("seams[0].segments[1].via", "one line")),
    ((('kind = "arm6"', 'kind = "polar"'),), ("robots[0].kind", "arm6")),
    ((('kind = "intermittent"', 'kind = "shuttle"'),), ("transfer.kind", "intermittent")),
    ((("[transfer]", '[conveyor]\nname = "cv1"\n\n[transfer]'),), ("conveyor", "in_line")),
    ((("[transfer]", '[[events]]\nt_s = 5.0\nkind = "estop"\n\n[transfer]'),),
     ("events", "in_line")),
    ((("[transfer]", '[arrivals]\nkind = "periodic"\n\n[transfer]'),), ("arrivals", "intermittent")),
    ((("tcp_accel_mps2 = 2.0", 'tcp_accel_mps2 = 2.0\nmachines = ["mc1"]'),),
     ("robots[0].machines", "station robot")),
    ((('layout = "in_line"', 'layout = "robot_centred"'),), ("transfer", "in_line")),
    ((("size_m = [0.20, 0.16, 0.05]", "size_m = [0.20, 0.10, 0.05]"),), ("part.size_m", "wide")),
    ((('shape = "box"', 'shape = "cylinder"'),
      ("size_m = [0.20, 0.16, 0.05]", "size_m = [0.16, 0.05]")), ("part.shape", "box")),
    ((("base_xyz = [-0.6, -0.60, 0.45]", "base_xyz = [-0.6, -0.05, 0.45]"),),
     ("robots[0].base_xyz", "overlaps transfer tf1")),
    ((("base_xyz = [0.6, -0.60, 0.45]", "base_xyz = [-0.4, -0.60, 0.45]"),),
     ("robots[1].base_xyz", "overlaps robot r1")),
    ((("base_xyz = [-0.6, -0.60, 0.45]", "base_xyz = [-0.6, -1.90, 0.45]"),),
     ("stations[0].seam", "out of reach")),
])
def test_a_bad_in_line_key_is_one_line_naming_it(edits, words, tmp_path, capsys):
    check_edited_scenario(BASE, edits, words, tmp_path, capsys)


def test_check_plans_every_station_and_prints_the_estimate(capsys):
    assert main(["check", BASE]) == 0
    out = capsys.readouterr().out
    assert "layout in_line, 2 stations, 2 robots" in out
    assert "station st1 (r1): seam lid_round 413 mm at 100 mm/s, 0 seam points out of reach" in out
    assert "analytic cycle estimate" in out


def test_sequence_prints_the_transfer_line_and_station_tables_and_programs(capsys):
    assert main(["sequence", BASE]) == 0
    out = capsys.readouterr().out
    for title in ("intermittent transfer: initial state at_rest", "line: initial state loading",
                  "station st1: initial state waiting_part", "station st2: initial state",
                  "station robot program: initial state home",
                  "robot r1 at station st1", "robot r2 at station st2",
                  "Tc = max(station times) + index time"):
        assert title in out
    # st1's seam: 0.4128 m at 0.1 m/s, 2 m/s^2 -> 4.128 + 0.05 s, to the path tick (4 ms)
    assert "seam          on        4.180" in out


def _run(seed: int) -> tuple[dict, list]:
    scenario = scenario_with(load(BASE), 0, DURATION_S, seed)
    cell = build_cell(scenario)
    report = run_cell(cell, 0, DURATION_S)
    return ({k: v for k, v in report.items() if k not in WALL_CLOCK_KEYS},
            list(cell.image.changes))


def test_the_same_scenario_and_seed_give_the_same_run():
    (ra, ca), (rb, cb) = _run(3), _run(3)
    assert ra.keys() == rb.keys()
    for key in ra:
        assert ra[key] == rb[key], key
    assert len(ca) > 100 and ca == cb
