"""A sweep given as a file (cell.sweep_file, `workcell sweep --file`) and the sweep's CSV: the
file's grid is the --set grid, its points run in the order written, bad keys are one line
naming the file and the key."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest

from cell import sweep
from cell.cli import main
from cell.errors import ScenarioError
from cell.paths import SCENARIOS_DIR
from cell.sweep_file import read_sweep_file
from cli_helpers import one_line_error

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "sweep_machining.toml"
TIMING = ("wall_time_s", "realtime_factor")


def _file(tmp_path: Path, text: str) -> Path:
    f = tmp_path / "sweep.toml"
    f.write_text(text)
    return f


def test_the_example_file() -> None:
    sf = read_sweep_file(EXAMPLE)
    assert sf.scenario == "robot_centred" and sf.seeds == [1, 2] and sf.parts == 6
    assert sf.grid == [("machine.machining_time_s", [4.0, 6.0, 8.0]),
                       ("gripper.kind", ["parallel", "double"])]
    assert len(sweep.grid(sf.grid, sf.seeds, sf.points)) == 12


def test_points_cross_the_grid_in_the_order_written(tmp_path: Path) -> None:
    f = _file(tmp_path, 'seeds = "3-4"\n[[points]]\ngripper.kind = "double"\n'
                        '[[points]]\n"conveyor.speed_mps" = 0.3\nmachine.machining_time_s = 4.0\n')
    sf = read_sweep_file(f)
    assert sf.points == [{"gripper.kind": "double"},
                         {"conveyor.speed_mps": 0.3, "machine.machining_time_s": 4.0}]
    pts = sweep.grid([("arrivals.period_s", [8.0, 9.0])], sf.seeds, sf.points)
    assert [(dict(p.values), p.seed) for p in pts[:3]] == [
        ({"gripper.kind": "double", "arrivals.period_s": 8.0}, 3),
        ({"gripper.kind": "double", "arrivals.period_s": 8.0}, 4),
        ({"gripper.kind": "double", "arrivals.period_s": 9.0}, 3)]
    assert len(pts) == 8 and sweep.point_keys(pts) == [
        "gripper.kind", "arrivals.period_s", "conveyor.speed_mps", "machine.machining_time_s"]
    with pytest.raises(ScenarioError, match=r"--set gripper.kind: the sweep file sets"):
        sweep.grid([("gripper.kind", ["vacuum"])], [1], sf.points)


def test_a_scenario_path_is_read_beside_the_file(tmp_path: Path) -> None:
    (tmp_path / "mine.toml").write_text((SCENARIOS_DIR / "robot_centred.toml").read_text())
    sf = read_sweep_file(_file(tmp_path, 'scenario = "mine.toml"\n'))
    assert sf.scenario == str(tmp_path / "mine.toml")
    assert read_sweep_file(_file(tmp_path, 'scenario = "mine.toml"\n'),
                           "robot_centred_2mc").scenario == "robot_centred_2mc"


@pytest.mark.parametrize("text, says", [
    ("senarios = 1\n", "senarios: unknown key (expected one of scenario, seeds, parts"),
    ('scenario = "nosuch"\n', "scenario: nosuch: no such scenario file"),
    ("scenario = 3\n", "scenario: expected a scenario name or path"),
    ("seeds = [1.5]\n", "seeds: expected a list of integers"),
    ("seeds = [2, 2]\n", "seeds: --seeds 2,2: expected each seed once"),
    ("parts = 0.5\n", "parts: expected an integer"),
    ("duration_s = -3\n", "duration_s: expected a value in"),
    ("grid = 4\n", "grid: expected a table [grid]"),
    ("[grid]\nmachine.machining_time_s = 4\n", "grid.machine.machining_time_s: expected a "
                                               "non-empty list"),
    ("[grid]\nmachine.machining_tim = [4]\n",
     "grid.machine.machining_tim: " + str(SCENARIOS_DIR / "robot_centred.toml")
     + " with --set: machine.machining_tim: unknown key"),
    ("[grid]\nmachine.machining_time_s = [4, -1]\n",
     "grid.machine.machining_time_s: " + str(SCENARIOS_DIR / "robot_centred.toml")
     + " with --set: machine.machining_time_s: expected a number in"),
    ("points = [1, 2]\n", "points: expected one or more [[points]] tables"),
    ("[[points]]\n[[points]]\ngripper.kind = 'double'\n", "points[0]: expected at least one"),
    ("[[points]]\ngripper.kind = 'suction'\n", "points[0].gripper.kind: "),
    ("[grid]\ngripper.kind = ['double']\n[[points]]\ngripper.kind = 'vacuum'\n",
     "points[0].gripper.kind: the key is in [grid] too"),
    ("seeds = [1\n", "malformed TOML"),
])
def test_bad_file_is_one_line_naming_file_and_key(tmp_path: Path, text: str, says: str,
                                                  capsys) -> None:
    f = _file(tmp_path, text)
    line = one_line_error(capsys, main(["sweep", "--file", str(f), "--duration", "1",
                                        "--quiet"]))
    assert line.startswith(f"workcell: {f}: ") and says in line


def test_a_missing_file_is_one_line(tmp_path: Path, capsys) -> None:
    line = one_line_error(capsys, main(["sweep", "--file", str(tmp_path / "no.toml"), "--quiet"]))
    assert "no.toml: no such sweep file" in line


def test_a_file_grid_is_the_set_grid_and_the_csv_is_the_json(tmp_path: Path) -> None:
    """The same grid from a file and from --set: the same points and figures; the CSV's rows
    hold the JSON's points."""
    f = _file(tmp_path, 'seeds = [1, 2]\nduration_s = 0.5\n'
                        '[grid]\nconveyor.speed_mps = [0.2, 0.3]\n')
    by_file, by_set, table = (tmp_path / n for n in ("file.json", "set.json", "file.csv"))
    assert main(["sweep", "--file", str(f), "--workers", "2", "--json", str(by_file),
                 "--csv", str(table), "--quiet"]) == 0
    assert main(["sweep", "--set", "conveyor.speed_mps=0.2,0.3", "--seeds", "1,2",
                 "--duration", "0.5", "--workers", "2", "--json", str(by_set), "--quiet"]) == 0
    a, b = json.loads(by_file.read_text()), json.loads(by_set.read_text())
    assert a["file"] == str(f) and b["file"] is None
    assert a["keys"] == b["keys"] == ["conveyor.speed_mps"] and a["seeds"] == b["seeds"]
    strip = [[{k: v for k, v in p.items() if k not in TIMING} for p in r["points"]] for r in (a, b)]
    assert strip[0] == strip[1]
    with open(table, newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert [(float(r["conveyor.speed_mps"]), int(r["seed"])) for r in rows] == [
        (0.2, 1), (0.2, 2), (0.3, 1), (0.3, 2)]
    for row, p in zip(rows, a["points"]):
        assert int(row["parts_released"]) == p["parts_released"]
        assert float(row["sim_time_s"]) == p["sim_time_s"]
        assert float(row["utilization.r1.busy"]) == p["utilization"]["r1"]["busy"]
        assert float(row["interlock_waits_s.raw_part_present"]) == p["interlock_waits_s"][
            "raw_part_present"]
        assert p["cycle_time_s"]["mean"] is None and row["cycle_time_s.mean"] == ""   # 0.5 s:
        # no part finished yet, an empty cell
