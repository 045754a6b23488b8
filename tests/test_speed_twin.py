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


def test_the_machines_trees_have_twins_and_nothing_else() -> None:
    for name in ("robot_centred", "robot_centred_2mc"):
        cell = _cell(name, 0.0)
        m = cell.plant.m
        machine = {_tree(m, act) for mm in cell.cmap.machines
                   for act in (mm.spindle_act, mm.door_act, mm.clamp_act)}
        twins = {t: TreeTwin.of(m, t) for t in range(m.ntree)}
        # The robot (a chain of bodies) and the parts (free joints) have none.
        assert {t for t, tw in twins.items() if tw is not None} == machine
        assert len(machine) == 3 * len(cell.cmap.machines)
        for mm in cell.cmap.machines:
            assert not twins[_tree(m, mm.spindle_act)].slide
            assert twins[_tree(m, mm.door_act)].slide and twins[_tree(m, mm.clamp_act)].slide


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


def test_the_twin_moves_the_door_as_the_cell_does() -> None:
    """The door (a slide on joint limits, gravity compensated, a force-limited position servo)
    closing from open and coming to rest on its lower limit: the same position, speed and
    geom pose as in the whole cell to 1e-10 m."""
    cell = _cell()
    m, d = cell.plant.m, cell.plant.d
    mm = cell.cmap.machines[0]
    tw = TreeTwin.of(m, _tree(m, mm.door_act))
    big, mirror = mujoco.MjData(m), mujoco.MjData(m)
    mujoco.mj_copyData(big, m, d)
    assert big.qpos[tw.qadr] == pytest.approx(m.jnt_range[m.actuator_trnid[mm.door_act, 0], 1])
    big.ctrl[mm.door_act] = m.actuator_ctrlrange[mm.door_act, 0]   # close
    mujoco.mj_copyData(mirror, m, big)
    for _ in range(1500):
        mujoco.mj_step(m, big)
        tw.step(mirror, 1)
        assert abs(mirror.qpos[tw.qadr] - big.qpos[tw.qadr]) <= 1e-10
        assert abs(mirror.qvel[tw.dof] - big.qvel[tw.dof]) <= 1e-9
        assert np.abs(mirror.geom_xpos[tw.geoms] - big.geom_xpos[tw.geoms]).max() <= 1e-10
    assert abs(big.qpos[tw.qadr]) < 1e-3   # closed, on its limit


def _arm_in_the_doorway(cell) -> None:
    """The robot put (and held) at the fixture, its arm through the open door."""
    m, d = cell.plant.m, cell.plant.d
    q = cell.robot.planner.joint_target("mc_fixture.mc1@gA", "gA", cell.plant.robot_q())
    adr = cell.cmap.robot_qpos
    d.qpos[adr] = q
    d.qvel[:] = 0.0
    d.ctrl[cell.cmap.robot_act] = q
    mujoco.mj_forward(m, d)
    mujoco.mj_step(m, d, nstep=250)   # settle, the door still open


def test_a_door_closing_on_the_arm_is_not_coasted_through_it() -> None:
    """The door closing onto the robot's arm (held still in the doorway): stepped by its twin
    while clear of everything by more than its travel over the period, by the whole cell's
    physics once it is not; it stops on the arm where the whole cell's physics alone stops it,
    and never passes it."""
    cell = _cell()
    m, d = cell.plant.m, cell.plant.d
    mm = cell.cmap.machines[0]
    _arm_in_the_doorway(cell)
    tw = TreeTwin.of(m, _tree(m, mm.door_act))
    d.ctrl[mm.door_act] = m.actuator_ctrlrange[mm.door_act, 0]   # close
    ref, mixed = mujoco.MjData(m), mujoco.MjData(m)
    mujoco.mj_copyData(ref, m, d)
    mujoco.mj_copyData(mixed, m, d)
    mujoco.mj_step(m, ref, nstep=750)
    twin_periods = 0
    for _ in range(150):   # 5-step periods (a 10 ms scan)
        if tw.clear_by(m, mixed, tw.travel(mixed, 5)):
            tw.step(mixed, 5)
            twin_periods += 1
        else:
            mujoco.mj_step(m, mixed, nstep=5)
    door = m.geom("mc1/door").id
    robot = set(int(b) for b in cell.cmap.robot_bodies)
    touching = [c for c in ref.contact[:ref.ncon]
                if door in (c.geom1, c.geom2) and
                int(m.geom_bodyid[c.geom2 if c.geom1 == door else c.geom1]) in robot]
    assert touching, "the door should close onto the arm in this set-up"
    assert ref.qpos[tw.qadr] > 0.05                       # held open by the arm
    assert twin_periods > 10                             # it coasted down until near the arm
    assert mixed.qpos[tw.qadr] == pytest.approx(ref.qpos[tw.qadr], abs=2e-3)
    mujoco.mj_forward(m, mixed)
    depth = min([c.dist for c in mixed.contact[:mixed.ncon] if door in (c.geom1, c.geom2)] or [0.0])
    assert depth > -5e-3                                 # resting on it, not through it


def test_clear_by_agrees_with_mujocos_distance() -> None:
    """TreeTwin.clear_by against the distance MuJoCo itself computes from the door to the
    nearest geom it may touch, with the arm in the doorway: clear for a reach below that
    distance, not for one above it."""
    cell = _cell()
    m, d = cell.plant.m, cell.plant.d
    _arm_in_the_doorway(cell)
    tw = TreeTwin.of(m, _tree(m, cell.cmap.machines[0].door_act))
    ours, others = tw._candidates
    dist = min(mujoco.mj_geomDistance(m, d, int(g), int(o), 10.0, None) - m.geom_margin[g]
               - m.geom_margin[o] for g, o in zip(ours, others))
    assert 0.0 < dist < 1.0
    assert tw.clear_by(m, d, dist - 2e-3)
    assert not tw.clear_by(m, d, dist + 2e-3)
