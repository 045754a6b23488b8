"""The mobile cell's program: taught points carry a track position, straight lines keep the
track still, and `rail.coordinated` chooses one seven-axis joint move or the track first.

References: the scenario's layout (each machine's place along the track, which runs along +x
from x = 0) and the planned trajectories sampled at the path rate.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from cell.runner import build_cell
from cell.scenario import load

NAME = "mobile_rail"
RATE_HZ = 250.0


@pytest.fixture(scope="module", params=[True, False], ids=["coordinated", "track_first"])
def cell(request):
    sc = load(NAME)
    sc = dataclasses.replace(sc, rail=dataclasses.replace(sc.rail, coordinated=request.param))
    return build_cell(sc)


def test_taught_points_carry_the_station_track_position(cell):
    points = cell.program.points
    for mc in cell.scenario.all_machines:
        for p in ("mc_approach", "mc_above", "mc_fixture"):
            assert points[f"{p}.{mc.name}@gA"][0] == pytest.approx(mc.xyz[0], abs=1e-9)
    assert points["pick@gA"][0] == pytest.approx(cell.scenario.conveyor.pick_xyz[0], abs=1e-9)
    assert points["home"][0] == cell.scenario.rail.home_m


def test_straight_lines_keep_the_track_still(cell):
    robot = cell.robot
    plans = robot.planner.plan_job(robot.jobs["load.mc2"], cell.program.points["home"])
    linear = [p for p in plans if p.move.kind == "linear"]
    assert len(linear) == 2
    for planned in linear:
        _, q, _, _ = planned.trajectory.sample(RATE_HZ)
        assert np.ptp(q[:, 0]) < 1e-12


def test_coordinated_joint_move_or_track_first(cell):
    """Coordinated: home -> mc2's approach is one move of all seven joints. Track first: a move
    of the track alone (the arm's six joints held), then the arm alone at mc2's position."""
    robot = cell.robot
    home = cell.program.points["home"]
    plans = robot.planner.plan_job(robot.jobs["load.mc2"], home)
    first = plans[0].trajectory.sample(RATE_HZ)[1]
    if cell.scenario.rail.coordinated:
        assert plans[0].move.kind == "joint"
        assert np.ptp(first[:, 0]) == pytest.approx(1.8) and np.ptp(first[:, 1:], axis=0).max() > 0.1
    else:
        assert [p.move.kind for p in plans[:2]] == ["track", "joint"]
        assert np.ptp(first[:, 0]) == pytest.approx(1.8)
        assert np.ptp(first[:, 1:], axis=0).max() < 1e-12
        second = plans[1].trajectory.sample(RATE_HZ)[1]
        assert np.ptp(second[:, 0]) < 1e-12
    end = plans[-1].trajectory.q_end
    assert end[0] == pytest.approx(1.8)
