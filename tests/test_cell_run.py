"""Whole cycles of the robot-centred cell in MuJoCo: the cell specification's "done when" for the running cell.

One module-scoped run of scenarios/robot_centred.toml for 20 parts (about 30 s wall) and one of
robot_centred_double.toml for 4 parts (the first plus three steady cycles). References from
outside the code under test: MuJoCo's own contact list (read every scan by a hook of this test,
not by the loop's watch), the pallet's slot touch sensors in the signal log and the part bodies'
poses in MjData, the robot controller's planned job durations, the issue's key list.
"""

from __future__ import annotations

import json
import re
from collections import Counter
from dataclasses import dataclass, field

import numpy as np
import pytest
from report_contract import UTILIZATION_KEYS, contract_problems, schema_problems

from cell.build.assemble import part_half_extents
from cell.runner import Cell, build_cell, run_cell, scenario_with
from cell.scenario import load

SINGLE_PARTS = 20             # the cell specification: at least 20 parts of the default scenario
DOUBLE_PARTS = 4              # first part + three steady cycles (they agree within 1 %)
SAVING_TOLERANCE = 0.25       # |measured saving / hidden robot time - 1|
ANALYTIC_BELOW_BY_AT_MOST = 0.10   # the element-time estimate is below the simulation, not far
SLOT_XY_TOL_M = 0.010         # a part on a slot: centre within 10 mm of the slot site
SLOT_Z_TOL_M = 0.003          # ... resting on the board (centre half a height above the site)
UPRIGHT_COS = np.cos(np.radians(5.0))  # ... and standing upright within 5 degrees
COMPLETED = re.compile(r"part (\d+) on (\S+) slot (\d+)")


@dataclass
class Run:
    """A cell that has run, its report, the contacts this test saw in MjData and, per part on the
    pallet, its last pose there (slot, position, rotation) before the pallet was swapped out."""
    cell: Cell
    report: dict
    touches: Counter = field(default_factory=Counter)
    resting: dict = field(default_factory=dict)


def _run(name: str, parts: int) -> Run:
    scenario = scenario_with(load(name), parts, None, None)
    cell = build_cell(scenario)
    run = Run(cell, {})
    m, d, cmap = cell.plant.m, cell.plant.d, cell.cmap
    root = m.body(f"{scenario.robot.name}/arm6").id
    robot = np.array([b in cmap.robot_bodies and b != root for b in range(m.nbody)])
    other = np.array([b in cmap.machine_bodies or b in cmap.conveyor_bodies
                      for b in range(m.nbody)])

    ledger = cell.plant.ledger
    chained = cell.sim.on_scan

    def watch(t: float) -> None:
        if chained is not None:
            chained(t)
        for p in ledger.parts:
            if p.where.startswith("pallet:"):
                body = cmap.part_bodies[p.body]
                run.resting[p.id] = (int(p.where.rsplit(":", 1)[1]), d.xpos[body].copy(),
                                     d.xmat[body].reshape(3, 3).copy())
        if d.ncon == 0:
            return
        bodies = m.geom_bodyid[d.contact.geom[: d.ncon]]
        hit = ((robot[bodies[:, 0]] & other[bodies[:, 1]])
               | (robot[bodies[:, 1]] & other[bodies[:, 0]]))
        for g1, g2 in d.contact.geom[: d.ncon][hit]:
            run.touches[(m.geom(int(g1)).name, m.geom(int(g2)).name)] += 1

    cell.sim.on_scan = watch
    run.report = run_cell(cell, parts, scenario.run.duration_s)
    return run


@pytest.fixture(scope="module")
def single() -> Run:
    return _run("robot_centred", SINGLE_PARTS)


@pytest.fixture(scope="module")
def double() -> Run:
    return _run("robot_centred_double", DOUBLE_PARTS)


