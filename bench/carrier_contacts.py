"""What the non-synchronous line's contacts cost, and what taking some out would save.

    python bench/carrier_contacts.py [--scenario in_line_nonsync] [--sim-s 300] [--json PATH]

Runs the scenario for sim-s simulated seconds, noting every geom in a contact at each PLC scan
and copying the state every EVERY_S seconds. On each copy it then times (the process's CPU clock)
STEPS raw `mj_step` calls, after WARM calls that settle the solver's warm start, for three models:
the cell as it is; the cell with the collidable geoms that touched nothing over the run taken
out of collision (contype = conaffinity = 0); and the cell with the carriers held by a lift or a
transfer unit (bodies `lift_*`, `unit_*`) taken out of collision altogether. The last is an upper
bound on welding those carriers in place: a weld would add its 6 constraint rows per carrier,
which the copy does not carry, and an unsupported carrier falls. Two rounds, the models in turn,
so drift of the machine falls on each alike. Prints and writes (bench/results/
carrier_contacts.json) CPU us per step and the mean constraint rows (nefc) of each model per
round. Nothing here asserts on wall time.
"""

from __future__ import annotations

import argparse
import copy
import json
import time
from pathlib import Path

import mujoco
import numpy as np

from cell.runner import build_cell, scenario_with
from cell.scenario import load

BENCH_DIR = Path(__file__).resolve().parent
EVERY_S = 7.0          # a state copied every 7 simulated seconds
WARM, STEPS = 10, 400  # raw steps per copy: to settle the warm start, then timed
ROUNDS = 2
HOLDERS = ("lift_", "unit_")


def _body(m: mujoco.MjModel, geom: int) -> str:
    return (mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_BODY, int(m.geom_bodyid[geom])) or "")


def _leaf(name: str) -> str:
    return name.rsplit("/", 1)[-1]


def _held_carriers(m: mujoco.MjModel, d: mujoco.MjData) -> set[str]:
    """Carrier bodies in contact with a lift or a transfer unit."""
    held = set()
    for c in d.contact[:d.ncon]:
        a, b = _body(m, c.geom1), _body(m, c.geom2)
        for x, y in ((a, b), (b, a)):
            if _leaf(x).startswith("carrier") and _leaf(x) != "carrier_loop" \
                    and _leaf(y).startswith(HOLDERS):
                held.add(x)
    return held


def _without(m: mujoco.MjModel, geoms: list[int]) -> mujoco.MjModel:
    out = copy.copy(m)
    out.geom_contype[geoms] = 0
    out.geom_conaffinity[geoms] = 0
    return out


def _timed(m: mujoco.MjModel, state: mujoco.MjData) -> tuple[float, int]:
    d = copy.copy(state)
    mujoco.mj_step(m, d, nstep=WARM)
    t0 = time.process_time()
    mujoco.mj_step(m, d, nstep=STEPS)
    return (time.process_time() - t0) / STEPS, int(d.nefc)


def profile(scenario: str, sim_s: float) -> dict:
    sc = scenario_with(load(scenario), 0, sim_s, 1)
    cell = build_cell(sc)
    m, d = cell.plant.m, cell.plant.d
    scan = sc.run.scan_s
    every = round(EVERY_S / scan)
    touched: set[int] = set()
    states: list[mujoco.MjData] = []

    def watch(t: float) -> None:
        touched.update(int(g) for c in d.contact[:d.ncon] for g in (c.geom1, c.geom2))
        if round(t / scan) % every == 0:
            states.append(copy.copy(d))

    cell.sim.on_scan = watch
    cell.sim.advance(sim_s)
    collidable = np.flatnonzero((m.geom_contype | m.geom_conaffinity) != 0)
    untouched = [int(g) for g in collidable if g not in touched]
    pruned = _without(m, untouched)
    rounds = []
    for _ in range(ROUNDS):
        sums = {"as_is": [0.0, 0], "untouched_out": [0.0, 0], "held_carriers_out": [0.0, 0]}
        for s in states:
            held = _held_carriers(m, s)
            freed = _without(m, [g for g in range(m.ngeom) if _body(m, g) in held])
            for key, model in (("as_is", m), ("untouched_out", pruned), ("held_carriers_out", freed)):
                us, nefc = _timed(model, s)
                sums[key][0] += us
                sums[key][1] += nefc
        rounds.append({k: {"us_per_step_cpu": v[0] / len(states) * 1e6,
                           "mean_nefc": v[1] / len(states)} for k, v in sums.items()})
    return {"scenario": scenario, "sim_s": sim_s, "states": len(states),
            "collidable_geoms": int(len(collidable)), "untouched_geoms": len(untouched),
            "rounds": rounds}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default="in_line_nonsync")
    ap.add_argument("--sim-s", type=float, default=300.0)
    ap.add_argument("--json", type=Path, default=BENCH_DIR / "results" / "carrier_contacts.json")
    args = ap.parse_args()
    out = profile(args.scenario, args.sim_s)
    print(f"{out['scenario']}: {out['states']} states over {out['sim_s']:g} s; "
          f"{out['untouched_geoms']} of {out['collidable_geoms']} collidable geoms touched nothing")
    for i, r in enumerate(out["rounds"], 1):
        print(f"round {i}: " + "; ".join(f"{k} {v['us_per_step_cpu']:.1f} us/step, "
                                         f"nefc {v['mean_nefc']:.0f}" for k, v in r.items()))
    args.json.parent.mkdir(parents=True, exist_ok=True)
    args.json.write_text(json.dumps(out, indent=2) + "\n")


if __name__ == "__main__":
    main()
