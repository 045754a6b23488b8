"""The mobile work cell (scenarios/mobile_rail.toml): arm6 on a floor track serving three
machining centres farther apart than its reach, run, recorded and reported.

References: MuJoCo's own state (the carriage's slide joint and the TCP site, every scan), the
scenario's layout (where each machine stands along the track), the part ledger's accounting,
the recording read back with Rerun's reader, and the report's utilization section for the
interference estimate's times.
"""

from __future__ import annotations

import numpy as np
import pytest

from cell.recording.paths import body_entity
from cell.recording.readback import read_recording
from cell.recording.session import attach_recorder, finish_recording, make_recorder
from cell.runner import build_cell, run_cell, scenario_with
from cell.scenario import load

NAME = "mobile_rail"
PARTS = 4
REACH_M = 0.95           # arm6's reach from its shoulder axis (models/arm6/dh.toml)
AT_STATION_M = 0.002     # the carriage at a machine's track position within this


@pytest.fixture(scope="module")
def run(tmp_path_factory: pytest.TempPathFactory) -> dict:
    scenario = scenario_with(load(NAME), PARTS, None, None)
    path = tmp_path_factory.mktemp("mobile") / "run.rrd"
    recorder = make_recorder(scenario, path)
    cell = build_cell(scenario, recorder=recorder)
    attach_recorder(cell, recorder)
    m, d = cell.plant.m, cell.plant.d
    track = cell.cmap.rails[0].qpos_adr
    tcp = m.site("r1/tcp").id
    seen: list[tuple[float, float, np.ndarray]] = []

    def on_scan(t: float) -> None:
        seen.append((t, float(d.qpos[track]), d.site_xpos[tcp].copy()))

    cell.sim.on_scan = on_scan
    report = run_cell(cell, scenario.run.parts, scenario.run.duration_s)
    finish_recording(cell, recorder, report, path)
    return {"cell": cell, "scenario": scenario, "report": report, "seen": seen,
            "rec": read_recording(path)}


def test_machines_are_farther_apart_than_one_reach(run):
    xy = [np.array(mc.xyz[:2]) for mc in run["scenario"].all_machines]
    assert len(xy) >= 3
    assert min(np.linalg.norm(a - b) for i, a in enumerate(xy) for b in xy[i + 1:]) > REACH_M


def test_every_part_accounted_for_and_no_contact(run):
    r = run["report"]
    assert r["parts_completed"] >= PARTS
    assert r["parts_released"] == (r["parts_completed"] + r["parts_in_process"]
                                   + r["parts_waiting"] + r["parts_scrapped"])
    assert r["parts_scrapped"] == 0
    assert r["contacts"] == []


def test_the_carriage_stops_at_every_machine(run):
    """MuJoCo's slide joint comes to each machine's position along the track (its x: the track
    runs along +x from x = 0), and the TCP is then beside that machine, not reaching along."""
    q = np.array([s[1] for s in run["seen"]])
    tcp = np.array([s[2] for s in run["seen"]])
    for mc in run["scenario"].all_machines:
        at = np.abs(q - mc.xyz[0]) < AT_STATION_M
        assert at.any(), f"the carriage never stopped at {mc.name}"
        near_fixture = np.linalg.norm(tcp[at, :2] - np.array(mc.xyz[:2]), axis=1)
        assert near_fixture.min() < 0.1


def test_the_track_and_carriage_are_in_the_recording(run):
    rec, cell = run["rec"], run["cell"]
    t, q = rec.series("/robot/r1/joint/q/0", "Scalars:scalars")   # joint 1 of 7: the track
    values = np.array([float(np.ravel(v)[0]) for v in q])
    assert values.max() == pytest.approx(max(mc.xyz[0] for mc in run["scenario"].all_machines),
                                         abs=0.01)
    carriage = body_entity(cell.plant.m, cell.cmap.rails[0].carriage_body)
    assert carriage in rec.entities


def test_the_mobile_section_measures_the_cycle(run):
    """Ts + Tr per load is the robot's busy time per load of the utilization section, and the
    machine's automatic time is its machining time plus its own door and clamp travel."""
    r, sc = run["report"], run["scenario"]
    mob = r["mobile"]
    assert mob["rail"] == "tr1" and mob["machines"] == 3
    loads = r["robots"]["r1"]["loads"]
    robot_busy_s = r["utilization"]["r1"]["busy"] * r["sim_time_s"]
    assert mob["service_time_s"] + mob["repositioning_time_s"] == pytest.approx(
        robot_busy_s / loads, rel=0.02)
    machining_s = sc.machines[0].machining_time_s
    assert machining_s < mob["automatic_time_s"] < machining_s + 6.0
    n = (mob["automatic_time_s"] + mob["service_time_s"]) / (
        mob["service_time_s"] + mob["repositioning_time_s"])
    assert mob["interference_n"] == pytest.approx(n)
    assert 0.0 < mob["travel_time_s"] < r["sim_time_s"]
    assert set(mob["machine_wait_for_robot_s"]) == {mc.name for mc in sc.all_machines}


def test_a_fixed_robot_cell_reports_an_empty_mobile_section():
    from cell.report.mobile import MOBILE_KEYS, empty_mobile_section
    section = empty_mobile_section(1)
    assert set(section) == set(MOBILE_KEYS)
    assert section["rail"] is None and section["interference_n"] is None
