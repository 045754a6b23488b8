"""One robot serving several machining centres in MuJoCo (scenarios/robot_centred_2mc.toml).

The cell controller serves the machines in turn (controllers/sequences.py). References from
outside the code under test: the robot's job signal and each machine's own state signal in the
signal log, the plant's part ledger, MuJoCo's contact list (the loop's watch), the analytic
element-time estimate, and the one-machine cell of the same scenario otherwise.
"""

from __future__ import annotations

import dataclasses

import pytest
from report_contract import UTILIZATION_KEYS, contract_problems

from cell.runner import build_cell, run_cell, scenario_with
from cell.scenario import load
from controllers.sequences import required_jobs, table_for
from controllers.cell_controller import CellConfig, CellController

PARTS = 8                      # the first two parts fill the machines, then steady rounds
ANALYTIC_BELOW_BY_AT_MOST = 0.15   # the element-time estimate leaves out handshakes and scans


def _run(name: str, parts: int, gripper: str | None = None):
    scenario = scenario_with(load(name), parts, None, None)
    if gripper is not None:
        scenario = dataclasses.replace(scenario, gripper=dataclasses.replace(scenario.gripper,
                                                                             kind=gripper))
    cell = build_cell(scenario)
    return cell, run_cell(cell, parts, scenario.run.duration_s)


@pytest.fixture(scope="module")
def two():
    return _run("robot_centred_2mc", PARTS)


@pytest.fixture(scope="module")
def two_double():
    return _run("robot_centred_2mc", PARTS, gripper="double")


@pytest.fixture(scope="module")
def one():
    return _run("robot_centred", PARTS)


def _changes(cell, signal: str) -> list[tuple[float, object]]:
    return [(t, v) for t, n, v in cell.image.changes if n == signal]


@pytest.mark.parametrize("which", ["two", "two_double"])
def test_every_part_is_finished_and_accounted_for(which: str, request) -> None:
    cell, r = request.getfixturevalue(which)
    assert r["parts_completed"] == PARTS
    assert r["parts_released"] == (r["parts_completed"] + r["parts_in_process"]
                                   + r["parts_waiting"] + r["parts_scrapped"])
    assert r["parts_scrapped"] == 0
    assert r["contacts"] == [] and [e for e in r["events"] if e["kind"] == "collision"] == []
    assert contract_problems(r) == []


def test_the_robot_loads_the_machines_in_turn(two) -> None:
    cell, _ = two
    loads = [v for _, v in _changes(cell, "r1.job") if str(v).startswith("load.")]
    assert len(loads) >= PARTS
    assert loads == [("load.mc1", "load.mc2")[k % 2] for k in range(len(loads))]
    unloads = [v for _, v in _changes(cell, "r1.job") if str(v).startswith("unload.")]
    assert unloads == [("unload.mc1", "unload.mc2")[k % 2] for k in range(len(unloads))]
    # Each machine ran its own cycles: its own controller's state log, in the image.
    for mc in ("mc1", "mc2"):
        running = [t for t, v in _changes(cell, f"{mc}.cycle_running") if v is True]
        assert len(running) >= PARTS // 2 - 1
    target = [v for _, v in _changes(cell, f"{cell.scenario.name}.target_machine")]
    assert target[:4] == ["mc2", "mc1", "mc2", "mc1"]


def _jobs_while_machining(cell, machine: str) -> list[int]:
    """For each spindle-running span of `machine`: how many robot jobs started in it."""
    log = _changes(cell, f"{machine}.spindle_running")
    ons = [t for t, v in log if v is True]
    offs = [t for t, v in log if v is False]
    starts = [t for t, _ in _changes(cell, "r1.job")]
    return [sum(a < t < b for t in starts) for a, b in zip(ons, offs)]


def test_the_robot_works_while_a_machine_machines(one, two) -> None:
    """The point of a second machine: the robot serves one while the other machines. With one
    machine the robot waits at the door through every machining cycle."""
    for mc in ("mc1", "mc2"):
        spans = _jobs_while_machining(two[0], mc)
        assert len(spans) >= PARTS // 2 - 1 and all(n >= 2 for n in spans)
    assert set(_jobs_while_machining(one[0], "mc1")) == {0}
    r = two[1]
    assert set(r["utilization"]) == {"r1", "mc1", "cv1", "mc2"}
    for row in r["utilization"].values():
        assert sum(row[k] for k in UTILIZATION_KEYS) == pytest.approx(1.0, abs=1e-3)


def test_two_machines_finish_parts_faster_than_one(one, two) -> None:
    _, r1 = one
    _, r2 = two
    assert r2["cycle_time_s"]["mean"] < 0.9 * r1["cycle_time_s"]["mean"]
    # The robot works more of the time and each machine waits for it longer.
    assert r2["utilization"]["r1"]["busy"] > r1["utilization"]["r1"]["busy"]
    assert r2["utilization"]["mc1"]["busy"] < r1["utilization"]["mc1"]["busy"]


