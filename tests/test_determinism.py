"""The same scenario and seed give the same run (DESIGN.md: "Everything is deterministic for a
given scenario and seed"); another seed gives another run.

The scenario is the default cell with random (seeded, exponential) arrivals, so the seed reaches
the plant; each run simulates 15 s (two or more parts released, the first one picked).
Reports must be equal key by key except the wall-clock keys, and so must the whole signal
change log.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from cell.runner import build_cell, run_cell, scenario_with
from cell.scenario import load
from cell.scenario.loader import SCENARIOS_DIR

WALL_CLOCK_KEYS = {"wall_time_s", "realtime_factor", "timing_s"}
DURATION_S = 15.0
RANDOM_ARRIVALS = '[arrivals]\nkind = "random"\nmean_s = 6.0\nmin_gap_s = 2.0\nmax_queue = 4\n'


def _scenario_file(tmp: Path) -> Path:
    text = (SCENARIOS_DIR / "robot_centred.toml").read_text()
    start = text.index("[arrivals]")
    end = text.index("[conveyor]")
    path = tmp / "random_arrivals.toml"
    path.write_text(text[:start] + RANDOM_ARRIVALS + "\n" + text[end:])
    return path


def _run(path: Path, seed: int) -> tuple[dict, list]:
    scenario = scenario_with(load(path), 0, DURATION_S, seed)
    cell = build_cell(scenario)
    report = run_cell(cell, 0, DURATION_S)
    return {k: v for k, v in report.items() if k not in WALL_CLOCK_KEYS}, list(cell.image.changes)


@pytest.fixture(scope="module")
def runs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, tuple[dict, list]]:
    path = _scenario_file(tmp_path_factory.mktemp("determinism"))
    return {"a": _run(path, 7), "b": _run(path, 7), "other seed": _run(path, 8)}


def test_same_scenario_and_seed_give_identical_reports(runs: dict) -> None:
    (ra, _), (rb, _) = runs["a"], runs["b"]
    assert ra.keys() == rb.keys()
    for key in ra:
        assert ra[key] == rb[key], key
    assert ra["sim_time_s"] == pytest.approx(DURATION_S)
    assert ra["parts_released"] >= 2 and ra["seed"] == 7


def test_same_scenario_and_seed_give_identical_signal_logs(runs: dict) -> None:
    (_, ca), (_, cb) = runs["a"], runs["b"]
    assert len(ca) > 100
    assert ca == cb


def test_another_seed_gives_other_arrivals(runs: dict) -> None:
    def releases(report: dict) -> list[float]:
        return [e["t"] for e in report["events"] if e["kind"] == "part_released"]
    assert releases(runs["a"][0]) != releases(runs["other seed"][0])
