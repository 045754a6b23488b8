"""Where the physics time of a cell goes: phases of the cycle and live contacts by geom group.

    python bench/physics_profile.py [--scenario robot_centred] [--sim-s 600] [--json PATH]

Runs the scenario (quiescent-time skipping as the scenario says) with a wrapper around the loop's
physics step that, at every call, times raw `mj_step` (perf_counter and the process's CPU clock
over the whole run) and reads MuJoCo's live constraint counts after it (`d.ncon`, `d.nefc`) and
the contacts' geom pairs, grouped by what the geoms belong to (robot arm, gripper pads, parts,
fixture seat, clamp jaw, rest of the machining centre, belt, pallet, floor). Each call is put in
one phase of the cycle, the first that holds of: the robot moving with a part held (a grasp weld
active), the robot moving empty, a part clamped in a machine (clamp closed switch), the belt
running, the rest (robot still, nothing clamped, belt stopped); coasted periods (no physics) are
counted apart. Prints and writes (bench/results/physics_profile.json) per phase: simulated
seconds, steps, CPU us per step (the process's CPU clock around each call), mean ncon and nefc,
and its share of the physics time; Python's CPU per PLC scan (the run's CPU less the physics and
the profiler's own probing); and per
geom-pair group the mean live contacts per step over the run.

What taking a part's contacts out of the solver would save, measured before building it: every
`WHAT_IF_EVERY`-th physics call of the phases `clamped` and `moving_held`, the state is copied into
two shadow MjData and the same call is made on each, once with the model as it is and once with
the clamped (touching the fixture seat or clamp jaw) or held (welded) part's geoms taken out of
collision (contype = conaffinity = 0 on a model copy, set back after the call), the two in
alternating order, each timed on its second call (the first settles the solver's warm start
to its own constraint set); the raw step times and the constraint rows of the two are summed
(`what_if` in the JSON). A weld holding the part in
their place would add its 6 rows (and a jaw lock 1), which the contact-free copy does not carry.
Nothing here asserts on wall time.
"""

from __future__ import annotations

import argparse
import copy
import json
import time
from collections import defaultdict
from pathlib import Path
from typing import Any, Callable

import mujoco
import numpy as np

from cell.runner import build_cell, scenario_with
from cell.scenario import load

BENCH_DIR = Path(__file__).resolve().parent
PHASES = ("moving_held", "moving_empty", "clamped", "belt_running", "rest")
WHAT_IF_EVERY = 7              # every 7th physics call of a phase with a part to free is replayed
WHAT_IF_PHASES = ("clamped", "moving_held")
# MuJoCo's stage timers read (mjcb_time = the process's CPU clock, on a shadow copy of every
# WHAT_IF_EVERY-th call only: the callback costs a little at each timer).
STAGES = ("mjTIMER_POS_KINEMATICS", "mjTIMER_POS_INERTIA", "mjTIMER_COL_BROAD",
          "mjTIMER_COL_NARROW", "mjTIMER_POS_MAKE", "mjTIMER_POS_PROJECT", "mjTIMER_VELOCITY",
          "mjTIMER_ACTUATION", "mjTIMER_CONSTRAINT", "mjTIMER_ADVANCE", "mjTIMER_STEP")
_STAGE_IDS = [int(mujoco.mjtTimer.__members__[k]) for k in STAGES]


def geom_groups(m: mujoco.MjModel, part_bodies: np.ndarray) -> tuple[np.ndarray, list[str]]:
    """A group index per geom, from its body's name, and the groups' names."""
    names = ["floor", "robot", "gripper", "part", "fixture", "clamp", "machine", "belt", "pallet",
             "other"]
    parts = {int(b) for b in part_bodies}
    out = np.zeros(m.ngeom, dtype=np.int64)
    for g in range(m.ngeom):
        b = int(m.geom_bodyid[g])
        name = m.body(b).name
        if b == 0:
            k = "floor"
        elif b in parts:
            k = "part"
        elif "/g/" in name or "/gA/" in name or "/gB/" in name:
            k = "gripper"
        elif name.endswith("/seat"):
            k = "fixture"
        elif name.endswith("/clamp_jaw"):
            k = "clamp"
        elif name.startswith("mc"):
            k = "machine"
        elif name.startswith("cv"):
            k = "belt"
        elif name.startswith("pal"):
            k = "pallet"
        elif name.startswith("r"):
            k = "robot"
        else:
            k = "other"
        out[g] = names.index(k)
    return out, names


