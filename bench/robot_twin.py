"""What a robot twin would give, measured before building it: eligibility, cost and exactness per physics call.

    python bench/robot_twin.py [--scenario robot_centred] [--sim-s 600] [--json PATH]

Runs the scenario (quiescent-time skipping as it says) with a wrapper around the loop's physics
step (`sim.step_fn`). At every physics call it asks whether the robot could be stepped alone in
its twin (bench/robot_twin_model.py: the robot tree(s), tool, held parts, grasp welds, their
contacts; one twin per set of active welds): (a) the robot is moving (its trajectory is active)
and everything outside the twin is still as cell.sim.quiescence has it (|qvel| and, on awake
trees, |qacc| under its tolerances; a spindle its twin steps is free, a moving door or clamp must
be clear of everything by its travel, `TreeTwin.clear_by`), and (b) clear: the twin stepped ahead
over the call keeps every one of its geoms clear of every geom outside it
(bench/robot_twin_clear.py). Each call falls in a phase of bench/physics_profile.py.

Every `SAMPLE_EVERY`-th eligible call, the state is copied into a shadow MjData of the cell and
into the twin's: one call on each from the same state gives the exactness of one call (max
|twin - cell| of the robot's qpos and qvel and the held part's qpos) and whether the cell made a
robot-outside contact after all (a test the clearance must never fail); a second call on each, in
alternating order, is timed with the process's CPU clock: the cell's `mj_step` against the
twin's `mj_step` plus its write-back of state, forces, sensors and poses into the cell's data.
Over every eligible stretch (consecutive eligible calls with the same welds) a separate twin
runs alone from the stretch's first state with the controls the cell's loop wrote, and is
compared with the cell at each call: drift of qpos, qvel and the tcp. The test's own CPU (the
stillness check, the twin's look-ahead where the call then is not eligible, the clearance) is
timed at every call. Nothing here asserts on wall time.
"""

from __future__ import annotations

import time
from collections import defaultdict
from typing import Any

import mujoco
import numpy as np
from physics_profile import PHASES, STAGES, study_main, timed_stages
from robot_twin_clear import Clearance
from robot_twin_model import RobotTwin
from robot_twin_report import print_report, verdict

from cell.runner import build_cell, scenario_with
from cell.scenario import load
from cell.sim.quiescence import STILL_ACC_TOL, STILL_VEL_TOL
from cell.sim.twin import TreeTwin

SAMPLE_EVERY = 7          # every 7th eligible call is replayed on shadow copies (cost, exactness)
EXACT_TOL = 1e-10         # agreement "to rounding", in the state's units (rad, m, rad/s, m/s)


class Variant:
    """A twin for one set of active welds, its clearance test and its scratch data."""

    def __init__(self, sc: Any, m: mujoco.MjModel, robot_dofs: np.ndarray,
                 welds: tuple[int, ...]) -> None:
        self.twin = RobotTwin(sc, m, robot_dofs, welds)
        self.clear = Clearance(m, self.twin.moving_geoms, self.twin.cell_geoms)
        t = self.twin.model
        self.ahead, self.sample, self.stretch = mujoco.MjData(t), mujoco.MjData(t), mujoco.MjData(t)
        self.tcp = [mujoco.mj_name2id(t, mujoco.mjtObj.mjOBJ_SITE, mujoco.mj_id2name(
            m, mujoco.mjtObj.mjOBJ_SITE, s)) for s in range(m.nsite)
            if (mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_SITE, s) or "").endswith("/tcp")
            and mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_SITE, s).count("/") == 1]
        gmap = dict(zip(*[a.tolist() for a in self.twin.maps.geom]))
        self.ahead_geoms = np.array([gmap[int(g)] for g in self.clear.moving], dtype=np.intp)
        self.fk_twin, self.fk_cell = mujoco.MjData(t), mujoco.MjData(t)
        self.timed = mujoco.MjData(t)