def test_twenty_parts_completed_and_every_part_accounted_for(single: Run) -> None:
    r = single.report
    assert r["parts_completed"] == SINGLE_PARTS
    assert r["parts_released"] == (r["parts_completed"] + r["parts_in_process"]
                                   + r["parts_waiting"] + r["parts_scrapped"])
    assert r["parts_scrapped"] == 0 and r["scrapped"] == []
    # The cell controller counted its places through the signal image, independently of the
    # plant's ledger; the completion events agree with both.
    name = single.cell.scenario.name
    assert single.cell.image[f"{name}.places"] == SINGLE_PARTS
    assert sum(e["kind"] == "part_completed" for e in r["events"]) == SINGLE_PARTS


@pytest.mark.parametrize("which", ["single", "double"])
def test_no_robot_geom_touched_the_machine_or_the_conveyor(which: str, request) -> None:
    run: Run = request.getfixturevalue(which)
    assert run.report["contacts"] == []
    assert [e for e in run.report["events"] if e["kind"] == "collision"] == []
    assert dict(run.touches) == {}


def _slot_log(run: Run, pallet: str) -> dict[int, list[tuple[float, bool]]]:
    log: dict[int, list[tuple[float, bool]]] = {}
    prefix = f"{pallet}.slot"
    for t, name, value in run.cell.image.changes:
        if name.startswith(prefix):
            log.setdefault(int(name[len(prefix):]), []).append((t, bool(value)))
    return log


def _on_intervals(changes: list[tuple[float, bool]], t_end: float) -> list[tuple[float, float]]:
    out, t_on = [], None
    for t, value in changes:
        if value and t_on is None:
            t_on = t
        elif not value and t_on is not None:
            out.append((t_on, t))
            t_on = None
    if t_on is not None:
        out.append((t_on, t_end))
    return out


def test_every_completed_part_was_sensed_on_its_own_pallet_slot(single: Run) -> None:
    """Each completion lies in an on-interval of its slot's touch sensor, and each on-interval
    holds exactly one completion: one part per deposit location, no part lost from a slot."""
    pallet = single.cell.scenario.pallet.name
    log = _slot_log(single, pallet)
    t_end = single.report["sim_time_s"]
    done: dict[int, list[float]] = {}
    for e in single.report["events"]:
        match = COMPLETED.fullmatch(e["detail"]) if e["kind"] == "part_completed" else None
        if match:
            assert match.group(2) == pallet
            done.setdefault(int(match.group(3)), []).append(e["t"])
    assert sum(len(v) for v in done.values()) == SINGLE_PARTS
    n_slots = single.cell.scenario.pallet.rows * single.cell.scenario.pallet.cols
    assert sorted(done) == list(range(n_slots))      # every slot used, 20 parts over 6 slots
    for k, times in done.items():
        intervals = _on_intervals(log.get(k, []), t_end)
        per_interval = [sum(a <= t <= b for t in times) for a, b in intervals]
        assert per_interval == [1] * len(times), (k, intervals, times)


def test_every_completed_part_came_to_rest_upright_on_its_slot(single: Run) -> None:
    """The pose of each finished part in MjData at its last scan on the pallet (before a full
    pallet was swapped out, or at the end of the run): centred on its slot site, on the board,
    upright; and the slots were filled in turn, one part per deposit location."""
    cell = single.cell
    d, cmap = cell.plant.d, cell.cmap
    half = part_half_extents(cell.scenario)
    finished = sorted((p for p in cell.plant.ledger.parts if p.state == "finished"),
                      key=lambda p: p.completed_s)
    assert len(finished) == SINGLE_PARTS
    assert sorted(single.resting) == sorted(p.id for p in finished)
    n_slots = len(cmap.slot_sites)
    slots = [single.resting[p.id][0] for p in finished]
    assert slots == [i % n_slots for i in range(SINGLE_PARTS)]
    for p in finished:
        k, pos, R = single.resting[p.id]
        site = d.site_xpos[cmap.slot_sites[k]]
        assert np.linalg.norm(pos[:2] - site[:2]) < SLOT_XY_TOL_M
        assert abs(pos[2] - site[2] - half[2]) < SLOT_Z_TOL_M
        assert R[2, 2] > UPRIGHT_COS
    # Full pallets left the cell; what is still on the pallet is where the plant says it is.
    left = [p for p in finished if p.where.startswith("pallet:")]
    assert len(left) == SINGLE_PARTS % n_slots
    assert {p.where for p in finished} == {"out"} | {p.where for p in left}