def _model_copy(m: mujoco.MjModel) -> mujoco.MjModel:
    """An independent copy of compiled model m (its masks can change without touching m)."""
    return copy.deepcopy(m)


def profile(scenario: str, sim_s: float) -> dict[str, Any]:
    """The run's per-phase physics figures and contacts by group (module docstring)."""
    sc = scenario_with(load(scenario), 0, sim_s, 1)
    cell = build_cell(sc)
    plant, sim = cell.plant, cell.sim
    m, d, img = plant.m, plant.d, cell.image
    groups, gnames = geom_groups(m, cell.cmap.part_bodies)
    ng = len(gnames)
    weld_eqs = np.array(sorted({int(e) for g in plant.grippers.values()
                                for e in np.asarray(g.tool.welds).ravel() if e >= 0}), dtype=np.int64)
    clamp_sigs = [f"{mc}.clamp_closed" for mc in plant.n.machines]
    motion = sim.quiet.motion if sim.quiet is not None else sim.robot
    acc: dict[str, dict[str, float]] = {p: defaultdict(float) for p in PHASES}
    pair_steps = np.zeros((ng, ng))
    cpu_phys = [0.0]
    m_free = _model_copy(m)
    shadow_a, shadow_b = mujoco.MjData(m), mujoco.MjData(m_free)
    what_if = {p: defaultdict(float) for p in WHAT_IF_PHASES}
    part_group = gnames.index("part")
    holder_groups = {gnames.index("fixture"), gnames.index("clamp")}
    held_part_geoms = {int(e): int(cell.cmap.part_geoms[i]) for g in plant.grippers.values()
                       for i, e in enumerate(np.asarray(g.tool.welds).ravel()) if e >= 0}
    calls, probe = [0], [0.0]
    stage_s = {p: np.zeros(len(STAGES)) for p in PHASES}
    stage_steps = {p: 0 for p in PHASES}
    shadow_t = mujoco.MjData(m)

    def time_stages(p: str, nstep: int) -> None:
        """MuJoCo's own stage timers over this call, on a shadow copy (module docstring)."""
        mujoco.mj_copyData(shadow_t, m, d)
        stage_s[p] += timed_stages(m, shadow_t, nstep)
        stage_steps[p] += nstep

    def freed_geoms(p: str) -> list[int]:
        """The part geoms whose contacts the what-if takes out in phase p."""
        if p == "moving_held":
            return [g for e, g in held_part_geoms.items() if d.eq_active[e]]
        out = set()
        for g1, g2 in d.contact.geom[:d.ncon].tolist():
            for a, b in ((g1, g2), (g2, g1)):
                if groups[a] == part_group and groups[b] in holder_groups:
                    out.add(a)
        return sorted(out)

    def replay_what_if(p: str, nstep: int) -> None:
        geoms = freed_geoms(p)
        if not geoms:
            return
        mujoco.mj_copyData(shadow_a, m, d)
        mujoco.mj_copyData(shadow_b, m_free, d)
        m_free.geom_contype[geoms] = 0
        m_free.geom_conaffinity[geoms] = 0
        # One untimed call each first: the copied warm start (qacc_warmstart) is the as-is
        # constraint set's, which the freed copy's first solve would pay for once, not in
        # steady state.
        mujoco.mj_step(m, shadow_a, nstep=nstep)
        mujoco.mj_step(m_free, shadow_b, nstep=nstep)
        f = what_if[p]
        # The two in alternating order, call by call (the second of two runs finds warm caches).
        for which in ((0, 1) if int(f["calls"]) % 2 == 0 else (1, 0)):
            w0 = time.process_time()
            if which == 0:
                mujoco.mj_step(m, shadow_a, nstep=nstep)
            else:
                mujoco.mj_step(m_free, shadow_b, nstep=nstep)
            f["freed_s" if which else "as_is_s"] += time.process_time() - w0
        m_free.geom_contype[geoms] = m.geom_contype[geoms]
        m_free.geom_conaffinity[geoms] = m.geom_conaffinity[geoms]
        f["calls"] += 1
        f["steps"] += nstep
        f["as_is_nefc"] += shadow_a.nefc * nstep
        f["freed_nefc"] += shadow_b.nefc * nstep
        f["as_is_ncon"] += shadow_a.ncon * nstep
        f["freed_ncon"] += shadow_b.ncon * nstep

    def phase() -> str:
        moving = bool(getattr(motion, "moving", False))
        if moving:
            return "moving_held" if d.eq_active[weld_eqs].any() else "moving_empty"
        if any(img[s] for s in clamp_sigs):
            return "clamped"
        if plant.conveyor.belt_on:
            return "belt_running"
        return "rest"

    def step(model: mujoco.MjModel, data: mujoco.MjData, nstep: int = 1) -> None:
        t_in = time.process_time()
        p = phase()
        calls[0] += 1
        if calls[0] % WHAT_IF_EVERY == 0:
            time_stages(p, nstep)
            if p in what_if:
                replay_what_if(p, nstep)
        c0, w0 = time.process_time(), time.perf_counter()
        mujoco.mj_step(model, data, nstep=nstep)
        w1, c1 = time.perf_counter(), time.process_time()
        a = acc[p]
        a["steps"] += nstep
        a["wall_s"] += w1 - w0
        a["cpu_s"] += c1 - c0
        a["ncon"] += data.ncon * nstep
        a["nefc"] += data.nefc * nstep
        cpu_phys[0] += c1 - c0
        if data.ncon:
            gg = groups[data.contact.geom[:data.ncon]]
            lo, hi = np.minimum(gg[:, 0], gg[:, 1]), np.maximum(gg[:, 0], gg[:, 1])
            np.add.at(pair_steps, (lo, hi), nstep)
        probe[0] += time.process_time() - t_in - (c1 - c0)   # the profiler's own CPU cost

    sim.step_fn = step
    c0, w0 = time.process_time(), time.perf_counter()
    sim.advance(sim_s)
    cpu, wall = time.process_time() - c0, time.perf_counter() - w0
    stepped = sum(a["steps"] for a in acc.values())
    dt = m.opt.timestep
    phases = {}
    for p in PHASES:
        a = acc[p]
        n = max(a["steps"], 1)
        # The process's CPU clock (ns resolution): on a loaded machine the wall clock also counts
        # the waits for a core.
        cpu_share = a["cpu_s"] / max(cpu_phys[0], 1e-12)
        phases[p] = {"sim_s": a["steps"] * dt, "steps": int(a["steps"]),
                     "us_per_step_cpu": cpu_share * cpu_phys[0] / n * 1e6,
                     "mean_ncon": a["ncon"] / n, "mean_nefc": a["nefc"] / n,
                     "physics_share": cpu_share,
                     # MuJoCo's stages, us of CPU per step (sampled calls, callback included)
                     "stages_us_per_step": {
                         k.removeprefix("mjTIMER_").lower(): v / max(stage_steps[p], 1) * 1e6
                         for k, v in zip(STAGES, stage_s[p])}}
    coasted = sim.quiet.skipped_s if sim.quiet is not None else 0.0
    pairs = {f"{gnames[i]}-{gnames[j]}": pair_steps[i, j] / max(stepped, 1)
             for i in range(ng) for j in range(i, ng) if pair_steps[i, j]}
    replays = {}
    for p, f in what_if.items():
        n = max(f["steps"], 1)
        replays[p] = {"calls": int(f["calls"]), "steps": int(f["steps"]),
                      "freed_over_as_is": f["freed_s"] / f["as_is_s"] if f["as_is_s"] else None,
                      "as_is_us_per_step_cpu": f["as_is_s"] / n * 1e6,
                      "freed_us_per_step_cpu": f["freed_s"] / n * 1e6,
                      "as_is_nefc": f["as_is_nefc"] / n, "freed_nefc": f["freed_nefc"] / n,
                      "as_is_ncon": f["as_is_ncon"] / n, "freed_ncon": f["freed_ncon"] / n}
    # Python: the run's CPU less the physics and the profiler's own probing, per PLC scan.
    scans = round(sim.t / sc.run.scan_s)
    python_cpu = cpu - cpu_phys[0] - probe[0]
    return {"scenario": scenario, "sim_s": sim.t, "what_if": replays, "scans": scans,
            "python_us_per_scan_cpu": python_cpu / max(scans, 1) * 1e6,
            "physics_us_per_sim_s_cpu": cpu_phys[0] / max(sim.t, 1e-9) * 1e6,
            "python_share_cpu": python_cpu / max(cpu - probe[0], 1e-9), "probe_cpu_s": probe[0],
            "cpu_s": cpu, "wall_s": wall,
            "physics_cpu_s": cpu_phys[0], "physics_share_cpu": cpu_phys[0] / max(cpu, 1e-9),
            "steps_stepped": int(stepped), "coasted_s": coasted,
            "coasted_fraction": coasted / max(sim.t, 1e-9), "phases": phases,
            "mean_contacts_by_pair": dict(sorted(pairs.items(), key=lambda kv: -kv[1])),
            "events": len(cell.events)}


