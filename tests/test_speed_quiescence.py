"""Skipping quiescent physics (cell.sim.quiescence) leaves the cell's results unchanged.

Reference: the same 65 s of the default scenario (three completed parts) with `run.skip_quiescent`
off, every physics step taken. Both runs must give the same part counts, the same events (kind,
detail) at the same times within one PLC scan and the same part completion times within one scan,
and the skipping run must actually have coasted. Never on wall time.
"""

from __future__ import annotations

import dataclasses

import mujoco
import numpy as np
import pytest

from cell.runner import build_cell, scenario_with
from cell.scenario import load

SIM_S = 65.0   # robot_centred completes parts at ~23.6, 42.6 and 61.5 s


def _run(skip: bool) -> dict:
    sc = scenario_with(load("robot_centred"), 0, SIM_S, 1)
    sc = dataclasses.replace(sc, run=dataclasses.replace(sc.run, skip_quiescent=skip))
    cell = build_cell(sc)
    cell.sim.advance(SIM_S)
    q = cell.sim.quiet
    return {"counts": cell.plant.ledger.counts(), "events": list(cell.events),
            "completed": [p.completed_s for p in cell.plant.ledger.parts if p.completed_s],
            "skipped_s": q.skipped_s if q is not None else 0.0, "scan_s": sc.run.scan_s,
            "steps": cell.sim.steps, "t": cell.sim.t, "has_quiet": q is not None}


@pytest.fixture(scope="module")
def runs() -> dict[str, dict]:
    return {"skip": _run(True), "ref": _run(False)}


def test_default_is_on_and_it_coasts(runs: dict[str, dict]) -> None:
    assert load("robot_centred").run.skip_quiescent
    assert runs["skip"]["has_quiet"] and not runs["ref"]["has_quiet"]
    assert runs["skip"]["skipped_s"] > 5.0   # the robot waits ~9 s per cycle at the machine


def test_same_clock(runs: dict[str, dict]) -> None:
    assert runs["skip"]["steps"] == runs["ref"]["steps"]
    assert runs["skip"]["t"] == runs["ref"]["t"]   # the same timestep additions as mj_step


def test_same_part_counts(runs: dict[str, dict]) -> None:
    assert runs["skip"]["counts"] == runs["ref"]["counts"]
    assert runs["ref"]["counts"]["parts_completed"] >= 3


def test_same_events_within_one_scan(runs: dict[str, dict]) -> None:
    fast, ref = runs["skip"]["events"], runs["ref"]["events"]
    assert [(e["kind"], e["detail"]) for e in fast] == [(e["kind"], e["detail"]) for e in ref]
    dt = np.array([e["t"] for e in fast]) - np.array([e["t"] for e in ref])
    assert np.all(np.abs(dt) <= runs["ref"]["scan_s"] + 1e-9)
    assert not any(e["kind"] in ("collision", "part_scrapped") for e in fast)


def test_same_cycle_times_within_one_scan(runs: dict[str, dict]) -> None:
    fast, ref = np.diff(runs["skip"]["completed"]), np.diff(runs["ref"]["completed"])
    assert len(fast) == len(ref) >= 2
    assert np.all(np.abs(fast - ref) <= runs["ref"]["scan_s"] + 1e-9)


@pytest.mark.parametrize("twins", [True, False])
def test_coast_clock_matches_mj_step(twins: bool) -> None:
    """Coasting k steps adds the timestep as mj_step does; the spindle (turning at 80 rad/s, its
    servo commanding 0) runs down as mj_step runs it, stepped alone by its twin, or without the
    twin turns on by qvel * k * dt."""
    cell = build_cell(scenario_with(load("robot_centred"), 0, 1.0, 1))
    q, d, m = cell.sim.quiet, cell.plant.d, cell.plant.m
    q.use_twins = twins
    d.qvel[q._sp_dof] = 80.0
    ref = mujoco.MjData(m)
    mujoco.mj_copyData(ref, m, d)
    mujoco.mj_step(m, ref, nstep=7)
    a0 = float(d.qpos[q._sp_qadr])
    q.coast(7)
    q.flush()   # the twins' trees move when the state is next read
    assert d.time == ref.time
    if twins:
        assert d.qpos[q._sp_qadr] == pytest.approx(ref.qpos[q._sp_qadr], rel=1e-12)
        assert d.qvel[q._sp_dof] == pytest.approx(ref.qvel[q._sp_dof], rel=1e-12)
        assert d.qvel[q._sp_dof] < 80.0   # it ran down
    else:
        assert d.qpos[q._sp_qadr] == pytest.approx(a0 + 80.0 * 7 * m.opt.timestep, rel=1e-12)
    assert q.skipped_steps == 7


