"""The cell with the other end effectors and part shapes: a vacuum cup, a cylindrical part.

Short MuJoCo runs (2 parts each): the parts are finished and accounted for, and no robot geom
touches the machine or the conveyor.
"""

from __future__ import annotations

import dataclasses

import pytest

from cell.runner import build_cell, run_cell, scenario_with
from cell.scenario import load

PARTS = 2


def _cylinder(scenario):
    part = dataclasses.replace(scenario.part, shape="cylinder", size_m=(0.05, 0.05))
    return dataclasses.replace(scenario, part=part)


CASES = {
    "vacuum cup": lambda: load("robot_centred_vacuum"),
    "cylinder part": lambda: _cylinder(load("robot_centred")),
}


@pytest.fixture(scope="module", params=sorted(CASES))
def report(request):
    scenario = scenario_with(CASES[request.param](), PARTS, 120.0, None)
    return run_cell(build_cell(scenario), PARTS, 120.0)


def test_parts_are_finished_and_accounted_for(report) -> None:
    assert report["parts_completed"] == PARTS
    assert report["parts_scrapped"] == 0
    assert report["parts_released"] == (report["parts_completed"] + report["parts_in_process"]
                                        + report["parts_waiting"] + report["parts_scrapped"])


def test_the_robot_touches_neither_machine_nor_conveyor(report) -> None:
    assert report["contacts"] == []
    assert not [e for e in report["events"] if e["kind"] == "collision"]