def _hidden_robot_time(run: Run) -> float:
    """What the double gripper's robot does while the machine runs (controllers/sequences.py,
    cycle_started -> placing -> ... -> to_machine): place the finished part with B, fetch the next
    raw part with A and go back to the door, planned from where load_retract ends; plus the
    gripper actions in it (close A at the conveyor, open B on the pallet). Averaged over the
    slots of the steady cycles measured (parts 1..3 go to slots 1..3)."""
    rc, sc = run.cell.robot, run.cell.scenario
    q_door = run.cell.program.points["mc_approach.mc1@gA"]
    motion = [sum(rc.plan_sequence([f"place.{k}", f"place_retract.{k}", "pick", "pick_retract",
                                    "wait_machine.mc1"], q_door)) for k in range(1, DOUBLE_PARTS)]
    open_s = 0.10   # fingers to the open limit, models/gripper_parallel/README.md
    return float(np.mean(motion)) + sc.gripper.close_time_s + open_s


def test_double_gripper_cycle_is_shorter_by_the_robot_time_the_swap_hides(single: Run,
                                                                          double: Run) -> None:
    t_single = single.report["cycle_time_s"]["mean"]
    t_double = double.report["cycle_time_s"]["mean"]
    hidden = _hidden_robot_time(double)
    saving = t_single - t_double
    assert saving > 0.0
    assert saving == pytest.approx(hidden, rel=SAVING_TOLERANCE)
    # The premise: with the swap the machine is the bottleneck, so the machine is busier.
    assert double.report["utilization"]["mc1"]["busy"] > single.report["utilization"]["mc1"]["busy"]


@pytest.mark.parametrize("which", ["single", "double"])
def test_the_report_keeps_the_json_contract(which: str, request) -> None:
    report = request.getfixturevalue(which).report
    assert contract_problems(report) == []
    assert schema_problems(report) == []
    assert json.loads(json.dumps(report)) == report
    assert set(report["utilization"]) == {"r1", "mc1", "cv1"}
    for row in report["utilization"].values():   # the four categories split the whole run
        assert sum(row[k] for k in UTILIZATION_KEYS) == pytest.approx(1.0, abs=1e-3)


@pytest.mark.parametrize("which", ["single", "double"])
def test_the_analytic_estimate_is_just_below_the_simulated_cycle(which: str, request) -> None:
    report = request.getfixturevalue(which).report
    mean, analytic = report["cycle_time_s"]["mean"], report["analytic_cycle_time_s"]
    assert (1.0 - ANALYTIC_BELOW_BY_AT_MOST) * mean < analytic < mean


@pytest.mark.parametrize("which", ["single", "double"])
def test_the_timeline_tiles_the_run_and_adds_up_to_the_utilization(which: str, request) -> None:
    """The timeline (from the signal change log) and the utilization (from the state machines'
    own time accounting) are two computations of the same thing."""
    report = request.getfixturevalue(which).report
    t_end = report["sim_time_s"]
    scan = request.getfixturevalue(which).cell.scenario.run.scan_s
    lanes: dict[str, list[dict]] = {}
    for iv in report["timeline"]:
        lanes.setdefault(iv["lane"], []).append(iv)
    assert set(lanes) == {"r1", "mc1", "cv1", "pal1"}
    for name, ivs in lanes.items():
        assert ivs[0]["t0"] == 0.0 and ivs[-1]["t1"] == pytest.approx(t_end)
        assert all(a["t1"] == b["t0"] for a, b in zip(ivs, ivs[1:]))
        if name in report["utilization"]:
            for cat in UTILIZATION_KEYS:
                total = sum(iv["t1"] - iv["t0"] for iv in ivs if iv["category"] == cat)
                assert total / t_end == pytest.approx(report["utilization"][name][cat],
                                                      abs=2 * scan / t_end)