def test_spindle_gap_bound_holds_in_the_simulation() -> None:
    """Where the spindle's |w'| first drops under `spindle_acc_tol` on a spin-up, the speed still
    to gain (measured by running the physics on to steady state) is the stated gap, to 10 %."""
    from cell.sim.quiescence import SPINDLE_GAP_RAD_S
    cell = build_cell(scenario_with(load("robot_centred"), 0, 1.0, 1))
    q, m = cell.sim.quiet, cell.plant.m
    d = mujoco.MjData(m)
    mujoco.mj_copyData(d, m, cell.plant.d)
    act = cell.plant.cmap.machines[0].spindle_act
    d.ctrl[act] = m.actuator_ctrlrange[act, 1]
    w_at = None
    for _ in range(int(5.0 / m.opt.timestep)):
        mujoco.mj_step(m, d)
        if w_at is None and d.time > 0.1 and abs(d.qacc[q._sp_dof]) < q.spindle_acc_tol:
            w_at = float(d.qvel[q._sp_dof])
    w_end = float(d.qvel[q._sp_dof])
    assert w_at is not None and abs(d.qacc[q._sp_dof]) < 1e-6   # settled by the end
    assert abs(w_end - w_at) == pytest.approx(SPINDLE_GAP_RAD_S, rel=0.1)
    assert q.spindle_acc_tol > q.acc_tol * 100   # the spindle coasts long before |w'| < acc_tol


def test_spindle_tolerance_adds_coasting_with_the_same_events(runs: dict[str, dict]) -> None:
    """Without the spindle's twin (cell.sim.twin), the spindle coasts held at its speed once within
    the gap of it: coasting only once it is steady to acc_tol coasts less, and gives the same
    events at the same scans; the twin, stepping the spindle alone through its run-ups and
    run-downs, coasts more than either, with the same events at the same scans."""
    skipped, events = {}, {}
    for rule in ("strict", "gap"):
        cell = build_cell(scenario_with(load("robot_centred"), 0, SIM_S, 1))
        q = cell.sim.quiet
        q.use_twins = False
        if rule == "strict":
            q.spindle_acc_tol = q.acc_tol
        cell.sim.advance(SIM_S)
        skipped[rule] = q.skipped_s
        events[rule] = [(e["t"], e["kind"], e["detail"]) for e in cell.events]
    assert skipped["gap"] > skipped["strict"] + 1.0   # about 0.7 s more per spin-up
    assert runs["skip"]["skipped_s"] > skipped["gap"] + 3.0   # the run-ups and run-downs too
    assert events["strict"] == events["gap"] == [(e["t"], e["kind"], e["detail"])
                                                 for e in runs["skip"]["events"]]


@pytest.mark.parametrize("name, sim_s", [("fault_machine", 60.0), ("safety_intrusion", 40.0),
                                         ("robot_centred_double", 120.0)])
def test_skipping_keeps_events_in_fault_and_safety_cells(name: str, sim_s: float) -> None:
    """A machine fault (the spindle stops and restarts), an intrusion (stop, reset) and the double
    gripper (coasting with a part held): the same events within one scan with and without
    coasting."""
    out = {}
    for skip in (True, False):
        sc = scenario_with(load(name), 0, sim_s, 1)
        sc = dataclasses.replace(sc, run=dataclasses.replace(sc.run, skip_quiescent=skip))
        cell = build_cell(sc)
        cell.sim.advance(sim_s)
        out[skip] = (list(cell.events), cell.plant.ledger.counts(),
                     cell.sim.quiet.skipped_s if cell.sim.quiet else 0.0)
    (ev_s, counts_s, skipped), (ev_r, counts_r, _) = out[True], out[False]
    assert skipped > 1.0
    assert counts_s == counts_r
    assert [(e["kind"], e["detail"]) for e in ev_s] == [(e["kind"], e["detail"]) for e in ev_r]
    dt = np.array([e["t"] for e in ev_s]) - np.array([e["t"] for e in ev_r])
    assert np.all(np.abs(dt) <= sc.run.scan_s + 1e-9)


def test_the_double_gripper_coasts_while_it_holds_a_part_at_the_machine() -> None:
    """A raw part held in gripper A turns slowly in the grip for seconds after the arm stops; below
    HELD_SPIN_TOL_RAD_S it counts as still, so the wait at the machine coasts (it never did)."""
    from cell.sim.quiescence import HELD_SPIN_TOL_RAD_S
    cell = build_cell(scenario_with(load("robot_centred_double"), 0, 120.0, 1))
    q, plant = cell.sim.quiet, cell.plant
    held_coasted, last = [0.0], [0.0]
    spins = []

    def watch(t: float) -> None:
        part = plant.grippers["r1.gA"].held
        if q.skipped_s > last[0] and part is not None:
            held_coasted[0] += q.skipped_s - last[0]
            dof = int(cell.cmap.part_dof[part.body])
            spins.append(float(np.abs(plant.d.qvel[dof + 3:dof + 6]).max()))
        last[0] = q.skipped_s

    cell.sim.on_scan = watch
    cell.sim.advance(120.0)
    assert held_coasted[0] > 1.0
    assert max(spins) < HELD_SPIN_TOL_RAD_S          # only below the tolerance
    assert max(spins) > q.vel_tol                     # ... and above the plain one: the new rule
