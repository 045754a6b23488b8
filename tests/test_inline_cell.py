"""The in-line sealing line (scenarios/in_line_intermittent.toml) run in MuJoCo, against figures
worked by hand from the scenario and against MuJoCo's own state.

By hand: st1's seam is four sides of a 0.17 m x 0.13 m rectangle with two corners rounded at
r = 20 mm: 0.13 + pi 0.02 / 2 + 0.09 + pi 0.02 / 2 + 0.13 = 0.4128 m; traced at 0.1 m/s with
2 m/s^2 (a trapezoid: L / v + v / a) it takes 4.178 s. The walking beam lifts 0.03 m (0.01 m
below the rests to 0.02 m above) at 0.1 m/s and 1 m/s^2 (0.03 / 0.1 + 0.1 / 1 = 0.4 s), advances
0.6 m at 0.5 m/s (0.6 / 0.5 + 0.5 / 1 = 1.7 s) and lowers again (0.4 s): 2.5 s of motion per
index. A synchronous line's cycle is its slowest station's time plus the index time.
"""

from __future__ import annotations

import copy
import math

import mujoco
import numpy as np
import pytest
from report_contract import schema_problems

from cell.runner import build_cell, run_cell, scenario_with
from cell.scenario import load

SCAN_S = 0.010
PARTS = 4
SEAM_ST1_M = 0.13 + math.pi * 0.02 / 2 + 0.09 + math.pi * 0.02 / 2 + 0.13
PROCESS_MPS, ACCEL_MPS2 = 0.10, 2.0
INDEX_MOTION_S = (0.03 / 0.1 + 0.1 / 1.0) * 2 + (0.6 / 0.5 + 0.5 / 1.0)


MOVING_MPS = 0.001     # the tcp site moves faster than 1 mm/s: the robot is running its program


@pytest.fixture(scope="module")
def run():
    """Four parts through the line, with r1's tcp site speed sampled from MuJoCo every scan
    (with st1's process output at that scan)."""
    scenario = scenario_with(load("in_line_intermittent"), PARTS, None, None)
    cell = build_cell(scenario)
    m, d = cell.cmap.model, cell.plant.d
    tcp = cell.cmap.robots[0].tcp_site
    v6 = np.zeros(6)
    speeds: list[tuple[float, float, bool]] = []

    def sample(t: float) -> None:
        mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_SITE, tcp, v6, 0)
        speeds.append((t, float(np.linalg.norm(v6[3:])), bool(cell.image["st1.process_on"])))

    cell.sim.on_scan = sample
    report = run_cell(cell, scenario.run.parts, scenario.run.duration_s)
    return cell, report, speeds


def _spans(changes, name: str) -> list[tuple[float, float]]:
    """(rise, fall) times of a boolean signal from the change log."""
    out, since = [], None
    for t, n, v in changes:
        if n != name:
            continue
        if v and since is None:
            since = t
        elif not v and since is not None:
            out.append((since, t))
            since = None
    return out


def test_the_index_time_is_the_beams_trapezoids_plus_the_set_down(run):
    cell, report, _ = run
    tf = report["transfer"]
    assert tf["index_time_analytic_s"] == pytest.approx(INDEX_MOTION_S, abs=1e-9)
    # Measured: the motion, the parts' settling on their nests (0.05 s), the limit switches'
    # closing behind the servo and a scan of the request: within 0.15 s more.
    assert INDEX_MOTION_S < tf["index_time_s"] < INDEX_MOTION_S + 0.15


def test_the_cycle_is_the_slowest_station_plus_the_index_time_within_one_scan(run):
    cell, report, _ = run
    tf = report["transfer"]
    slowest = max(v for v in tf["station_times_s"].values())
    assert tf["bottleneck"] == "st1"
    assert report["parts_completed"] == PARTS
    assert tf["cycle_s"] == pytest.approx(slowest + tf["index_time_s"], abs=SCAN_S)
    assert report["cycle_time_s"]["mean"] == pytest.approx(tf["cycle_s"], abs=SCAN_S)
    assert tf["analytic_cycle_s"] == pytest.approx(
        max(tf["station_times_analytic_s"].values()) + INDEX_MOTION_S, abs=1e-9)


def test_the_process_is_on_for_the_seam_length_over_the_process_speed(run):
    cell, report, _ = run
    spans = _spans(cell.image.changes, "st1.process_on")
    assert len(spans) >= PARTS
    hand = SEAM_ST1_M / PROCESS_MPS + PROCESS_MPS / ACCEL_MPS2
    for t0, t1 in spans:
        assert t1 - t0 == pytest.approx(hand, abs=SCAN_S)


def test_the_tcp_moves_at_the_process_speed_on_the_seam(run):
    _, _, speeds = run
    on_seam = [v for _, v, process in speeds if process]
    # The median: the cruise, away from the 0.05 s ramps at each end of every seam.
    assert np.median(on_seam) == pytest.approx(PROCESS_MPS, rel=0.02)


