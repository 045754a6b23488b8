"""The robot-centred cell run with a cylindrical and with a polar robot (`robot.kind`).

References from outside the code under test: MuJoCo's `tcp` site position in MjData at the scan
the grasp is sensed, against the taught pick and fixture points; MuJoCo's contact list between
the robot and the machine or conveyor; the report's counts.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import mujoco
import numpy as np
import pytest

from cell.build.cellmap import compile_cell
from cell.build.program import cell_home
from cell.errors import ScenarioError
from cell.runner import Cell, build_cell, run_cell, scenario_with
from cell.scenario import load
from controllers.sequences import machine_job

PARTS = 2
GRASP_TCP_TOL_M = 0.002     # TCP at the taught point when the grasp is sensed (robot at rest)


@dataclass
class KindRun:
    cell: Cell
    report: dict
    grasps: list = field(default_factory=list)     # (job, measured tcp xyz)
    touches: int = 0


def _run(name: str) -> KindRun:
    scenario = scenario_with(load(name), PARTS, None, None)
    cell = build_cell(scenario)
    run = KindRun(cell, {})
    m, d, cmap = cell.plant.m, cell.plant.d, cell.cmap
    r = scenario.robot.name
    root = m.body(f"{r}/{scenario.robot.kind}").id
    robot = np.array([b in cmap.robot_bodies and b != root for b in range(m.nbody)])
    other = np.array([b in cmap.machine_bodies or b in cmap.conveyor_bodies
                      for b in range(m.nbody)])
    chained = cell.sim.on_scan
    was = {"grasp": False}

    def watch(t: float) -> None:
        if chained is not None:
            chained(t)
        grasp = bool(cell.image[f"{r}.gA.grasp_ok"])
        if grasp and not was["grasp"]:
            run.grasps.append((str(cell.image[f"{r}.job"]), d.site_xpos[cmap.tcp_site].copy()))
        was["grasp"] = grasp
        if d.ncon:
            bodies = m.geom_bodyid[d.contact.geom[: d.ncon]]
            run.touches += int(np.sum((robot[bodies[:, 0]] & other[bodies[:, 1]])
                                      | (robot[bodies[:, 1]] & other[bodies[:, 0]])))

    cell.sim.on_scan = watch
    run.report = run_cell(cell, PARTS, scenario.run.duration_s)
    return run


@pytest.fixture(scope="module", params=["robot_centred_cylindrical", "robot_centred_polar"])
def kind_run(request) -> KindRun:
    return _run(request.param)


def test_parts_machined_placed_and_accounted_for(kind_run: KindRun) -> None:
    r = kind_run.report
    assert r["parts_completed"] == PARTS
    assert r["parts_released"] == (r["parts_completed"] + r["parts_in_process"]
                                   + r["parts_waiting"] + r["parts_scrapped"])
    assert r["parts_scrapped"] == 0
    kinds = [e["kind"] for e in r["events"]]
    assert kinds.count("part_machined") >= PARTS and kinds.count("part_completed") == PARTS
    assert {e["level"] for e in r["events"]} == {"INFO"}       # no fault, no alarm
    assert r["cycle_time_s"]["mean"] > 0.0


def test_the_configured_robot_is_the_one_built(kind_run: KindRun) -> None:
    cell = kind_run.cell
    kind = cell.scenario.robot.kind
    m = cell.cmap.model
    slides = [m.jnt_type[m.joint(f"r1/joint{i}").id] == mujoco.mjtJoint.mjJNT_SLIDE
              for i in range(1, 7)]
    assert cell.program.robot.name == kind
    assert slides == [lk.prismatic for lk in cell.program.robot.links] and any(slides)


def test_tcp_is_at_the_taught_point_when_the_grasp_is_sensed(kind_run: KindRun) -> None:
    points = kind_run.cell.program.points
    # The job selected at that scan: the one that closed the gripper, or the retract the cell
    # controller selects in the same scan; either way the robot still stands at the point.
    mc = kind_run.cell.scenario.machine.name
    taught = {"pick": points["pick"][:3, 3],
              machine_job("unload", mc, 1): points[machine_job("mc_fixture", mc, 1)][:3, 3]}
    seen = {job.replace("_retract", "") for job, _ in kind_run.grasps}
    assert seen == set(taught)
    for job, tcp in kind_run.grasps:
        point = taught[job.replace("_retract", "")]
        assert np.linalg.norm(tcp - point) < GRASP_TCP_TOL_M, (job, tcp, point)


def test_robot_never_touches_the_machine_or_conveyor(kind_run: KindRun) -> None:
    assert kind_run.touches == 0


def _write(tmp_path, robot: str, extra: str = "") -> str:
    path = tmp_path / "cell.toml"
    path.write_text(f"[robot]\n{robot}\n{extra}")
    return str(path)


def test_model_other_than_kind_is_an_error(tmp_path) -> None:
    with pytest.raises(ScenarioError, match="robot.model"):
        load(_write(tmp_path, 'kind = "polar"\nmodel = "arm6"'))


def test_kind_sets_the_model(tmp_path) -> None:
    s = load(_write(tmp_path, 'kind = "cylindrical"'))
    assert s.robot.model == "cylindrical" and load().robot.kind == "arm6"


@pytest.mark.parametrize("robot, extra, key", [
    ('kind = "cartesian"', "", "robot.kind"),
    ('kind = "polar"', "[safety]\nenabled = true\n", "safety.enabled"),
    ('kind = "drum"', "", "robot.kind"),
])
def test_unsupported_combinations_name_the_key(tmp_path, robot: str, extra: str, key: str) -> None:
    with pytest.raises(ScenarioError, match=key):
        load(_write(tmp_path, robot, extra))


def test_station_out_of_reach_names_the_work_volume(tmp_path) -> None:
    path = _write(tmp_path, 'kind = "cylindrical"', "[pallet]\nxyz = [0.0, 1.3, 0.0]\n")
    with pytest.raises(ScenarioError, match="pallet.xyz.*work volume"):
        build_cell(load(path))


def test_home_deg_takes_millimetres_for_a_slide(tmp_path) -> None:
    scenario = load(_write(tmp_path, 'kind = "cylindrical"\nhome_deg = [165.0, 400.0, 300.0, 0.0, 90.0, 0.0]'))
    q = cell_home(scenario, compile_cell(scenario))
    assert q == pytest.approx([np.radians(165.0), 0.40, 0.30, 0.0, np.radians(90.0), 0.0])
