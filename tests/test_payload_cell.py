"""The payload check in the running cell: a heavy part in the vacuum gripper, on drives derated
to 35 % of arm6's rated torques, gets moves slowed to fit and a longer cycle than the default
part, and than the same heavy part on the full ratings (where nothing is slowed)."""

from __future__ import annotations

from typing import Any

import pytest

from cell.runner import build_cell, run_cell, scenario_with
from cell.scenario import load

SCENARIO = "robot_centred_vacuum"
PARTS = 2
HEAVY_KG = 1.5
DERATED = 0.35
CASES = {"default_part": (None, DERATED), "heavy_part": (HEAVY_KG, DERATED), "heavy_full_rating": (HEAVY_KG, 1.0)}


def _run(mass_kg: float | None, fraction: float) -> dict[str, Any]:
    overrides: dict[str, Any] = {"robot.rated_torque_fraction": fraction}
    if mass_kg is not None:
        overrides["part.mass_kg"] = mass_kg
    sc = scenario_with(load(SCENARIO, overrides), PARTS, None, None)
    return run_cell(build_cell(sc), sc.run.parts, sc.run.duration_s)


@pytest.fixture(scope="module")
def reports() -> dict[str, dict[str, Any]]:
    return {name: _run(*args) for name, args in CASES.items()}


def test_every_run_finishes_its_parts(reports: dict[str, dict[str, Any]]) -> None:
    for name, rep in reports.items():
        assert rep["parts_completed"] == PARTS, name
        assert rep["payload"]["overloaded_moves"] == [], name


def test_heavy_part_slows_more_moves_by_more(reports: dict[str, dict[str, Any]]) -> None:
    light = {(s["job"], s["move"]): s["factor"] for s in reports["default_part"]["payload"]["slowed_moves"]}
    heavy = {(s["job"], s["move"]): s["factor"] for s in reports["heavy_part"]["payload"]["slowed_moves"]}
    assert len(heavy) > len(light)
    assert all(heavy[key] > factor for key, factor in light.items())
    assert reports["heavy_full_rating"]["payload"]["slowed_moves"] == []


def test_heavy_part_cycle_is_longer(reports: dict[str, dict[str, Any]]) -> None:
    cycle = {name: rep["cycle_time_s"]["mean"] for name, rep in reports.items()}
    assert cycle["heavy_part"] > cycle["default_part"]
    assert cycle["heavy_part"] > cycle["heavy_full_rating"]


def test_margins_respect_the_derated_ratings(reports: dict[str, dict[str, Any]]) -> None:
    """Every job's worst margin is >= 0 once slowed; the margins are against the derated torque."""
    for name, rep in reports.items():
        section = rep["payload"]
        assert section["checked"]
        fraction = CASES[name][1]
        assert section["rated_torque_nm"] == pytest.approx([fraction * t for t in (300, 300, 150, 30, 30, 15)])
        assert all(m["worst"] >= -1e-9 for m in section["torque_margin_per_job"].values()), name
