"""`workcell compare` across layouts with an in-line line: the line's robots, its missed and
rejected parts are columns taken from its own report, and the table names them."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from cell.cli import main
from cell.paths import scenario_path
from cell.runner import run_scenario

DURATION_S = 60.0   # the line's first parts reach both stations (index 2.6 s, stations 6.1 s); the
                    # continuous line's first leaves at 40 s
TIGHT_MM = 0.1      # below the nests' 0.5 mm registration clearance: the seam gauge rejects


@pytest.fixture(scope="module")
def tight_line(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The intermittent line with every station's tolerance tighter than its registration."""
    text = scenario_path("in_line_intermittent.toml").read_text()
    assert "tolerance_mm = 1.5" in text
    path = tmp_path_factory.mktemp("line") / "tight_line.toml"
    path.write_text(text.replace("tolerance_mm = 1.5", f"tolerance_mm = {TIGHT_MM}"))
    return path


@pytest.fixture(scope="module")
def compared(tight_line: Path, tmp_path_factory: pytest.TempPathFactory) -> list[dict]:
    out = tmp_path_factory.mktemp("compare") / "compare.json"
    rc = main(["compare", "robot_centred", str(tight_line), "in_line_continuous",
               "--duration", str(DURATION_S),
               "--parts", "0", "--workers", "2", "--json", str(out), "--quiet"])
    assert rc == 0
    return json.loads(out.read_text())


def test_line_columns_are_its_reports_figures(compared: list[dict], tight_line: Path) -> None:
    cell, line, _ = compared
    single = json.loads(json.dumps(run_scenario(str(tight_line), parts=0,
                                                duration_s=DURATION_S)))
    c = line["compare"]
    assert c["layout"] == "in_line"
    assert c["robots"] == ["r1", "r2"]
    assert c["machines"] == []
    assert c["parts_missed"] == single["parts_missed"]
    rejected = [p for p in single["scrapped"] if p["reason"] == "seam_deviation"]
    assert c["parts_rejected"] == sum(st["parts_rejected"] for st in single["stations"].values())
    assert c["parts_rejected"] > 0          # the tolerance is below what the nests register
    assert c["parts_rejected"] == len(rejected) <= single["parts_scrapped"]
    assert cell["compare"]["parts_missed"] == 0 and cell["compare"]["parts_rejected"] == 0


def test_table_row_names_missed_and_rejected(tight_line: Path, capsys) -> None:
    rc = main(["compare", "robot_centred", str(tight_line), "--duration", "10", "--parts", "0",
               "--workers", "1"])
    assert rc == 0
    out = capsys.readouterr().out
    assert "missed / rejected" in out and "in_line" in out


def test_a_tracking_robot_is_busy_as_its_station(compared: list[dict]) -> None:
    """The continuous line's robots have no lanes of their own: each is listed with the busy
    share of the station whose tracking table drives it."""
    entry = compared[2]
    c = entry["compare"]
    assert c["robots"] == [st["robot"] for st in entry["stations"].values()] == ["r1", "r2"]
    for name, st in entry["stations"].items():
        assert c["busy"][st["robot"]] == pytest.approx(st["busy_share"])
        assert c["busy"][st["robot"]] == entry["utilization"][name]["busy"]
    assert c["parts_per_robot_hour"] == pytest.approx(entry["throughput_per_hour"] / 2)
