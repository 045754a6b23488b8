"""`workcell compare` (cell.compare): each entry is the report `workcell run` gives for that
scenario, its columns are the report's figures, the floor is the layout's rectangle, and bad
input is one line."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest

from cell.build.assemble import PEDESTAL_HALF_XY_M, footprint_corners
from cell.build.cellmap import compile_cell
from cell.cli import main
from cell.devices.fence import POST_SIDE_M
from cell.floor_area import floor_rectangle
from cell.runner import build_cell, run_scenario
from cell.scenario import load
from cli_helpers import one_line_error

PARTS = 2          # each run stops at its second finished part: one steady cycle time
ORDER = ["robot_centred_2mc", "robot_centred"]   # not alphabetical: the order given is kept
WALL = ("wall_time_s", "realtime_factor", "timing_s")   # wall-clock figures differ run to run


@pytest.fixture(scope="module")
def written(tmp_path_factory: pytest.TempPathFactory) -> dict:
    """One `workcell compare` of two layouts, two workers, with its JSON, CSV and PNG."""
    out = tmp_path_factory.mktemp("compare")
    paths = {k: out / f"compare.{k}" for k in ("json", "csv", "png")}
    rc = main(["compare", *ORDER, "--parts", str(PARTS), "--workers", "2",
               "--json", str(paths["json"]), "--csv", str(paths["csv"]),
               "--png", str(paths["png"]), "--quiet"])
    assert rc == 0
    return {"entries": json.loads(paths["json"].read_text()), **paths}


@pytest.fixture(scope="module")
def single_runs() -> dict[str, dict]:
    """The same scenarios run one by one, as `workcell run --parts 2 --json` does."""
    return {name: json.loads(json.dumps(run_scenario(name, parts=PARTS))) for name in ORDER}


def test_entries_in_the_order_given_hold_the_run_reports(written: dict,
                                                         single_runs: dict) -> None:
    entries = written["entries"]
    assert [e["scenario"] for e in entries] == ORDER
    for e in entries:
        report = single_runs[e["scenario"]]
        assert set(e) == set(report) | {"compare"}
        for key, value in report.items():
            if key not in WALL:
                assert e[key] == value, (e["scenario"], key)


def test_each_column_is_the_single_runs_figure(written: dict, single_runs: dict) -> None:
    for e in written["entries"]:
        r, c = single_runs[e["scenario"]], e["compare"]
        sc = load(e["scenario"])
        assert c["robots"] == [sc.robot.name]
        assert c["machines"] == [m.name for m in sc.all_machines]
        assert c["layout"] == sc.layout and c["source"] == sc.source
        assert c["throughput_per_hour"] == r["throughput_per_hour"]
        assert c["cycle_time_s"] == r["cycle_time_s"]["mean"]
        assert c["analytic_cycle_time_s"] == r["analytic_cycle_time_s"]
        assert c["first_part_s"] == r["first_part_s"]
        assert c["parts_completed"] == r["parts_completed"] == PARTS
        assert c["busy"] == {d: r["utilization"][d]["busy"] for d in c["robots"] + c["machines"]}
        assert c["interlock_waits_total_s"] == pytest.approx(sum(r["interlock_waits_s"].values()))
        assert c["longest_wait_s"] == max(r["interlock_waits_s"].values())
        assert r["interlock_waits_s"][c["longest_wait"]] == c["longest_wait_s"]
        assert c["safety_lost_s"] == r["safety"]["time_lost_total_s"]
        assert c["fault_lost_s"] == r["faults"]["time_lost_s"]
        assert c["parts_scrapped"] == r["parts_scrapped"]
        assert c["parts_dropped"] == r["faults"]["parts_dropped"]
        assert c["grasp_retries"] == r["faults"]["grasp_retries"]
        x0, y0, x1, y1 = c["floor_rect_m"]
        assert c["floor_area_m2"] == pytest.approx((x1 - x0) * (y1 - y0))
        assert c["parts_per_robot_hour"] == pytest.approx(r["throughput_per_hour"] / 1)
        assert c["parts_per_m2_hour"] == pytest.approx(r["throughput_per_hour"]
                                                       / c["floor_area_m2"])
        cell = build_cell(load(e["scenario"]))   # the floor of the run's start, robot at home
        assert c["floor_rect_m"] == pytest.approx(list(floor_rectangle(cell.cmap.model,
                                                                       cell.plant.d.qpos)))


def test_two_machines_make_more_parts_on_more_floor(written: dict) -> None:
    two, one = (e["compare"] for e in written["entries"])
    assert two["throughput_per_hour"] > one["throughput_per_hour"]
    assert two["floor_area_m2"] > one["floor_area_m2"]


def test_csv_and_picture(written: dict) -> None:
    with open(written["csv"], newline="") as f:
        rows = list(csv.DictReader(f))
    assert [r["scenario"] for r in rows] == ORDER
    for row, e in zip(rows, written["entries"]):
        assert float(row["throughput_per_hour"]) == e["compare"]["throughput_per_hour"]
        assert float(row["floor_area_m2"]) == e["compare"]["floor_area_m2"]
        assert float(row["busy.r1"]) == e["compare"]["busy"]["r1"]
    assert rows[0]["busy.mc2"] != "" and rows[1]["busy.mc2"] == ""
    assert written["png"].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_table_names_every_layout_and_device(capsys) -> None:
    assert main(["compare", "robot_centred", "robot_centred_vacuum", "--duration", "1",
                 "--workers", "1", "--quiet"]) == 0
    out = capsys.readouterr().out
    assert "2 layouts compared" in out
    for text in ("robot_centred_vacuum", "floor area, m2", "parts per robot-hour", "r1 ", "mc1 "):
        assert text in out


# ---------------------------------------------------------------------------- the floor
def test_floor_holds_every_device_footprint_and_no_more() -> None:
    """At the reference pose the rectangle is the hull of the conveyor's, the pallet's and the
    machine's footprints (each from its model compiled alone) and the pedestal's square."""
    sc = load("robot_centred")
    rect = floor_rectangle(compile_cell(sc).model)
    h = PEDESTAL_HALF_XY_M
    corners = [footprint_corners("conveyor", sc.conveyor.pick_xyz, sc.conveyor.yaw_deg),
               footprint_corners("pallet", sc.pallet.xyz, sc.pallet.yaw_deg),
               footprint_corners("machining_centre", sc.machine.xyz, sc.machine.yaw_deg),
               [[-h, -h], [h, h]]]
    lo = [min(min(p[i] for p in c) for c in corners) for i in (0, 1)]
    hi = [max(max(p[i] for p in c) for c in corners) for i in (0, 1)]
    assert list(rect) == pytest.approx([lo[0], lo[1], hi[0], hi[1]], abs=1e-9)
    assert rect.x_lo_m > -2.0   # the parts store (x -2.5 and beyond) is not in the layout


def test_moving_the_conveyor_out_widens_the_floor_by_as_much() -> None:
    """The conveyor is the layout's +x end: 20 mm further out adds 20 mm x the depth."""
    base = floor_rectangle(compile_cell(load("robot_centred")).model)
    moved = floor_rectangle(compile_cell(load("robot_centred",
                                              {"conveyor.pick_xyz": [0.64, 0.0, 0.0]})).model)
    assert moved.x_hi_m - base.x_hi_m == pytest.approx(0.02, abs=1e-9)
    assert (moved.x_lo_m, moved.y_lo_m, moved.y_hi_m) == pytest.approx(
        (base.x_lo_m, base.y_lo_m, base.y_hi_m), abs=1e-9)
    assert moved.area_m2 - base.area_m2 == pytest.approx(0.02 * base.y_m, abs=1e-9)


