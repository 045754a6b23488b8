"""The non-synchronous line's scenario keys and its controllers' tables.

Bad keys are one line naming the file and the key, exit 2 (tests/cli_helpers); the carrier keys
belong to kind = "non_synchronous" only. `workcell sequence` prints the load station's, the
station stops', the elevators' and the stations' tables. A station's stop, driven on the signal
image alone (no MuJoCo), holds a finished carrier while the next buffer's full sensor is blocked
although the zone's carrier count leaves room, and lets it go once the beam clears.
"""

from __future__ import annotations

import pytest
from cli_helpers import check_edited_scenario

from cell.cli import main
from cell.io_decl_carriers import carrier_loop_signals
from cell.scenario.loader import SCENARIOS_DIR
from cell.signals import SignalImage
from controllers.carrier_station import StationStopConfig, StationStopController

NAME = "in_line_nonsync"
PROGRAMS = 'programs = { A = "lid_round", B = "edge_bead" }'


@pytest.mark.parametrize("edits, words", [
    ((("carriers = 8", "carrier = 8"),), ("transfer.carrier", "unknown key")),
    (((PROGRAMS, 'programs = { A = "lid_round", C = "edge_bead" }'),),
     ("stations[0].programs.C", "part type")),
    (((PROGRAMS, 'programs = { A = "lid_round", B = "no_such_seam" }'),),
     ("stations[0].programs.B", "seams")),
    ((("buffer_capacity = 3", "buffer_capacity = 6"),), ("stations", "buffer of 6")),
    ((("carriers = 8", "carriers = 40"),), ("stations", "40 carriers do not fit")),
    ((("size_m = [0.20, 0.16, 0.05]\nshare", "size_m = [0.30, 0.16, 0.05]\nshare"),),
     ("part_types[0].size_m", "fits its carrier")),
    ((("pitch_m = 0.24", "pitch_m = 0.10"),), ("transfer.pitch_m", "non_synchronous")),
    ((("x_m = 2.6", "x_m = 1.2"),), ("stations[1].x_m", "line order")),
])
def test_bad_keys_are_one_line_naming_the_key(edits, words, tmp_path, capsys) -> None:  # type: ignore[no-untyped-def]
    check_edited_scenario(NAME, edits, words, tmp_path, capsys)


@pytest.mark.parametrize("edits, words", [
    ((('kind = "intermittent"', 'kind = "intermittent"\ncarriers = 6'),),
     ("transfer.carriers", "non_synchronous")),
])
def test_carrier_keys_belong_to_the_non_synchronous_kind(edits, words, tmp_path, capsys) -> None:  # type: ignore[no-untyped-def]
    check_edited_scenario("in_line_intermittent", edits, words, tmp_path, capsys)


@pytest.mark.parametrize("name, edits, words", [
    # the intermittent line runs a mix too: programs name its part types, its nests the [part] box
    ("in_line_intermittent",
     (('seam = "lid_round"', 'seam = "lid_round"\nprograms = { A = "lid_round" }'),),
     ("stations[0].programs", "[[part_types]]")),
    ("in_line_intermittent_mix", (('programs = { A = "lid_round", B = "edge_bead" }',
                                   'programs = { A = "lid_round", C = "edge_bead" }'),),
     ("stations[0].programs.C", "part type")),
    ("in_line_intermittent_mix", (('programs = { A = "edge_bead", B = "lid_round" }',
                                   'programs = { A = "edge_bead", B = "no_such_seam" }'),),
     ("stations[1].programs.B", "seams")),
    ("in_line_intermittent_mix", (("size_m = [0.20, 0.16, 0.05]\nshare",
                                   "size_m = [0.20, 0.16, 0.08]\nshare"),),
     ("part_types[0].size_m", "[part] box")),
    ("in_line_continuous", (('seam = "lid_round"', 'seam = "lid_round"\nprograms = { A = "x" }'),),
     ("stations[0].programs", "non_synchronous")),
])
def test_the_mix_keys_of_the_intermittent_line(name, edits, words, tmp_path, capsys) -> None:  # type: ignore[no-untyped-def]
    check_edited_scenario(name, edits, words, tmp_path, capsys)


def test_sequence_prints_the_carrier_tables(capsys) -> None:  # type: ignore[no-untyped-def]
    assert main(["sequence", str(SCENARIOS_DIR / f"{NAME}.toml")]) == 0
    out = capsys.readouterr().out
    for table in ("carrier_load tf1.load", "carrier_station tf1.st1", "carrier_station tf1.st2",
                  "carrier_unit tf1.unit_end", "carrier_unit tf1.unit_start", "station st1",
                  "station st2"):
        assert f"{table}: initial state" in out
    assert "part type A: seam lid_round" in out and "part type B: seam edge_bead" in out
    assert "downstream_room" in out and "lift_up" in out and "open_gate" in out


