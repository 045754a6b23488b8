"""The one-tree twin (cell.sim.twin): MuJoCo stepping a machine's spindle alone moves it as the
whole cell's mj_step does (to rounding), which is what lets the loop coast the cell through a
spindle's run-up and run-down (cell.sim.quiescence)."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from cell.runner import build_cell, scenario_with
from cell.scenario import load
from cell.sim.plant import SPINDLE_RUNNING_RAD_S
from cell.sim.twin import TreeTwin


def _cell(name: str = "robot_centred", t: float = 3.0):
    cell = build_cell(scenario_with(load(name), 0, 60.0, 1))
    cell.sim.advance(t)   # the robot on its way to the first pick: the rest of the cell moves
    return cell


def _tree(m: mujoco.MjModel, act: int) -> int:
    return int(m.dof_treeid[m.jnt_dofadr[m.actuator_trnid[act, 0]]])


def test_every_spindle_has_a_twin_and_nothing_else_does() -> None:
    for name in ("robot_centred", "robot_centred_2mc"):
        cell = _cell(name, 0.0)
        m = cell.plant.m
        spindles = {_tree(m, mm.spindle_act) for mm in cell.cmap.machines}
        twins = {t for t in range(m.ntree) if TreeTwin.of(m, t) is not None}
        # The robot (a chain), the door and the clamp (on joint limits), the parts (free
        # joints, contacts) have none.
        assert twins == spindles and len(spindles) == len(cell.cmap.machines)


@pytest.mark.parametrize("w_cmd", [837.8, 0.0])
def test_the_twin_moves_the_spindle_as_the_cell_does(w_cmd: float) -> None:
    """Side by side from the same state for 1.5 s (a run-up to 8000 rpm, or a run-down from
    it), the whole cell stepped by mj_step and a copy of it whose spindle only the twin steps:
    the same speed, angle, acceleration and speed sensor to 1e-12, and the speed switch
    (SPINDLE_RUNNING_RAD_S) flips at the same step."""
    cell = _cell()
    m, d = cell.plant.m, cell.plant.d
    act = cell.cmap.machines[0].spindle_act
    tw = TreeTwin.of(m, _tree(m, act))
    sensor = cell.cmap.machines[0].spindle_vel_adr
    if w_cmd == 0.0:   # run it up first
        d.ctrl[act] = 837.8
        mujoco.mj_step(m, d, nstep=1500)
    big, mirror = mujoco.MjData(m), mujoco.MjData(m)
    mujoco.mj_copyData(big, m, d)
    mujoco.mj_copyData(mirror, m, d)
    big.ctrl[act] = mirror.ctrl[act] = w_cmd
    flips = {}
    for i in range(750):
        mujoco.mj_step(m, big)
        tw.step(mirror, 1)
        for key, data in (("cell", big), ("twin", mirror)):
            on = abs(data.sensordata[sensor]) > SPINDLE_RUNNING_RAD_S
            if on != (w_cmd == 0.0) and key not in flips:
                flips[key] = i
        scale = max(1.0, abs(big.qvel[tw.dof]))
        assert abs(mirror.qvel[tw.dof] - big.qvel[tw.dof]) <= 1e-12 * scale
        angle = max(1.0, abs(big.qpos[tw.qadr]))
        assert abs(mirror.qpos[tw.qadr] - big.qpos[tw.qadr]) <= 1e-12 * angle
        acc = max(1.0, abs(big.qacc[tw.dof]))
        assert abs(mirror.qacc[tw.dof] - big.qacc[tw.dof]) <= 1e-10 * acc
        assert abs(mirror.sensordata[sensor] - big.sensordata[sensor]) <= 1e-12 * scale
    assert flips["cell"] == flips["twin"]
    assert abs(big.qvel[tw.dof] - w_cmd) < 1.0   # it got there (tau about 0.12 s)


def test_the_twin_leaves_the_rest_of_the_cell_alone() -> None:
    cell = _cell()
    m, d = cell.plant.m, cell.plant.d
    tw = TreeTwin.of(m, _tree(m, cell.cmap.machines[0].spindle_act))
    d.ctrl[tw.acts] = 837.8
    before = d.qpos.copy(), d.qvel.copy()
    tw.step(d, 20)
    changed_q = np.flatnonzero(d.qpos != before[0])
    changed_v = np.flatnonzero(d.qvel != before[1])
    assert set(changed_q) <= {tw.qadr} and set(changed_v) <= {tw.dof}
    assert d.qvel[tw.dof] > 0.0


def test_coasting_with_the_twin_keeps_every_event_on_its_scan() -> None:
    """The default cell over 65 s: the twin coasts the spindle's run-ups and run-downs (the robot
    waits at the machine), about a tenth of the time more than holding the spindle's speed,
    with the same events at the same scans as the run without coasting at all."""
    import dataclasses
    out = {}
    for mode in ("twin", "no twin", "no coasting"):
        sc = scenario_with(load("robot_centred"), 0, 65.0, 1)
        if mode == "no coasting":
            sc = dataclasses.replace(sc, run=dataclasses.replace(sc.run, skip_quiescent=False))
        cell = build_cell(sc)
        if mode == "no twin":
            cell.sim.quiet.use_twins = False
        cell.sim.advance(65.0)
        q = cell.sim.quiet
        out[mode] = ([(e["kind"], e["detail"]) for e in cell.events],
                     np.array([e["t"] for e in cell.events]), q.skipped_s if q else 0.0)
    twin, plain, ref = out["twin"], out["no twin"], out["no coasting"]
    assert twin[0] == plain[0] == ref[0]
    assert np.all(np.abs(twin[1] - ref[1]) <= 0.010 + 1e-9)
    assert twin[2] > plain[2] + 0.08 * 65.0
