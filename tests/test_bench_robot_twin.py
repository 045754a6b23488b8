"""bench/robot_twin_model.py and bench/robot_twin_clear.py against MuJoCo: the twin holds exactly
the robot's trees (by the compiled cell's names), one call of it agrees with `mj_step` of the whole
cell from a clear state, and the clearance test says "not clear" before the whole cell's steps make
a robot-outside contact and "clear" mid-travel, far from everything. Nothing here looks at how fast
anything was."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import mujoco
import numpy as np
import pytest

from cell.runner import build_cell, scenario_with
from cell.scenario import load

ROOT = Path(__file__).resolve().parents[1]
# Worst one-call differences measured over 600 s of the default cell (bench/results/
# robot_twin_robot_centred.json): 3.0e-9 rad and 7.8e-7 rad/s, where the Newton solver, scaling
# its convergence tests differently on the robot's island in the cell, stops its line search at a
# different point than on the twin (a finger limit engaging); most calls agree to 1e-15.
QPOS_TOL = 1e-8     # rad, m
QVEL_TOL = 1e-5     # rad/s, m/s
SIM_S = 8.0         # the first pick, and a move with the part, in the default cell
FAR_M = 0.05        # "mid-travel": every pair MuJoCo would test this far apart, m


def _bench(name: str):
    spec = importlib.util.spec_from_file_location(f"bench_{name}", ROOT / "bench" / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    assert spec.loader is not None
    sys.modules[f"bench_{name}"] = mod
    spec.loader.exec_module(mod)
    return mod


model_mod, clear_mod = _bench("robot_twin_model"), _bench("robot_twin_clear")


def _robot_set(m: mujoco.MjModel, robot_dofs: np.ndarray) -> set[int]:
    """Bodies under the world-child that carries the robot's dofs (MuJoCo's body_rootid)."""
    roots = {int(m.body_rootid[m.dof_bodyid[v]]) for v in robot_dofs}
    return {b for b in range(1, m.nbody) if int(m.body_rootid[b]) in roots}


def _names(m: mujoco.MjModel, obj: mujoco.mjtObj, ids) -> set[str]:
    return {mujoco.mj_id2name(m, obj, int(i)) for i in ids}


@pytest.mark.parametrize("scenario", ["robot_centred", "robot_centred_double"])
def test_twin_is_the_robot_trees(scenario: str) -> None:
    sc = scenario_with(load(scenario), 0, 1.0, 1)
    cell = build_cell(sc)
    m = cell.plant.m
    dofs = np.asarray(cell.cmap.robot_dof)
    bodies = _robot_set(m, dofs)
    weld = next(e for e in range(m.neq) if m.eq_type[e] == mujoco.mjtEq.mjEQ_WELD)
    part = int(m.eq_obj2id[weld])
    for welds, extra in (((), set()), ((weld,), {part})):
        tw = model_mod.RobotTwin(sc, m, dofs, welds)
        t = tw.model
        keep = bodies | extra
        assert _names(t, mujoco.mjtObj.mjOBJ_BODY, range(1, t.nbody)) == \
            _names(m, mujoco.mjtObj.mjOBJ_BODY, keep)
        joints = [j for j in range(m.njnt) if int(m.jnt_bodyid[j]) in keep]
        assert _names(t, mujoco.mjtObj.mjOBJ_JOINT, range(t.njnt)) == \
            _names(m, mujoco.mjtObj.mjOBJ_JOINT, joints)
        assert t.nv == sum(int(m.body_dofnum[b]) for b in keep)
        jset = set(joints)
        acts = [a for a in range(m.nu)
                if (m.actuator_trntype[a] == mujoco.mjtTrn.mjTRN_JOINT and int(m.actuator_trnid[a, 0]) in jset)
                or (m.actuator_trntype[a] == mujoco.mjtTrn.mjTRN_TENDON
                    and all(int(m.wrap_objid[w]) in jset
                            for w in range(int(m.tendon_adr[m.actuator_trnid[a, 0]]),
                                           int(m.tendon_adr[m.actuator_trnid[a, 0]]
                                               + m.tendon_num[m.actuator_trnid[a, 0]]))))]
        assert _names(t, mujoco.mjtObj.mjOBJ_ACTUATOR, range(t.nu)) == \
            _names(m, mujoco.mjtObj.mjOBJ_ACTUATOR, acts)
        welds_in_twin = {t.equality(e).name for e in range(t.neq) if t.eq_type[e] == mujoco.mjtEq.mjEQ_WELD}
        assert welds_in_twin == _names(m, mujoco.mjtObj.mjOBJ_EQUALITY, welds)


def _crossing(m: mujoco.MjModel, d: mujoco.MjData, inside: set[int]) -> bool:
    """A live contact between a body of `inside` and a body outside it."""
    for g1, g2 in d.contact.geom[:d.ncon].tolist():
        if (int(m.geom_bodyid[g1]) in inside) != (int(m.geom_bodyid[g2]) in inside):
            return True
    return False


@pytest.fixture(scope="module")
def states() -> dict:
    """From the first 8 s of the default cell: moving calls far from everything (empty and with a
    part held), and the first whose next steps make a robot-outside contact where there was none
    (the part just picked touching the belt's end stop as the arm lifts it out of the pick; the
    open gripper reaches round the part at the pick without touching it)."""
    sc = scenario_with(load("robot_centred"), 0, SIM_S, 1)
    cell = build_cell(sc)
    m, d, sim = cell.plant.m, cell.plant.d, cell.sim
    dofs = np.asarray(cell.cmap.robot_dof)
    robot = _robot_set(m, dofs)
    welds_all = [e for e in range(m.neq) if m.eq_type[e] == mujoco.mjtEq.mjEQ_WELD]
    motion = sim.quiet.motion
    shadow = mujoco.MjData(m)
    found: dict = {}

    def keep(key: str, data: mujoco.MjData, welds: tuple, nstep: int) -> None:
        copy = mujoco.MjData(m)
        mujoco.mj_copyData(copy, m, data)
        found[key] = (copy, welds, nstep)

    def step(model, data, nstep=1):
        if motion.moving:
            welds = tuple(e for e in welds_all if data.eq_active[e])
            inside = robot | {int(m.eq_obj2id[e]) for e in welds}
            mujoco.mj_copyData(shadow, m, data)
            touched = False
            for _ in range(nstep):
                mujoco.mj_step(m, shadow)
                touched |= _crossing(m, shadow, inside)
            if touched and not _crossing(m, data, inside) and "contact" not in found:
                keep("contact", data, welds, nstep)
            key = "far_held" if welds else "far_empty"
            if not touched and key not in found and _far(m, data, inside):
                keep(key, data, welds, nstep)
        mujoco.mj_step(model, data, nstep=nstep)

    sim.step_fn = step
    sim.advance(SIM_S)
    return {"sc": sc, "m": m, "dofs": dofs, **found}


def _far(m: mujoco.MjModel, d: mujoco.MjData, inside: set[int]) -> bool:
    """Every collidable geom of `inside` at least FAR_M from every collidable geom outside it
    (mj_geomDistance; the floor and the robot's own base left out)."""
    base = [b for b in inside if int(m.body_weldid[b]) == 0]
    ours = [g for g in range(m.ngeom) if int(m.geom_bodyid[g]) in inside
            and int(m.geom_bodyid[g]) not in base and (m.geom_contype[g] or m.geom_conaffinity[g])]
    others = [g for g in range(m.ngeom) if int(m.geom_bodyid[g]) not in inside
              and int(m.geom_bodyid[g]) != 0 and (m.geom_contype[g] or m.geom_conaffinity[g])]
    return all(mujoco.mj_geomDistance(m, d, a, b, FAR_M, None) >= FAR_M for a in ours for b in others)


def _verdict(states: dict, key: str) -> bool:
    """The clearance test's answer for the stored state `key`."""
    m = states["m"]
    d, welds, nstep = states[key]
    tw = model_mod.RobotTwin(states["sc"], m, states["dofs"], welds)
    clear = clear_mod.Clearance(m, tw.moving_geoms, tw.cell_geoms)
    gmap = dict(zip(*[a.tolist() for a in tw.maps.geom]))
    tg = np.array([gmap[int(g)] for g in clear.moving], dtype=np.intp)
    td = mujoco.MjData(tw.model)
    tw.load(m, d, td)
    xpos, xmat = np.empty((nstep, tg.size, 3)), np.empty((nstep, tg.size, 9))
    for s in range(nstep):
        mujoco.mj_step(tw.model, td)
        xpos[s], xmat[s] = td.geom_xpos[tg], td.geom_xmat[tg]
    return clear.clear(d, clear.travel(d, xpos, xmat), xpos, xmat, np.zeros(m.ngeom))


@pytest.mark.parametrize("key", ["far_empty", "far_held"])
def test_one_call_agrees_with_the_whole_cell(states: dict, key: str) -> None:
    m = states["m"]
    d, welds, nstep = states[key]
    tw = model_mod.RobotTwin(states["sc"], m, states["dofs"], welds)
    cell_d = mujoco.MjData(m)
    mujoco.mj_copyData(cell_d, m, d)
    td = mujoco.MjData(tw.model)
    tw.load(m, d, td)
    mujoco.mj_step(m, cell_d, nstep=nstep)
    mujoco.mj_step(tw.model, td, nstep=nstep)
    cq, tq = tw.maps.qpos
    cv, tv = tw.maps.dof
    assert np.abs(td.qpos[tq] - cell_d.qpos[cq]).max() <= QPOS_TOL
    assert np.abs(td.qvel[tv] - cell_d.qvel[cv]).max() <= QVEL_TOL
    if welds:   # the held part is in the twin, and moved with the arm
        part = int(m.eq_obj2id[welds[0]])
        adr = int(m.jnt_qposadr[m.body_jntadr[part]])
        assert np.abs(cell_d.qpos[adr:adr + 3] - d.qpos[adr:adr + 3]).max() > 0.0
    cs, ts = tw.maps.sensordata
    assert np.abs(td.sensordata[ts] - cell_d.sensordata[cs]).max() <= QVEL_TOL * 10


def test_clearance_says_not_clear_before_a_contact(states: dict) -> None:
    assert "contact" in states, "no call made a robot-outside contact"
    assert not _verdict(states, "contact")


@pytest.mark.parametrize("key", ["far_empty", "far_held"])
def test_clearance_says_clear_mid_travel(states: dict, key: str) -> None:
    assert _verdict(states, key)
