"""The speed shortcuts of the speed specification leave the cell's results unchanged.

Shortcuts under test: the machine-internal contact exclusions in the model build
(cell.build.assemble), the robot controller's cached zone / home flags (recomputed only when a
joint moved more than `status_q_tol_rad`), the plant's per-scan work over live parts only, and the
loop's restructuring. Reference: the same 70 s of the default scenario with the shortcuts off (no
exclusions, flags recomputed on every change of the measured joints). Both runs must give the
same part counts and the same events at the same times within one PLC scan. Never on wall time.
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

import cell.build.assemble as assemble
from cell.runner import build_cell, scenario_with
from cell.scenario import load
from cell.trajectory.piecewise import PiecewisePolynomial

SIM_S = 70.0   # covers three completed parts of robot_centred (18.96 s cycle after the first)


def _run(shortcuts: bool, monkeypatch: pytest.MonkeyPatch) -> dict:
    with monkeypatch.context() as mp:
        if not shortcuts:
            mp.setattr(assemble, "_exclude_machine_internal", lambda spec, scenario: None)
        sc = scenario_with(load("robot_centred"), 0, SIM_S, 1)
        cell = build_cell(sc)
    if not shortcuts:
        cell.robot.status_q_tol_rad = 0.0
    machine_contacts = [0]
    m = cell.plant.m
    mc_bodies = {b for b in range(m.nbody) if m.body(b).name.startswith(f"{sc.machine.name}/")}

    def step(model: mujoco.MjModel, data: mujoco.MjData, nstep: int = 1) -> None:
        for _ in range(nstep):
            mujoco.mj_step(model, data)
            if data.ncon:
                bodies = model.geom_bodyid[data.contact.geom[:data.ncon]]
                both = np.isin(bodies, list(mc_bodies)).all(axis=1)
                machine_contacts[0] += int(both.sum())

    if not shortcuts:   # the reference also checks every step for machine-internal contacts
        cell.sim.step_fn = step
    cell.sim.advance(SIM_S)
    return {"counts": cell.plant.ledger.counts(), "events": list(cell.events),
            "nexclude": m.nexclude, "machine_contacts": machine_contacts[0],
            "scan_s": sc.run.scan_s, "qpos": cell.plant.d.qpos.copy()}


@pytest.fixture(scope="module")
def runs() -> dict[str, dict]:
    mp = pytest.MonkeyPatch()
    try:
        return {"fast": _run(True, mp), "ref": _run(False, mp)}
    finally:
        mp.undo()


def test_shortcuts_are_in_effect(runs: dict[str, dict]) -> None:
    assert runs["fast"]["nexclude"] > runs["ref"]["nexclude"]


def test_excluded_pairs_never_touch_in_the_reference(runs: dict[str, dict]) -> None:
    # Exactness of the exclusions: without them, no machine body ever touches another.
    assert runs["ref"]["machine_contacts"] == 0


def test_same_part_counts(runs: dict[str, dict]) -> None:
    assert runs["fast"]["counts"] == runs["ref"]["counts"]
    assert runs["ref"]["counts"]["parts_completed"] >= 2


def test_same_events_within_one_scan(runs: dict[str, dict]) -> None:
    fast, ref = runs["fast"]["events"], runs["ref"]["events"]
    assert [(e["kind"], e["detail"]) for e in fast] == [(e["kind"], e["detail"]) for e in ref]
    dt = np.array([e["t"] for e in fast]) - np.array([e["t"] for e in ref])
    assert np.all(np.abs(dt) <= runs["ref"]["scan_s"] + 1e-9)


def test_same_final_state(runs: dict[str, dict]) -> None:
    # Excluding contact tests that find nothing leaves the dynamics unchanged to rounding.
    assert np.allclose(runs["fast"]["qpos"], runs["ref"]["qpos"], atol=1e-6)


@pytest.mark.parametrize("degree", [0, 1, 3, 5])
@pytest.mark.parametrize("tau", [0.0, 0.37, 1.6])
def test_piecewise_powers_are_monomial_derivatives(degree: int, tau: float) -> None:
    """The run-time basis rows equal d^i/dt^i tau^j (closed form: j!/(j-i)! tau^(j-i))."""
    pp = PiecewisePolynomial(np.array([0.0, 2.0]), np.zeros((1, degree + 1, 1)))
    got = pp._powers(tau)
    want = np.zeros((3, degree + 1))
    for j in range(degree + 1):
        want[0, j] = tau ** j
        want[1, j] = j * tau ** (j - 1) if j >= 1 else 0.0
        want[2, j] = j * (j - 1) * tau ** (j - 2) if j >= 2 else 0.0
    assert np.allclose(got, want, rtol=1e-14, atol=0.0)


def test_replay_step_wrapper_reproduces_the_loop() -> None:
    """bench/run.py's replay: mj_step on a copy of each state reaches the loop's own states."""
    sc = scenario_with(load("robot_centred"), 0, 2.0, 1)
    plain, shadowed = build_cell(sc), build_cell(sc)
    shadow = mujoco.MjData(shadowed.plant.m)

    def step(model: mujoco.MjModel, data: mujoco.MjData, nstep: int = 1) -> None:
        mujoco.mj_copyData(shadow, model, data)
        mujoco.mj_step(model, shadow, nstep=nstep)
        mujoco.mj_step(model, data, nstep=nstep)

    shadowed.sim.step_fn = step
    plain.sim.advance(2.0)
    shadowed.sim.advance(2.0)
    assert np.array_equal(plain.plant.d.qpos, shadowed.plant.d.qpos)
    assert np.array_equal(shadow.qpos, shadowed.plant.d.qpos)