def test_the_double_gripper_swaps_at_each_machine_in_turn(two_double) -> None:
    cell, r = two_double
    jobs = [str(v) for _, v in _changes(cell, "r1.job")]
    unloads = [k for k, j in enumerate(jobs) if j.startswith("unload.")]
    assert len(unloads) >= PARTS - 2
    for n, k in enumerate(unloads):
        mc = ("mc1", "mc2")[n % 2]
        # unload with B, then straight in with the raw part in A: the swap
        assert jobs[k:k + 4] == [f"unload.{mc}", f"unload_retract.{mc}", f"load.{mc}",
                                 f"load_retract.{mc}"]
    # Two machines beat the one-machine double-gripper cell's element-time estimate (14.5 s).
    assert r["cycle_time_s"]["mean"] < _one_machine_double_estimate_s()


def _one_machine_double_estimate_s() -> float:
    from cell.analytic import analytic_cycle
    return analytic_cycle(build_cell(scenario_with(load("robot_centred_double"), 1, None, None)))[0]


@pytest.mark.parametrize("which", ["two", "two_double"])
def test_the_analytic_estimate_is_just_below_the_simulated_cycle(which: str, request) -> None:
    _, r = request.getfixturevalue(which)
    mean, analytic = r["cycle_time_s"]["mean"], r["analytic_cycle_time_s"]
    assert (1.0 - ANALYTIC_BELOW_BY_AT_MOST) * mean < analytic < mean
    b = r["analytic_breakdown_s"]
    assert analytic == pytest.approx(max(b["robot_round_s"], b["machine_round_s"]) / 2)


def test_the_timeline_has_a_lane_per_machine(two) -> None:
    _, r = two
    lanes = {iv["lane"]: iv["role"] for iv in r["timeline"]}
    assert lanes == {"r1": "robot", "mc1": "machine", "mc2": "machine", "cv1": "conveyor",
                     "pal1": "pallet"}


@pytest.mark.parametrize("variant", ["single", "double"])
def test_the_sequences_for_several_machines_are_sound(variant: str) -> None:
    cfg = CellConfig(variant=variant, machines=("mc1", "mc2", "mc3"))
    cell = CellController(cfg)   # the state machine checks its table when it is built
    assert cell.sm.table is not table_for(variant, 1)
    assert "next_machine" in {a for tr in cell.sm.table.transitions for a in tr.actions}
    jobs = required_jobs(variant, 2, ("mc1", "mc2", "mc3"))
    assert {"load.mc3", "unload_retract.mc2", "wait_machine.mc1"} <= set(jobs)
    assert "load" not in jobs
    assert required_jobs(variant, 2) == required_jobs(variant, 2, ("mc1",))


# (case, edit of robot_centred_2mc.toml, words the one error line must contain)
BAD_LAYOUTS = [
    ("machine turned off the axes", (("xyz = [-0.80, 0.0, 0.0]\nyaw_deg = 0.0",
                                      "xyz = [-0.6928, 0.40, 0.0]\nyaw_deg = -30.0"),
                                     ("base_yaw_deg = 30.0", "base_yaw_deg = 0.0")),
     ("machines[1].approach_clearance_m", "inside the robot zone of mc2", "multiple of 90")),
    ("machines overlap", (("xyz = [-0.80, 0.0, 0.0]", "xyz = [-0.40, -0.60, 0.0]"),),
     ("machines[1].xyz", "overlaps machine mc1")),
    ("the same name twice", (('name = "mc2"', 'name = "mc1"'),), ("machines[1].name", "mc1")),
    ("pallet on the conveyor", (('name = "pal1"\nxyz = [0.0, 0.62, 0.0]',
                                 'name = "pal1"\nxyz = [0.62, 0.5, 0.0]'),),
     ("pallet.xyz", "overlaps conveyor cv1")),
    ("pallet on the pedestal", (('name = "pal1"\nxyz = [0.0, 0.62, 0.0]',
                                 'name = "pal1"\nxyz = [0.0, 0.2, 0.0]'),),
     ("pallet.xyz", "overlaps robot r1's pedestal")),
    ("machine on the pedestal", (("xyz = [-0.80, 0.0, 0.0]", "xyz = [-0.35, 0.0, 0.0]"),),
     ("machines[1].xyz", "overlaps robot r1's pedestal")),
    ("machine and machines", (("[pallet]", '[machine]\nname = "mc9"\n\n[pallet]'),),
     ("machine, machines", "not both")),
]


@pytest.mark.parametrize("case,edits,words", BAD_LAYOUTS, ids=[c[0] for c in BAD_LAYOUTS])
def test_a_bad_layout_is_one_line_and_exit_2(case, edits, words, tmp_path, capsys) -> None:
    from cli_helpers import check_edited_scenario
    check_edited_scenario("robot_centred_2mc", edits, words, tmp_path, capsys)