def timed_stages(m: mujoco.MjModel, d: mujoco.MjData, nstep: int) -> np.ndarray:
    """Step `d` nstep times with the process's CPU clock as MuJoCo's timer; the CPU seconds of
    each of STAGES over those steps."""
    before = np.array([d.timer[i].duration for i in _STAGE_IDS])
    mujoco.set_mjcb_time(time.process_time)
    try:
        mujoco.mj_step(m, d, nstep=nstep)
    finally:
        mujoco.set_mjcb_time(None)
    return np.array([d.timer[i].duration for i in _STAGE_IDS]) - before


def study_main(argv: list[str] | None, doc: str, name: str,
               measure: Callable[[str, float], dict[str, Any]],
               report: Callable[[dict[str, Any]], None]) -> dict[str, Any]:
    """The command line of a study of one cell over a slice (this one's and the robot twin's):
    measure, write `results/<name>_<scenario>.json` (or --json), print the report."""
    ap = argparse.ArgumentParser(description=doc.splitlines()[0])
    ap.add_argument("--scenario", default="robot_centred")
    ap.add_argument("--sim-s", type=float, default=600.0)
    ap.add_argument("--json", type=Path, default=None)
    args = ap.parse_args(argv)
    r = measure(args.scenario, args.sim_s)
    out = args.json or BENCH_DIR / "results" / f"{name}_{args.scenario}.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(r, indent=2))
    report(r)
    return r


