"""`workcell sweep` (cell.sweep): the grid, the --set overrides, bad input, and that a point's
results are those of the scenario file with the value written into it, whatever the workers."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from cell import sweep
from cell.cli import main
from cell.errors import ScenarioError
from cell.runner import run_scenario
from cell.scenario import SCENARIOS_DIR, load

PARTS = 2      # each run stops at its second finished part: one cycle time


def test_set_values_are_toml_or_bare_words() -> None:
    assert sweep.parse_set("machine.machining_time_s=4,6.5,8") == (
        "machine.machining_time_s", [4, 6.5, 8])
    assert sweep.parse_set("gripper.kind=parallel,double") == ("gripper.kind", ["parallel", "double"])
    assert sweep.parse_set('gripper.kind="double"') == ("gripper.kind", ["double"])
    assert sweep.parse_set("run.skip_quiescent=true,false") == ("run.skip_quiescent", [True, False])
    assert sweep.parse_set("conveyor.pick_xyz=[0.6, 0, 0],[0.62, 0, 0]") == (
        "conveyor.pick_xyz", [[0.6, 0, 0], [0.62, 0, 0]])


@pytest.mark.parametrize("arg", ["machine.machining_time_s", "=4", "machine.machining_time_s=",
                                 "machine.machining_time_s=4,,8"])
def test_malformed_set_is_one_error(arg: str) -> None:
    with pytest.raises(ScenarioError, match=r"--set"):
        sweep.parse_set(arg)


def test_seeds() -> None:
    assert sweep.parse_seeds("1-3,7") == [1, 2, 3, 7]
    assert sweep.parse_seeds("5") == [5]
    for bad in ("x", "3-1", "1,1", "-1", "1-"):
        with pytest.raises(ScenarioError, match=r"--seeds"):
            sweep.parse_seeds(bad)


def test_grid_order_first_key_slowest_seeds_fastest() -> None:
    pts = sweep.grid([("a.x", [1, 2]), ("b.y", ["p", "q"])], [7, 8])
    assert [(dict(p.values)["a.x"], dict(p.values)["b.y"], p.seed) for p in pts] == [
        (1, "p", 7), (1, "p", 8), (1, "q", 7), (1, "q", 8),
        (2, "p", 7), (2, "p", 8), (2, "q", 7), (2, "q", 8)]
    assert [p.index for p in pts] == list(range(8))
    with pytest.raises(ScenarioError, match=r"--set a.x: expected each key once"):
        sweep.grid([("a.x", [1]), ("a.x", [2])], [1])


def test_overrides_replace_the_files_values() -> None:
    sc = load("robot_centred", {"machine.machining_time_s": 4.5, "arrivals.period_s": 9})
    assert sc.machine.machining_time_s == 4.5 and sc.arrivals.period_s == 9.0
    base = load("robot_centred")
    assert sc.conveyor == base.conveyor and sc.robot == base.robot
    two = load("robot_centred_2mc", {"machines.1.machining_time_s": 9.0})
    assert [m.machining_time_s for m in two.all_machines] == [6.0, 9.0]


@pytest.mark.parametrize("overrides, says", [
    ({"machine.machining_tim": 4}, "machine.machining_tim: unknown key (did you mean 'machining_time_s'?)"),
    ({"machine.machining_time_s": -1}, "machine.machining_time_s: expected a number in"),
    ({"machine.machining_time_s": "fast"}, "machine.machining_time_s: expected a number"),
    ({"machine.name.x": 1}, "machine.name: expected a table"),
    ({"nosuch.key": 1}, "nosuch: unknown key"),
])
def test_bad_override_names_file_and_key(overrides: dict, says: str) -> None:
    with pytest.raises(ScenarioError) as err:
        load("robot_centred", overrides)
    assert str(err.value).startswith(f"{SCENARIOS_DIR / 'robot_centred.toml'} with --set: ")
    assert says in str(err.value)


def test_machines_index_out_of_range() -> None:
    with pytest.raises(ScenarioError, match=r"machines.5: expected an index below 2"):
        load("robot_centred_2mc", {"machines.5.machining_time_s": 1.0})


@pytest.mark.parametrize("argv, says", [
    (["--set", "machine.machining_tim=4"], "machine.machining_tim: unknown key"),
    (["--set", "machine.machining_time_s"], "--set machine.machining_time_s: expected KEY=VALUE"),
    (["--seeds", "one"], "--seeds one: expected seeds"),
    (["--workers", "0"], "--workers: expected 1 or more"),
    (["--duration", "-5"], "--duration: expected a value in"),
    (["nosuch_scenario"], "nosuch_scenario: no such scenario file"),
])
def test_cli_bad_input_is_one_line_exit_2(argv: list[str], says: str, capsys) -> None:
    extra = [] if "--duration" in argv else ["--duration", "1"]
    assert main(["sweep", *argv, *extra, "--quiet"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and says in err and "Traceback" not in err


@pytest.fixture(scope="module")
def machining_sweep() -> dict:
    """Two machining times, one seed, two workers."""
    return sweep.sweep("robot_centred", [("machine.machining_time_s", [4.0, 8.0])], [1],
                       parts=PARTS, workers=2)


def test_each_point_is_the_file_with_the_value_written_in(machining_sweep: dict,
                                                          tmp_path: Path) -> None:
    text = (SCENARIOS_DIR / "robot_centred.toml").read_text()
    assert "machining_time_s = 6.0" in text
    f = tmp_path / "mt8.toml"
    f.write_text(text.replace("machining_time_s = 6.0", "machining_time_s = 8.0"))
    report = run_scenario(str(f), parts=PARTS)
    row = machining_sweep["points"][1]
    assert row["set"] == {"machine.machining_time_s": 8.0} and row["seed"] == 1
    for key in ("parts_released", "parts_completed", "parts_waiting", "parts_missed",
                "cycle_time_s", "analytic_cycle_time_s", "first_part_s", "sim_time_s"):
        assert row[key] == report[key], key
    assert row["utilization"] == report["utilization"]


def test_machining_time_adds_to_the_cycle(machining_sweep: dict) -> None:
    # With one single gripper the robot waits at the machine while it machines: 4 s more
    # machining is 4 s more cycle, to a few PLC scans.
    short, long_ = machining_sweep["points"]
    assert short["parts_completed"] == long_["parts_completed"] == PARTS
    dt = long_["cycle_time_s"]["mean"] - short["cycle_time_s"]["mean"]
    assert 4.0 - 0.05 < dt < 4.0 + 0.15
    assert short["throughput_per_hour"] > long_["throughput_per_hour"]
    for row in (short, long_):   # every released part accounted for
        assert row["parts_released"] == (row["parts_completed"] + row["parts_in_process"]
                                         + row["parts_waiting"] + row["parts_scrapped"]
                                         + row["parts_missed"])


def test_same_results_with_one_worker_or_two(machining_sweep: dict) -> None:
    one = sweep.sweep("robot_centred", [("machine.machining_time_s", [4.0, 8.0])], [1],
                      parts=PARTS, workers=1)
    timing = ("wall_time_s", "realtime_factor")
    strip = [{k: v for k, v in r.items() if k not in timing} for r in one["points"]]
    assert strip == [{k: v for k, v in r.items() if k not in timing}
                     for r in machining_sweep["points"]]


def test_cli_writes_table_json_and_picture(tmp_path: Path, capsys) -> None:
    out, png = tmp_path / "sweep.json", tmp_path / "sweep.png"
    assert main(["sweep", "--set", "conveyor.speed_mps=0.2,0.3", "--seeds", "1-2",
                 "--duration", "5", "--workers", "2", "--json", str(out), "--png", str(png),
                 "--quiet"]) == 0
    table = capsys.readouterr().out
    assert "sweep of robot_centred: 4 runs" in table and "conveyor.speed_mps" in table
    res = json.loads(out.read_text())
    assert res["keys"] == ["conveyor.speed_mps"] and res["seeds"] == [1, 2]
    assert [(r["set"]["conveyor.speed_mps"], r["seed"]) for r in res["points"]] == [
        (0.2, 1), (0.2, 2), (0.3, 1), (0.3, 2)]
    assert all(r["sim_time_s"] == pytest.approx(5.0) for r in res["points"])
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_list_values_sweep_to_a_picture(tmp_path: Path) -> None:
    """Values that are lists (a position) sweep like numbers: two pick positions along the belt,
    each run, summed up and drawn."""
    res = sweep.sweep("robot_centred", [("conveyor.pick_xyz", [[0.62, 0.0, 0.0], [0.64, 0.0, 0.0]])],
                      [1], duration_s=2.0, workers=1)
    assert [r["set"]["conveyor.pick_xyz"] for r in res["points"]] == [[0.62, 0.0, 0.0],
                                                                      [0.64, 0.0, 0.0]]
    assert len(sweep.summary_rows(res)) == 2
    png = tmp_path / "xyz.png"
    sweep.picture(res, png)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_a_point_out_of_reach_names_itself(capsys) -> None:
    """A value the loader accepts but the robot cannot reach fails at that point's build, the
    other point runs: one line naming the point, its value, the file and the key; exit 2."""
    assert main(["sweep", "--set", "conveyor.pick_xyz=[0.62, 0, 0],[1.9, 0, 0]", "--duration",
                 "1", "--workers", "2", "--quiet"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert "sweep point 1 (conveyor.pick_xyz=[1.9, 0, 0], seed 1)" in err
    assert "conveyor.pick_xyz" in err and "out of reach" in err


def test_an_in_line_point_counts_its_missed_parts_beside_the_others() -> None:
    # the in-line report's parts_missed (parts that passed a station unserved) in the row too
    path = str(SCENARIOS_DIR / "in_line_intermittent.toml")
    row = sweep.run_point(path, sweep.Point(0, (), 1), 2, 120.0)
    report = run_scenario(path, parts=2, duration_s=120.0)
    for key in ("parts_released", "parts_completed", "parts_in_process", "parts_missed"):
        assert row[key] == report[key], key
    assert row["parts_released"] == (row["parts_completed"] + row["parts_in_process"]
                                     + row["parts_waiting"] + row["parts_scrapped"]
                                     + row["parts_missed"])
