"""The three fault scenarios run in MuJoCo: alarm at the right time, recovery, parts accounted.

scenarios/fault_dropped_part.toml (gripper air loss while carrying), fault_machine.toml (machine
fault during a cycle) and fault_stuck_sensor.toml (photo-eye stuck on) each run once (module
fixture) for the scenario's few parts; robot_centred.toml with a conveyor jam runs to the first
part only. Times are checked against the scenario's event times and
the run's own signal log; the physics is read from MjData by a per-scan hook: joint speeds of the
robot after the protective stop, the height of the dropped part.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pytest

from cell.runner import Cell, build_cell, run_cell
from cell.scenario import load
from cell.scenario.events import EventSpec
from controllers.fault_config import FaultConfig

SCAN_S = 0.010  # run.scan_s of the scenarios
TOL_S = 3 * SCAN_S  # detection latency: sampled at the next scan, then one controller scan
STILL_RAD_S = 0.01  # a joint slower than this stands still (0.6 deg/s)
SERVO_SETTLE_S = 0.2  # position servo settling after the path rate reached zero (arm6 gains)


@dataclass
class Run:
    cell: Cell
    report: dict[str, Any]
    t: list[float] = field(default_factory=list)
    qd_max: list[float] = field(default_factory=list)
    dropped_z: list[tuple[float, float]] = field(default_factory=list)
    first_part: list[np.ndarray] = field(default_factory=list)

    def changes(self, name: str) -> list[tuple[float, Any]]:
        return [(t, v) for t, n, v in self.cell.image.changes if n == name]

    def settled(self, name: str) -> list[tuple[float, Any]]:
        """The value each scan ended with (what the robot, scanned last, read), on change:
        the safety controller writes r1.stop every scan before the cell controller does."""
        last: dict[float, Any] = {}
        for t, v in self.changes(name):
            last[t] = v
        out: list[tuple[float, Any]] = []
        for t, v in last.items():
            if not out or out[-1][1] != v:
                out.append((t, v))
        return out

    def alarm(self, name: str) -> dict[str, Any]:
        (a,) = [a for a in self.report["faults"]["alarms"] if a["name"] == name]
        return a

    def states(self) -> list[tuple[float, Any]]:
        return self.changes(f"{self.cell.scenario.name}.state")


def _run(name: str, events: tuple[EventSpec, ...] | None = None,
         duration_s: float | None = None) -> Run:
    sc = load(name)
    if events is not None:
        sc = dataclasses.replace(sc, events=events)
    if duration_s is not None:
        sc = dataclasses.replace(sc, run=dataclasses.replace(sc.run, parts=0,
                                                              duration_s=duration_s))
    cell = build_cell(sc)
    run = Run(cell, {})
    d, dof = cell.plant.d, cell.cmap.robot_dof
    ledger, bodies = cell.plant.ledger, cell.cmap.part_bodies

    def hook(t: float) -> None:
        run.t.append(t)
        run.qd_max.append(float(np.max(np.abs(d.qvel[dof]))))
        for p in ledger.parts:
            if p.where == "dropped":
                run.dropped_z.append((t, float(d.xpos[bodies[p.body], 2])))
        if ledger.parts:
            run.first_part.append(d.xpos[bodies[ledger.parts[0].body]].copy())

    cell.sim.on_scan = hook
    run.report = run_cell(cell, sc.run.parts, sc.run.duration_s)
    return run


@pytest.fixture(scope="module")
def runs() -> dict[str, Run]:
    return {n: _run(n) for n in ("fault_dropped_part", "fault_machine", "fault_stuck_sensor")}


@pytest.mark.parametrize("name", ["fault_dropped_part", "fault_machine", "fault_stuck_sensor"])
def test_every_part_is_accounted_for_and_the_robot_touches_nothing(runs: dict[str, Run],
                                                                   name: str) -> None:
    r = runs[name].report
    assert r["parts_completed"] == load(name).run.parts
    assert r["parts_released"] == (r["parts_completed"] + r["parts_in_process"]
                                   + r["parts_waiting"] + r["parts_scrapped"])
    assert r["contacts"] == []
    assert r["faults"]["failures"] == 1
    assert r["faults"]["mtbf_s"] is not None and r["faults"]["mttr_s"] is not None


def test_a_dropped_part_stops_the_robot_is_scrapped_and_the_cell_goes_on(
        runs: dict[str, Run]) -> None:
    run = runs["fault_dropped_part"]
    event = load("fault_dropped_part").events[0]
    a = run.alarm("part_dropped")
    assert event.t_s <= a["t_on"] <= event.t_s + TOL_S
    # physics dropped it: the released part fell before it was taken out as scrap
    z = [h for _, h in run.dropped_z]
    assert z[0] - min(z) > 0.05
    (scrap,) = run.report["scrapped"]
    assert "dropped in transfer" in scrap["reason"] and "air loss" in scrap["reason"]
    # protective stop: standing still within the braking ramp plus servo settling, until reset
    stop_on = [t for t, v in run.settled("r1.stop") if v]
    stop_off = [t for t, v in run.settled("r1.stop") if not v]
    assert stop_on[0] == pytest.approx(a["t_on"], abs=TOL_S)
    t_still = stop_on[0] + run.cell.robot.braking_time_s + SERVO_SETTLE_S
    t = np.array(run.t)
    held = (t >= t_still) & (t < stop_off[0])
    assert held.sum() > 100 and max(np.array(run.qd_max)[held]) < STILL_RAD_S
    (reset,) = [e for e in load("fault_dropped_part").events if e.kind == "reset"]
    assert reset.t_s <= stop_off[0] <= reset.t_s + TOL_S  # the operator's reset, not before
    # recovery: finish the move, open, back out of the machine, home, then the next part
    after = [s for t_s, s in run.states() if t_s >= a["t_on"]]
    assert after[:6] == ["drop_stopped", "drop_resuming", "drop_opening", "drop_retracting",
                         "drop_homing", "picking"]
    done = [p for p in run.cell.plant.ledger.parts if p.completed_s is not None]
    assert all(p.completed_s > a["t_off"] for p in done) and scrap["part"] not in {
        p.id for p in done}
    assert run.report["faults"]["parts_dropped"] == 1


def test_a_machine_fault_stops_the_machine_and_the_cell_waits(runs: dict[str, Run]) -> None:
    run = runs["fault_machine"]
    event = load("fault_machine").events[0]
    a = run.alarm("machine_fault")
    t_end = event.t_s + event.duration_s
    assert event.t_s <= a["t_on"] <= event.t_s + TOL_S
    assert t_end <= a["t_off"] <= t_end + TOL_S
    lamp = run.changes("mc1.lamp")
    assert any(v == 3 and abs(t - a["t_on"]) <= TOL_S for t, v in lamp)
    spindle = [(t, v) for t, v in run.changes("mc1.spindle_running") if a["t_on"] < t < a["t_off"]]
    assert spindle and spindle[-1][1] is False  # ran down and stayed off
    # the robot is idle in front of the door: no job starts during the fault
    assert [t for t, _ in run.changes("r1.job") if a["t_on"] < t < a["t_off"]] == []
    # the interrupted cycle runs again once the fault clears
    machining = [t for t, v in run.changes("mc1.state") if v == "machining" and t > a["t_off"]]
    assert machining and machining[0] - a["t_off"] < 3.0
    lost = run.report["faults"]["time_lost_s"]
    assert lost == pytest.approx(event.duration_s, abs=TOL_S)


def test_a_stuck_photo_eye_is_caught_and_no_phantom_part_is_grasped(runs: dict[str, Run]) -> None:
    run = runs["fault_stuck_sensor"]
    event = load("fault_stuck_sensor").events[0]
    t_end = event.t_s + event.duration_s
    a = run.alarm("pick_eye_stuck")
    t_retract = next(t for t, v in run.changes("r1.job") if v == "pick_retract")
    t_lifted = next(t for t, v in run.changes("r1.done") if v and t > t_retract + SCAN_S)
    debounce = FaultConfig().debounce_s
    assert t_lifted + debounce - SCAN_S <= a["t_on"] <= t_lifted + debounce + TOL_S
    assert t_end <= a["t_off"] <= t_end + TOL_S
    # back at the pick during the fault: it waits at the plausibility interlock, grasps nothing
    waiting = run.changes(f"{run.cell.scenario.name}.waiting_for")
    t_back = next(t for t, v in waiting if v == "pick_plausible")
    assert t_back < t_end
    closes = [t for t, v in run.changes("r1.gA.close") if v and t_back <= t <= t_end]
    assert closes == []
    waits = run.report["interlock_waits_s"]["pick_plausible"]
    assert waits == pytest.approx(t_end - t_back, abs=TOL_S)
    assert run.report["parts_scrapped"] == 0


def test_a_jammed_belt_holds_the_parts_and_the_photo_eye_wait_times_out() -> None:
    jam = EventSpec(t_s=1.0, kind="conveyor_jam", target="cv1", duration_s=35.0)
    run = _run("robot_centred", (jam,), duration_s=41.0)
    t_end = jam.t_s + jam.duration_s
    a = run.alarm("raw_part_present_timeout")
    waiting = run.changes("robot_centred.waiting_for")
    t_wait = next(t for t, v in waiting if v == "raw_part_present")
    timeout = FaultConfig().timeout_s("raw_part_present")
    assert timeout is not None and t_wait + timeout <= a["t_on"] <= t_wait + timeout + TOL_S
    # the belt was commanded on all along; the part on it did not move while jammed
    assert [v for t, v in run.changes("cv1.run") if jam.t_s < t < t_end] == []
    t = np.array(run.t[-len(run.first_part):])
    xy = np.array(run.first_part)[:, :2]
    held = (t > jam.t_s + 0.5) & (t < t_end)
    assert np.max(np.linalg.norm(xy[held] - xy[held][0], axis=1)) < 0.005
    # unjammed: the part reaches the eye, the alarm clears, the robot picks it
    eye = [t for t, v in run.changes("cv1.part_present") if v]
    assert eye and eye[0] > t_end and a["t_off"] == pytest.approx(eye[0], abs=TOL_S)
    assert any(v == "pick" for t, v in run.changes("r1.job") if t >= eye[0])
