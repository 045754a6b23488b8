"""The device blocks' hooks: every block reports its section, and says whether it is still.

A short run of the default cell: the report's `devices` section names every block of the plant,
and the figures agree with what MuJoCo and the part accounting saw (door closes against the
machined parts, belt starts against the conveyor's run commands).
"""

from __future__ import annotations

from cell.runner import build_cell, run_cell, scenario_with
from cell.scenario import load


def test_every_block_reports_and_the_figures_match_the_run() -> None:
    cell = build_cell(scenario_with(load("robot_centred"), 3, 90.0, None))
    report = run_cell(cell, 3, 90.0)
    devices = report["devices"]
    assert list(devices) == [b.name for b in cell.plant.blocks] == ["cv1", "mc1", "pal1", "r1.gA"]
    machined = sum(p.machined for p in cell.plant.ledger.parts)
    assert machined >= 3
    # one door close per machine cycle (the door closes before the spindle may start)
    assert devices["mc1"]["door_closes"] == machined
    # the belt starts on every rising edge of its run command (no jam in this cell)
    edges = sum(1 for _, name, value in cell.image.changes if name == "cv1.run" and value)
    assert devices["cv1"] == {"belt_starts": edges, "jammed": False} and edges >= 3
    assert devices["pal1"] == {"swaps": 0, "swapping": False}
    assert devices["r1.gA"]["grasps"] >= 2 * machined   # at the conveyor and at the fixture


def test_blocks_are_still_by_default_and_a_cup_building_vacuum_is_not() -> None:
    cell = build_cell(load("robot_centred_vacuum"))
    plant = cell.plant
    assert all(b.still() for b in plant.blocks)
    cup = plant.grippers["r1.gA"]
    cup.sealed_at = 0.0   # the cup has sealed on a part and its vacuum is building up
    assert not cup.still()