def tcp_mm(v: Variant, td: mujoco.MjData, d: mujoco.MjData) -> float:
    """Max distance (mm) between the robot tcp sites of the twin's qpos and the cell's (MuJoCo's
    kinematics of each, on the twin's model: the cell's site poses may be a step behind)."""
    a, b, tq = v.fk_twin, v.fk_cell, v.twin.maps.qpos
    a.qpos[:] = td.qpos
    b.qpos[:] = td.qpos
    b.qpos[tq[1]] = d.qpos[tq[0]]
    mujoco.mj_kinematics(v.twin.model, a)
    mujoco.mj_kinematics(v.twin.model, b)
    return max((float(np.linalg.norm(a.site_xpos[s] - b.site_xpos[s])) * 1e3 for s in v.tcp),
               default=0.0)


def measure(scenario: str, sim_s: float) -> dict[str, Any]:
    """The run's eligibility, cost and exactness figures (module docstring)."""
    sc = scenario_with(load(scenario), 0, sim_s, 1)
    cell = build_cell(sc)
    plant, sim = cell.plant, cell.sim
    m, d, img = plant.m, plant.d, cell.image
    robot_dofs = np.asarray(cell.cmap.robot_dof)
    weld_eqs = np.array([e for g in plant.grippers.values() for e in np.asarray(g.tool.welds).ravel()
                         if e >= 0], dtype=np.intp)
    clamp_sigs = [f"{mc}.clamp_closed" for mc in plant.n.machines]
    motion = sim.quiet.motion if sim.quiet is not None else sim.robot
    tree_of = lambda act: int(m.dof_treeid[m.jnt_dofadr[m.actuator_trnid[act, 0]]])  # noqa: E731
    spindles = [TreeTwin.of(m, tree_of(mm.spindle_act)) for mm in cell.cmap.machines]
    free_dofs = {tw.dof for tw in spindles if tw is not None}
    slides = [tw for mm in cell.cmap.machines for act in (mm.door_act, mm.clamp_act)
              for tw in [TreeTwin.of(m, tree_of(act))] if tw is not None and tw.slide]
    slide_dofs = {tw.dof for tw in slides}
    variants: dict[tuple[int, ...], Variant] = {}
    parts = {int(b) for b in cell.cmap.part_bodies}
    dof_label = ["part" if int(m.dof_bodyid[i]) in parts else m.body(int(m.dof_bodyid[i])).name
                 for i in range(m.nv)]
    moving_what: dict[str, float] = defaultdict(float)   # steps not still, by what moved
    judged: dict[tuple[int, ...], np.ndarray] = {}
    shadow = mujoco.MjData(m)
    write_target = mujoco.MjData(m)
    other_travel = np.zeros(m.ngeom)
    acc = {p: defaultdict(float) for p in PHASES}
    totals: dict[str, float] = defaultdict(float)
    one_call = {"robot_qpos": 0.0, "robot_qvel": 0.0, "part_qpos": 0.0, "part_qvel": 0.0}
    stretches: list[dict[str, float]] = []
    open_stretch: dict[str, Any] = {}
    cpu_phys, probe = [0.0], [0.0]
    stages: dict[str, np.ndarray] = defaultdict(lambda: np.zeros(len(STAGES)))

    def variant(welds: tuple[int, ...]) -> Variant:
        if welds not in variants:
            c0 = time.process_time()
            variants[welds] = Variant(sc, m, robot_dofs, welds)
            totals["build_cpu_s"] += time.process_time() - c0
            v = variants[welds]
            judged[welds] = np.array([i for i in range(m.nv) if not v.twin.cell_dofs[i]
                                      and i not in free_dofs and i not in slide_dofs], dtype=np.intp)
        return variants[welds]

    def rest_still(welds: tuple[int, ...], nstep: int) -> bool:
        """Everything outside the twin still (Quiescence's tolerances), a moving slide clear."""
        dofs = judged[welds]
        if dofs.size:
            v = np.abs(d.qvel[dofs])
            if float(v.max()) >= STILL_VEL_TOL:
                moving_what[dof_label[dofs[int(v.argmax())]]] += nstep
                return False
        awake = dofs[d.tree_awake[m.dof_treeid[dofs]] != 0]
        if awake.size:
            a = np.abs(d.qacc[awake])
            if float(a.max()) >= STILL_ACC_TOL:
                moving_what[dof_label[awake[int(a.argmax())]]] += nstep
                return False
        other_travel[:] = 0.0
        for tw in slides:
            if abs(float(d.qvel[tw.dof])) < STILL_VEL_TOL and abs(float(d.qacc[tw.dof])) < STILL_ACC_TOL:
                continue
            far = tw.travel(d, nstep)
            if not tw.clear_by(m, d, far):
                moving_what[dof_label[tw.dof]] += nstep
                return False
            other_travel[tw.geoms] = far
        return True

    def look_ahead(v: Variant, nstep: int) -> tuple[np.ndarray, np.ndarray]:
        """The twin stepped over the call from the cell's state: its moving geoms' poses at
        each step (those the cell's collision sees)."""
        td, tg = v.ahead, v.ahead_geoms
        v.twin.load(m, d, td)
        xpos, xmat = np.empty((nstep, tg.size, 3)), np.empty((nstep, tg.size, 9))
        for s in range(nstep):
            mujoco.mj_step(v.twin.model, td)
            xpos[s], xmat[s] = td.geom_xpos[tg], td.geom_xmat[tg]
        return xpos, xmat

    def crossing_contact(v: Variant, data: mujoco.MjData) -> bool:
        cg = data.contact.geom[:data.ncon]
        inside = v.twin.cell_geoms[cg]
        return bool((inside[:, 0] != inside[:, 1]).any())

    def sample(v: Variant, nstep: int) -> None:
        """Exactness of one call and the two costs, from the same state (module docstring)."""
        tw, td = v.twin, v.sample
        mujoco.mj_copyData(shadow, m, d)
        tw.load(m, d, td)
        contact = False
        for _ in range(nstep):
            mujoco.mj_step(m, shadow)
            contact |= crossing_contact(v, shadow)
        mujoco.mj_step(tw.model, td, nstep=nstep)
        totals["missed_contacts"] += contact
        for k, x in tw.differences(td, shadow).items():
            one_call[k] = max(one_call[k], x)
        p = "moving_held" if tw.welds else "moving_empty"
        first = int(totals["samples"]) % 2
        for which in ((0, 1) if first == 0 else (1, 0)):
            c0 = time.process_time()
            if which == 0:
                mujoco.mj_step(m, shadow, nstep=nstep)
            else:
                mujoco.mj_step(tw.model, td, nstep=nstep)
                c_mid = time.process_time()
                tw.write_back(td, write_target)
                totals[f"{p}_writeback_s"] += time.process_time() - c_mid
            totals[f"{p}_{'twin' if which else 'cell'}_s"] += time.process_time() - c0
        totals[f"{p}_sample_steps"] += nstep
        totals["samples"] += 1
        # MuJoCo's stage timers of one more call of each (the process's CPU clock as mjcb_time).
        mujoco.mj_copyData(v.timed, tw.model, td)
        for who, model, data in (("cell", m, shadow), ("twin", tw.model, v.timed)):
            stages[f"{p}_{who}"] += timed_stages(model, data, nstep)

    def close_stretch() -> None:
        if open_stretch:
            v = open_stretch["v"]
            diff = v.twin.differences(v.stretch, d)
            s = open_stretch["stat"]
            s.update({f"end_{k}": x for k, x in diff.items()})
            s["end_tcp_mm"] = tcp_mm(v, v.stretch, d)
            stretches.append(s)
            open_stretch.clear()

    def follow_stretch(v: Variant, eligible: bool, nstep: int) -> None:
        """Run the stretch's own twin alone through the eligible calls (module docstring)."""
        if open_stretch and (not eligible or open_stretch["v"] is not v):
            close_stretch()
        if not eligible:
            return
        tw, td = v.twin, v.stretch
        if not open_stretch:
            tw.load(m, d, td)
            open_stretch.update(v=v, stat={"calls": 0, "steps": 0, "max_robot_qpos": 0.0,
                                           "max_tcp_mm": 0.0, "welds": len(tw.welds)})
        else:
            s = open_stretch["stat"]
            s["max_robot_qpos"] = max(s["max_robot_qpos"], tw.differences(td, d)["robot_qpos"])
            s["max_tcp_mm"] = max(s["max_tcp_mm"], tcp_mm(v, td, d))
            td.ctrl[tw.maps.actuator[1]] = d.ctrl[tw.maps.actuator[0]]
        mujoco.mj_step(tw.model, td, nstep=nstep)
        open_stretch["stat"]["calls"] += 1
        open_stretch["stat"]["steps"] += nstep

    def phase() -> str:
        if bool(getattr(motion, "moving", False)):
            return "moving_held" if d.eq_active[weld_eqs].any() else "moving_empty"
        if any(img[s] for s in clamp_sigs):
            return "clamped"
        return "belt_running" if plant.conveyor.belt_on else "rest"

    def step(model: mujoco.MjModel, data: mujoco.MjData, nstep: int = 1) -> None:
        t_in = time.process_time()
        p = phase()
        a = acc[p]
        eligible = False
        v = None
        if p in ("moving_held", "moving_empty"):
            welds = tuple(int(e) for e in weld_eqs if data.eq_active[e])
            v = variant(welds)
            c0 = time.process_time()
            still = rest_still(welds, nstep)
            c1 = time.process_time()
            a["still_cpu_s"] += c1 - c0
            if not still:
                a["rest_moving_steps"] += nstep
            else:
                xpos, xmat = look_ahead(v, nstep)
                c2 = time.process_time()
                ok = v.clear.clear(data, v.clear.travel(data, xpos, xmat), xpos, xmat, other_travel)
                c3 = time.process_time()
                a["ahead_cpu_s"] += c2 - c1
                a["clear_cpu_s"] += c3 - c2
                a["tests"] += 1
                if ok:
                    eligible = True
                else:
                    a["not_clear_steps"] += nstep
                    a["ahead_wasted_cpu_s"] += c2 - c1
            a["tested_calls"] += 1
            follow_stretch(v, eligible, nstep)
            if eligible and int(a["eligible_calls"]) % SAMPLE_EVERY == 0:
                sample(v, nstep)
        elif open_stretch:
            close_stretch()
        c0 = time.process_time()
        mujoco.mj_step(model, data, nstep=nstep)
        c1 = time.process_time()
        a["steps"] += nstep
        a["cpu_s"] += c1 - c0
        cpu_phys[0] += c1 - c0
        if eligible:
            a["eligible_steps"] += nstep
            a["eligible_calls"] += 1
            a["eligible_cpu_s"] += c1 - c0
            totals["missed_contacts_live"] += crossing_contact(v, data)
        probe[0] += time.process_time() - t_in - (c1 - c0)

    sim.step_fn = step
    c0, w0 = time.process_time(), time.perf_counter()
    sim.advance(sim_s)
    cpu, wall = time.process_time() - c0, time.perf_counter() - w0
    close_stretch()
    r = verdict(scenario, sim, sc, acc, totals, one_call, stretches, cpu, wall, cpu_phys[0],
                probe[0], variants, len(cell.events), EXACT_TOL)
    per_step = {k: 1e6 / max(totals[f"{k.rsplit('_', 1)[0]}_sample_steps"], 1) for k in stages}
    r["stages_us_per_step_sampled"] = {
        k: {n.removeprefix("mjTIMER_").lower(): x * per_step[k] for n, x in zip(STAGES, v)}
        for k, v in stages.items()}
    r["rest_moving_by_body_steps"] = dict(sorted(moving_what.items(), key=lambda kv: -kv[1]))
    return r


def main(argv: list[str] | None = None) -> dict[str, Any]:
    return study_main(argv, __doc__, "robot_twin", measure, print_report)


if __name__ == "__main__":
    main()