def test_workcell_sequence_shows_a_round_of_the_machines(capsys) -> None:
    from cell.cli import main
    assert main(["sequence", "robot_centred_2mc"]) == 0
    out = capsys.readouterr().out
    assert "cell (single gripper, 2 machines)" in out
    assert "jobs of one steady round of the 2 machines" in out
    for job in ("wait_machine.mc1", "unload.mc1", "load.mc2", "load_retract.mc2"):
        assert f"job {job} " in out
    assert "robot_round_s" in out and "machine_round_s" in out


def test_a_fault_of_the_second_machine_is_alarmed_and_recovered() -> None:
    from cell.scenario.events import EventSpec
    scenario = scenario_with(load("robot_centred_2mc"), 6, None, None)
    fault = EventSpec(t_s=30.0, kind="machine_fault", target="mc2", duration_s=8.0)
    scenario = dataclasses.replace(scenario, events=(fault,))
    cell = build_cell(scenario)
    r = run_cell(cell, 6, scenario.run.duration_s)
    assert r["parts_completed"] == 6 and r["parts_scrapped"] == 0
    assert r["parts_released"] == (r["parts_completed"] + r["parts_in_process"]
                                   + r["parts_waiting"] + r["parts_scrapped"])
    [alarm] = r["faults"]["alarms"]
    assert alarm["name"] == "machine_fault" and alarm["detail"].startswith("mc2:")
    assert alarm["t_on"] == pytest.approx(30.0, abs=0.02)
    assert alarm["t_off"] == pytest.approx(38.0, abs=0.02)
    # mc2's own lamp went red (3) and back; mc1's never did.
    assert 3 in [v for _, v in _changes(cell, "mc2.lamp")]
    assert 3 not in [v for _, v in _changes(cell, "mc1.lamp")]


def test_an_intrusion_stops_the_cell_of_two_machines_and_it_resumes() -> None:
    base = load("safety_intrusion")
    scenario = scenario_with(load("robot_centred_2mc"), 6, None, None)
    scenario = dataclasses.replace(scenario, safety=base.safety, events=base.events)
    r = run_cell(build_cell(scenario), 6, scenario.run.duration_s)
    assert r["parts_completed"] == 6 and r["parts_scrapped"] == 0
    assert r["safety"]["stops"] == 1 and r["safety"]["time_lost_s"]["protective_stop"] > 1.0
    assert r["contacts"] == []


def test_the_recording_has_both_machines(tmp_path) -> None:
    """Read back with Rerun's reader: each machine's state series and signals, both lamps."""
    from cell.recording.geometry import GEOM_KIND
    from cell.recording.paths import geom_entity, signal_entity
    from cell.recording.readback import read_recording
    from cell.sim.plant import LAMP_RGBA
    import cell.recording.session as session
    from cell.runner import run_scenario
    caught = {}
    real = session.finish_recording

    def finish(cell, recorder, report, rrd):
        caught["cell"] = cell
        return real(cell, recorder, report, rrd)

    path = tmp_path / "two.rrd"
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(session, "finish_recording", finish)
        run_scenario("robot_centred_2mc", parts=1, rrd=str(path))
    cell, rec = caught["cell"], read_recording(path)
    for mc in ("mc1", "mc2"):
        changes = _changes(cell, f"{mc}.state")
        _, states = rec.series(f"/state/{mc}", "TextLog:text")
        assert len(changes) > 2 and states[1:] == [v for _, v in changes]
        _, rows = rec.series(signal_entity(f"{mc}.door_closed"), "Scalars:scalars")
        assert len(rows) == len(_changes(cell, f"{mc}.door_closed")) + 1
    m = cell.cmap.model
    r, g, b, a = (int(round(c * 255)) for c in LAMP_RGBA[1])
    green = (r << 24) | (g << 16) | (b << 8) | a
    for mmap in cell.cmap.machines:   # each lamp shows green 0.1 s after it turned green
        lamp = int(mmap.lamp_geom)
        component = {"box": "Boxes3D:colors", "cylinder": "Cylinders3D:colors",
                     "sphere": "Ellipsoids3D:colors"}[GEOM_KIND[int(m.geom_type[lamp])]]
        changes = _changes(cell, f"{mmap.name}.lamp")
        ends = [t for t, _ in changes[1:]] + [cell.sim.t]
        on = [t for (t, v), end in zip(changes, ends) if v == 1 and end - t > 0.2]
        assert on and all(rec.latest_at(geom_entity(m, lamp), component, t + 0.1) == green
                          for t in on)


def test_two_runs_of_the_two_machine_cell_are_identical() -> None:
    """Deterministic (DESIGN.md) with several machines too: reports and signal logs equal."""
    wall = {"wall_time_s", "realtime_factor", "timing_s"}
    out = []
    for _ in range(2):
        scenario = scenario_with(load("robot_centred_2mc"), 0, 30.0, 3)
        cell = build_cell(scenario)
        report = run_cell(cell, 0, 30.0)
        out.append(({k: v for k, v in report.items() if k not in wall}, list(cell.image.changes)))
    (ra, ca), (rb, cb) = out
    assert ra == rb and ca == cb
    assert len(ca) > 100 and {n for _, n, _ in ca} >= {"mc2.door_closed", "r1.in_zone.mc2"}