def test_check_plans_every_part_types_program(capsys) -> None:  # type: ignore[no-untyped-def]
    assert main(["check", str(SCENARIOS_DIR / f"{NAME}.toml")]) == 0
    out = capsys.readouterr().out
    # lid_round: 2 x 0.130 + 0.090 m of lines and two quarter circles of r = 0.020 m: 413 mm
    assert "station st1 (r1), part type A: seam lid_round 413 mm" in out
    assert "station st2 (r2), part type A: seam edge_bead 160 mm" in out
    assert "station st2 (r2), part type B: seam lid_round 413 mm" in out


def _stop_image() -> tuple[SignalImage, StationStopController]:
    image = SignalImage()
    for s in carrier_loop_signals("tf1", ("st1", "st2")):
        image.declare(s.name, s.kind, s.initial, s.doc)
    stop = StationStopController(StationStopConfig("tf1", "st1", "st2", 4, True,
                                                   {"A": "seam_a"}, full_debounce_s=0.3))
    stop.declare(image)
    return image, stop


def _scan(image: SignalImage, stop: StationStopController, t: float) -> None:
    image.set_time(t)
    stop.scan(t, image)


def test_the_buffer_full_sensor_holds_the_release() -> None:
    image, stop = _stop_image()
    image["tf1.st1.tag"] = "A"
    image["tf1.st1.arrival"] = True
    image["tf1.st2.buffer_full"] = True               # a lug standing over st2's last place
    _scan(image, stop, 0.0)
    assert stop.state == "lifting" and image["tf1.st1.lift"] is True
    image["tf1.st1.lift_up"], image["tf1.st1.lift_down"] = True, False
    _scan(image, stop, 0.1)
    assert stop.state == "working" and image["tf1.st1.program"] == "seam_a"
    image["tf1.st1.work_done"] = True
    for k in range(2, 60):
        _scan(image, stop, 0.1 * k)
    # no carrier in st2's zone by the count (room for 4), but its buffer-full sensor is blocked
    assert image["tf1.st1.released"] - image["tf1.st2.released"] == 0
    assert stop.state == "done" and stop.sm.waiting_for == "downstream_room"
    assert image["tf1.st1.lift"] is True and image["tf1.st1.gate_open"] is False
    image["tf1.st2.buffer_full"] = False
    _scan(image, stop, 6.0)
    assert stop.state == "lowering" and image["tf1.st1.lift"] is False
    image["tf1.st1.lift_up"], image["tf1.st1.lift_down"] = False, True
    _scan(image, stop, 6.1)
    assert stop.state == "releasing" and image["tf1.st1.gate_open"] is True
    assert image["tf1.st1.released"] == 1


def test_a_passing_lug_is_not_a_full_buffer() -> None:
    image, stop = _stop_image()
    image["tf1.st1.arrival"] = True                   # an empty carrier: no program, let through
    image["tf1.st2.buffer_full"] = True               # a lug passing st2's beam
    _scan(image, stop, 0.0)
    assert stop.state == "done" and stop.passed == 1
    _scan(image, stop, 0.1)                           # blocked 0.1 s < 0.3 s: not full
    assert stop.state == "releasing" and image["tf1.st1.gate_open"] is True


WALL_CLOCK_KEYS = {"wall_time_s", "realtime_factor", "timing_s"}
DURATION_S = 12.0


def _run(seed: int) -> tuple[dict, list]:
    from cell.runner import build_cell, run_cell, scenario_with
    from cell.scenario import load
    scenario = scenario_with(load(str(SCENARIOS_DIR / f"{NAME}.toml")), 0, DURATION_S, seed)
    cell = build_cell(scenario)
    report = run_cell(cell, 0, DURATION_S)
    return ({k: v for k, v in report.items() if k not in WALL_CLOCK_KEYS},
            list(cell.image.changes))


def test_same_scenario_and_seed_give_the_same_run_another_seed_another_mix() -> None:
    (ra, ca), (rb, cb), (rc, _) = _run(3), _run(3), _run(4)
    for key in ra:
        assert ra[key] == rb[key], key
    assert ca == cb and len(ca) > 100
    assert ra["parts_released"] >= 3
    # the seed draws the part types written into the tags
    tags = lambda r: [e["detail"] for e in r["events"] if e["kind"] == "part_loaded"]  # noqa: E731
    assert tags(ra) != tags(rc)