def test_the_station_time_is_the_time_the_tcp_site_moves_in_mujoco(run):
    cell, report, speeds = run
    # Stretches of motion of r1's tcp site (rests shorter than 0.2 s, at the fine points, kept
    # inside): one per program run, from leaving home to being back.
    runs, start, last = [], None, None
    for t, v, _ in speeds:
        if v > MOVING_MPS:
            if start is not None and t - last > 0.2:
                runs.append((start, last))
                start = None
            start = t if start is None else start
            last = t
    runs.append((start, last))
    # The station's working spans from its state log (working -> done).
    work, since = [], None
    for t, name, value in cell.image.changes:
        if name == "st1.state":
            if value == "working":
                since = t
            elif since is not None:
                work.append((since, t))
                since = None
    assert len(work) >= PARTS and len(runs) >= len(work)
    for (w0, w1), (m0, m1) in zip(work, runs):
        # The tcp starts moving at the scan the station starts the robot; the station is done
        # a scan after the joints are within 1 mrad of home, which MuJoCo's servos close in
        # under 0.2 s more (the tcp still creeping faster than 1 mm/s until then).
        assert m0 - w0 == pytest.approx(0.0, abs=2 * SCAN_S)
        assert w1 - 2 * SCAN_S <= m1 <= w1 + 0.2


def test_every_station_works_every_part_and_its_seam_stays_in_tolerance(run):
    cell, report, _ = run
    for name, st in report["stations"].items():
        tol = next(s.tolerance_mm for s in cell.scenario.stations if s.name == name)
        assert st["parts_done"] >= PARTS
        assert st["parts_rejected"] == 0 and st["first_pass_yield"] == 1.0
        assert 0.0 < st["seam_rms_mm"] <= st["seam_max_mm"] < tol
    busy = {k: v["busy_share"] for k, v in report["stations"].items()}
    assert busy["st1"] > busy["st2"]          # the long seam: st1 is the line's bottleneck


def test_every_released_part_is_accounted_for_and_rests_registered_on_a_nest(run):
    cell, report, _ = run
    counted = sum(report[k] for k in ("parts_completed", "parts_in_process", "parts_waiting",
                                      "parts_scrapped", "parts_missed"))
    assert counted == report["parts_released"]
    d = cell.plant.d
    nests = [T[:3, 3] for T in cell.cmap.nests]
    on_line = [p for p in cell.plant.ledger.parts if p.where == "line"]
    assert len(on_line) == report["parts_in_process"]
    for part in on_line:    # at rest between indexes: on a nest within its stops' clearance
        p = d.xpos[cell.cmap.part_bodies[part.body]]
        assert min(np.linalg.norm(p - n) for n in nests) < 0.0015


def test_the_beam_never_moves_while_a_robot_works(run):
    cell, _, _ = run
    changes = cell.image.changes
    lifts = _spans(changes, "tf1.lift")
    work = _spans(changes, "r1.busy") + _spans(changes, "r2.busy")
    for a0, a1 in lifts:
        assert all(b1 <= a0 or b0 >= a1 for b0, b1 in work)
    assert not cell.sim.contacts.pairs


@pytest.mark.parametrize("breakage", ["no bottleneck", "negative seam", "unknown station key"])
def test_the_report_validates_and_a_broken_line_section_fails(run, breakage):
    _, report, _ = run
    assert schema_problems(report) == []
    broken = copy.deepcopy(report)
    if breakage == "no bottleneck":
        del broken["transfer"]["bottleneck"]
    elif breakage == "negative seam":
        broken["stations"]["st1"]["seam_max_mm"] = -1.0
    else:
        broken["stations"]["st2"]["seam_mean_mm"] = 0.1
    assert schema_problems(broken) != []


def test_the_transfer_reports_each_stations_busy_share(run):
    _, report, _ = run
    tf, stations = report["transfer"], report["stations"]
    assert tf["busy_share"] == {k: v["busy_share"] for k, v in stations.items()}
    # Busy while working: the station time of each part done, and of the one it may be
    # working on when the run stops.
    for name, st in stations.items():
        busy_s = st["busy_share"] * report["sim_time_s"]
        done_s = st["station_time_s"] * st["parts_done"]
        assert done_s - SCAN_S <= busy_s <= done_s + st["station_time_s"] + SCAN_S


def test_a_part_knocked_off_the_line_is_scrapped_and_still_accounted_for():
    scenario = scenario_with(load("in_line_intermittent"), 0, 4.0, None)
    cell = build_cell(scenario)
    cell.sim.advance(0.05)                       # part 0 on the load nest
    part, _ = cell.plant.part_at(0)
    adr = int(cell.cmap.part_qpos[part.body])
    cell.plant.d.qpos[adr + 1] += 0.4            # pushed off the rails, beside the line
    mujoco.mj_forward(cell.cmap.model, cell.plant.d)
    report = run_cell(cell, 0, 4.0)
    assert {"part": part.id, "reason": "fell_off_line"} in report["scrapped"]
    counted = sum(report[k] for k in ("parts_completed", "parts_in_process", "parts_waiting",
                                      "parts_scrapped", "parts_missed"))
    assert counted == report["parts_released"] and report["parts_scrapped"] == 1