def print_profile(r: dict[str, Any]) -> None:
    print(f"{r['scenario']}: {r['sim_s']:.0f} s simulated, CPU {r['cpu_s']:.1f} s, physics "
          f"{100 * r['physics_share_cpu']:.0f} % of it; coasted {100 * r['coasted_fraction']:.0f} %; "
          f"Python {r['python_us_per_scan_cpu']:.0f} us per scan ({100 * r['python_share_cpu']:.0f} % "
          f"of the run less the probes), physics {r['physics_us_per_sim_s_cpu']:.0f} us per "
          "simulated s (CPU)")
    print(f"{'phase':14s} {'sim s':>7s} {'share':>6s} {'us/step':>8s} {'ncon':>5s} {'nefc':>5s}")
    for p, f in r["phases"].items():
        print(f"{p:14s} {f['sim_s']:7.1f} {100 * f['physics_share']:5.1f}% "
              f"{f['us_per_step_cpu']:8.1f} {f['mean_ncon']:5.1f} {f['mean_nefc']:5.1f}")
    for p, f in r["what_if"].items():
        if f["freed_over_as_is"] is not None:
            print(f"what-if {p}: part's contacts out: raw step {f['freed_over_as_is']:.2f} of as is "
                  f"({f['as_is_us_per_step_cpu']:.0f} -> {f['freed_us_per_step_cpu']:.0f} us CPU), ncon "
                  f"{f['as_is_ncon']:.1f} -> {f['freed_ncon']:.1f}, nefc {f['as_is_nefc']:.1f} -> "
                  f"{f['freed_nefc']:.1f} ({f['calls']} calls)")
    short = [k.removeprefix("mjTIMER_").lower() for k in STAGES]
    print("MuJoCo's stages, us CPU per step (sampled): " + " ".join(short))
    for p, f in r["phases"].items():
        print(f"  {p:14s} " + " ".join(f"{f['stages_us_per_step'][k]:.1f}" for k in short))
    print("live contacts per stepped step, by geom-pair group:")
    for k, v in r["mean_contacts_by_pair"].items():
        print(f"  {k:20s} {v:5.2f}")


def main(argv: list[str] | None = None) -> dict[str, Any]:
    return study_main(argv, __doc__, "physics_profile", profile, print_profile)


if __name__ == "__main__":
    main()
