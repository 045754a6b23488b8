"""A cell that halts on an alarm no event resets: the report's `halt` says when and why, and the
halted time coasts (the loop's counter) with the same events as without coasting.

The halting cells are ready scenarios with one key changed (written to tmp_path): the robot's
job timeout cut to 1 s, which a placing move overruns (alarm `robot_fault`), and the machine
fault of fault_machine.toml lasting past the end of the run (alarm `machine_fault`). The time
and reason are checked against the run's own alarm events and the alarm list of `faults`.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import pytest

from cell.halt import halt_of
from cell.runner import build_cell, make_report, run_scenario
from cell.scenario import load
from cell.scenario.loader import SCENARIOS_DIR
from controllers.alarms import AlarmRecord

RUN_S = 40.0


def _variant(tmp_path: Path, base: str, old: str, new: str) -> str:
    text = (SCENARIOS_DIR / f"{base}.toml").read_text()
    assert old in text, old
    path = tmp_path / f"{base}_halts.toml"
    path.write_text(text.replace(old, new, 1))
    return str(path)


HALTS = {
    "job_timeout": ("robot_centred", "[robot]\n", "[robot]\njob_timeout_s = 1.0\n", "robot_fault"),
    "machine_fault": ("fault_machine", "duration_s = 8.0", "duration_s = 1000.0", "machine_fault"),
}


@pytest.mark.parametrize("case", sorted(HALTS))
def test_a_halted_cell_says_when_and_why(case: str, tmp_path: Path) -> None:
    base, old, new, alarm = HALTS[case]
    report = run_scenario(_variant(tmp_path, base, old, new), duration_s=RUN_S, parts=0)
    halt = report["halt"]
    raised = [e["t"] for e in report["events"]
              if e["kind"] == "alarm" and e["detail"] == f"{alarm} raised"]
    assert halt["halted"] is True and len(raised) == 1
    assert halt["t_s"] == pytest.approx(raised[0], abs=1e-6)
    (record,) = [a for a in report["faults"]["alarms"] if a["name"] == alarm]
    assert record["t_off"] is None
    assert halt["reason"] == f"{alarm}: {record['detail']}"


def test_a_producing_cell_is_not_halted() -> None:
    report = run_scenario("robot_centred", parts=2)
    assert report["parts_completed"] == 2
    assert report["halt"] == {"halted": False, "t_s": None, "reason": None}


def test_an_alarm_before_the_last_finished_part_is_no_halt() -> None:
    old = AlarmRecord("pick_eye_stuck", 5.0, "photo-eye on")
    new = AlarmRecord("robot_fault", 30.0, "timeout")
    assert halt_of([old], last_finished_s=12.0)["halted"] is False
    assert halt_of([old, new], last_finished_s=12.0) == {
        "halted": True, "t_s": 30.0, "reason": "robot_fault: timeout"}
    assert halt_of([new, old], last_finished_s=None)["t_s"] == 5.0


def _run_halting(path: str, skip: bool, t_split_s: float) -> tuple[dict, float, float]:
    """The job-timeout halt run to RUN_S in the runner's 1 s chunks: its report, and the time
    coasted before and after `t_split_s` (the loop's own counter, s)."""
    scenario = load(path)
    scenario = dataclasses.replace(scenario, run=dataclasses.replace(
        scenario.run, duration_s=RUN_S, parts=0, skip_quiescent=skip))
    cell = build_cell(scenario)
    sim = cell.sim
    while sim.t < t_split_s - 1e-9:
        sim.advance(min(t_split_s, sim.t + 1.0))
    before = sim.quiet.skipped_s if skip else 0.0
    while sim.t < RUN_S - 1e-9:
        sim.advance(min(RUN_S, sim.t + 1.0))
    after = (sim.quiet.skipped_s if skip else 0.0) - before
    return make_report(cell, 0.0), before, after


def test_a_halt_coasts_with_the_same_events(tmp_path: Path) -> None:
    base, old, new, _ = HALTS["job_timeout"]
    path = _variant(tmp_path, base, old, new)
    plain, _, _ = _run_halting(path, skip=False, t_split_s=RUN_S)
    t_halt = plain["halt"]["t_s"]
    report, _, coasted = _run_halting(path, skip=True, t_split_s=math.ceil(t_halt))
    assert report["events"] == plain["events"] and report["halt"] == plain["halt"]
    halted_s = RUN_S - math.ceil(t_halt)
    assert report["sim_time_s"] == pytest.approx(RUN_S) and coasted > 0.95 * halted_s