def test_a_fenced_cell_takes_the_fence_square() -> None:
    sc = load("safety_intrusion")
    rect = floor_rectangle(compile_cell(sc).model)
    half = sc.safety.fence_side_m / 2 + POST_SIDE_M / 2
    cx, cy = sc.safety.fence_centre_xy
    assert rect.x_lo_m <= cx - half + 1e-9 and rect.x_hi_m >= cx + half - 1e-9
    assert rect.y_lo_m <= cy - half + 1e-9 and rect.y_hi_m >= cy + half - 1e-9
    assert rect.area_m2 >= (2 * half) ** 2


# ---------------------------------------------------------------------------- bad input
@pytest.mark.parametrize("argv, says", [
    (["nosuch_scenario"], "nosuch_scenario: no such scenario file"),
    (["robot_centred", "--set", "machine.machining_tim=4"], "machine.machining_tim: unknown key"),
    (["robot_centred", "--set", "machine.machining_time_s"], "expected KEY=VALUE"),
    (["robot_centred", "--set", "machine.machining_time_s=4,6"], "expected one value"),
    (["robot_centred_2mc", "robot_centred", "--set", "machines.1.machining_time_s=5"],
     "robot_centred.toml with --set: machines: expected a list"),
    (["robot_centred", "--set", "conveyor.pick_xyz=[1.9, 0, 0]"],   # fails at the build
     "compare robot_centred: "),
    (["robot_centred", "--parts", "-1"], "--parts: expected a value in"),
    (["robot_centred", "--workers", "0"], "--workers: expected 1 or more"),
    (["robot_centred", "--backend", "cloud"], "--backend cloud: expected one of local, ray"),
    (["robot_centred", "--address", "10.0.0.5:6379"], "expected --backend ray"),
])
def test_bad_input_is_one_line_exit_2(argv: list[str], says: str, capsys) -> None:
    line = one_line_error(capsys, main(["compare", *argv, "--duration", "1", "--quiet"]))
    assert says in line
