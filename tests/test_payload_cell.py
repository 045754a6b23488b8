"""The payload check in the running cell: a heavy part in the vacuum gripper, on drives derated
to 35 % of arm6's rated torques, gets moves slowed to fit and a longer cycle than the default
part, and than the same heavy part on the full ratings (where nothing is slowed); the check's
arm and gripper masses are the compiled cell's."""

from __future__ import annotations

from typing import Any

import mujoco
import numpy as np
import pytest
from dynamics_cases import random_state

from cell.build.cellmap import site_pose
from cell.build.payload import gripper_payload
from cell.kinematics.arm6_dynamics import arm6_dynamic_robot
from cell.runner import build_cell, run_cell, scenario_with
from cell.scenario import load

SCENARIO = "robot_centred_vacuum"
PARTS = 2
HEAVY_KG = 1.5
DERATED = 0.35
CASES = {
    "default_part": (None, DERATED),
    "heavy_part": (HEAVY_KG, DERATED),
    "heavy_full_rating": (HEAVY_KG, 1.0),
}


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
    def slowed(name: str) -> dict[tuple[str, int], float]:
        return {(s["job"], s["move"]): s["factor"] for s in reports[name]["payload"]["slowed_moves"]}

    light, heavy = slowed("default_part"), slowed("heavy_part")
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
        rated = [fraction * t for t in (300, 300, 150, 30, 30, 15)]   # models/arm6/dh.toml
        assert section["rated_torque_nm"] == pytest.approx(rated)
        assert all(m["worst"] >= -1e-9 for m in section["torque_margin_per_job"].values()), name


@pytest.mark.parametrize("name", ["robot_centred", "robot_centred_double", "robot_centred_vacuum"])
def test_check_uses_the_cells_masses(name: str) -> None:
    """The link dynamics read from the compiled cell equal arm6.xml's converted into DH frames
    (a separate path: the XML parser), and the gripper's mass and centre of mass are MuJoCo's
    subtree mass and subtree centre of mass of the gripper."""
    cell = build_cell(load(name))
    check = cell.payload_check
    reference = arm6_dynamic_robot(base=cell.program.robot.base)
    for seed in range(3):
        q, qd, qdd = random_state(reference, seed)
        tau = check.robot.rne(q, qd, qdd)
        np.testing.assert_allclose(tau, reference.rne(q, qd, qdd), rtol=0, atol=1e-9)
    model = cell.cmap.model
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    mujoco.mj_comPos(model, data)
    palm = next(iter(cell.cmap.tools.values())).palm_body
    grip = gripper_payload(cell.cmap)
    assert grip.mass_kg == pytest.approx(float(model.body_subtreemass[palm]), rel=1e-12)
    flange = site_pose(data, cell.cmap.flange_site)
    world_com = flange[:3, :3] @ grip.com + flange[:3, 3]
    np.testing.assert_allclose(world_com, data.subtree_com[palm], atol=1e-12)
