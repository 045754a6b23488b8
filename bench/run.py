"""Simulation speed of the cell: real-time factor, where the wall time goes, scaling (the speed specification).

    python bench/run.py [--quick] [--slice-s 600] [--scenarios ...] [--replay-s 600]
                        [--parts 10 50 200] [--sweep-s 60] [--sweep-reps 3] [--no-skip]
                        [--runs-only] [--partial PATH] [--json PATH]
    python bench/run.py --merge A.json B.json ... [--json PATH]

For the default scenario, the double-gripper one, the two-machine cell, the mobile cell
(`mobile_rail`) and the in-line cells (`in_line_intermittent`, `in_line_continuous`,
`in_line_nonsync`), in one process:
- the real-time factor over a whole 8-hour shift (28,800 s simulated; 40 min to 4 hours of CPU
  each here, with a progress bar), or over a slice of `--slice-s` seconds extrapolated to the
  shift (`--quick`: 120 s slices and small sweeps, a check in a few minutes);
- the Python cost per PLC scan (wall time of everything but mj_step, over the scans) and the
  physics cost per simulated second (wall time in mj_step and the coasting, us per s), and
  Python's share of the wall time;
- the wall-time split of that run between physics (mj_step), controllers (logic blocks and the
  robot servo), signal exchange (plant inputs/outputs, part accounting, io blocks, contact watch),
  recording and the loop itself;
- the ratio of the full loop to raw mj_step on the same model with the same state (the JSON's
  `loop_over_raw`, kept for scripts; the table no longer shows it): a second run (replay) copies the state before every physics call into a shadow MjData and times mj_step on
  the copy; the real run then steps the original, so the timed steps start from exactly the loop's
  states and controls (`last_state_identical`: the last call's raw step on the copy equals the
  loop's own step, bit for bit); the loop's own time is that run's wall time less the copies and
  the raw steps, over the same simulated slice;
- the cost as the work grows: 1 and 2 machining centres served by the one robot (scenarios
  robot_centred, robot_centred_2mc; why not 4, nor 3, is said in the output), and 10, 50 and 200
  parts in the system (a part pool of that size,
  arrivals every 2 s and a belt queue of that size: the belt fills up to what it holds, the rest
  waits in the store asleep);
- sweep scaling: `workcell sweep` (cell.sweep) of the same set of short runs (different seeds)
  with 1 and 2 worker processes, timed in alternation a few times (`--sweep-reps`, every other
  pair in the other order); the speed-up is the median pair's;
- the physics ceiling: the real-time factor the loop would reach if everything but raw mj_step
  cost nothing (the replay's simulated time over its raw steps' time), and if besides every step
  taken cost no more than the cheapest 5 % of them; with the largest physics step the scan and
  path periods allow (the loop needs both to be whole multiples of it);
- the simulated time coasted without physics by quiescent-time skipping (cell.sim.quiescence,
  the scenario's `run.skip_quiescent`; `--no-skip` turns it off for every run to compare); the
  coasting's own cost is counted under physics.
Prints a rich table, writes bench/results/run.json and the same figures as a picture next to it
(run.png). Whole shifts of several scenarios are best run side by side, one process each
(`--scenarios NAME --runs-only --json results/shift_NAME.json`; `--partial PATH` writes the
record so far every simulated 10 minutes, so a run cut short still says how far it got), then
joined into one table, JSON and picture with `--merge`. Nothing here asserts on wall time.
"""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import datetime
import json
import math
import os
import platform
import sys
import time
from pathlib import Path
from typing import Any, Callable, Iterator

import mujoco
import numpy as np
from rich.console import Console

from cell.runner import build_cell, scenario_with
from cell.scenario import load
from cell.sweep import sweep
from layout_fit import try_layouts, verdict
from run_figures import SHIFT_S, picture, table

BENCH_DIR = Path(__file__).resolve().parent
# The three robot-centred cells with targets, the mobile cell (an arm on a floor track serving
# three machining centres) and the in-line cells with each transfer system (two sealing stations
# on a walking beam, a belt they track, carriers on a free-flow loop); the specification sets the
# last four no target, the table shows "-".
SCENARIOS = ("robot_centred", "robot_centred_double", "robot_centred_2mc", "mobile_rail",
             "in_line_intermittent", "in_line_continuous", "in_line_nonsync")
SWEEP_ARRIVAL_PERIOD_S = 2.0           # faster than any cycle: the belt queue fills
# The speed specification, second round: real-time factor over a whole shift, per cell (the
# default cell's 100 is a shift in at most 288 s).
TARGET_RTF_BY_SCENARIO = {"robot_centred": 100.0, "robot_centred_double": 60.0,
                          "robot_centred_2mc": 50.0}
TARGET_RTF = TARGET_RTF_BY_SCENARIO["robot_centred"]
TARGET_PYTHON_SHARE = 1.0 / 3.0        # everything but mj_step, of the wall time (default cell)
# Scenarios with 1 and 2 machining centres around the robot, the rest as the default cell.
MACHINE_SCENARIOS = {1: "robot_centred", 2: "robot_centred_2mc"}
TARGET_OVERHEAD = 0.15                 # the speed specification: loop at most 15 % over raw mj_step
TARGET_SCALING = 1.9                   # the speed specification: 1 -> 2 workers
REPLAY_S = 600.0                       # the raw mj_step replay: the README's slice
PROGRESS_CHUNK_S = 60.0               # simulated seconds between progress updates
PARTIAL_EVERY_S = 600.0                # simulated seconds between --partial records
# --quick: slices and sweeps small enough for a check in a few minutes.
QUICK = {"slice_s": 120.0, "replay_s": 60.0, "parts": [10], "machines": [1], "sweep_s": 20.0,
         "sweep_runs": 2, "sweep_reps": 1, "layout_s": 10.0}
LAYOUT_RUN_S = 60.0                    # a 3- or 4-machine layout that builds is run this long
SKIP = {"off": False}                  # --no-skip: run.skip_quiescent = false in every run


def _scenario(name: str, sim_s: float, seed: int):
    """The bench's scenario: `name` for sim_s, with skipping off under --no-skip."""
    sc = scenario_with(load(name), 0, sim_s, seed)
    if SKIP["off"]:
        sc = dataclasses.replace(sc, run=dataclasses.replace(sc.run, skip_quiescent=False))
    return sc


@contextlib.contextmanager
def _progress(label: str, total_s: float) -> Iterator[Callable[[float], None]]:
    """A progress bar on stderr for runs longer than a few chunks (simulated seconds done)."""
    if total_s <= 5 * PROGRESS_CHUNK_S:
        yield lambda t: None
        return
    from rich.progress import Progress
    with Progress(transient=True, console=Console(stderr=True)) as bar:
        task = bar.add_task(label, total=total_s)
        yield lambda t: bar.update(task, completed=t)


def _run(name: str, sim_s: float, seed: int = 1, partial: Callable[[dict[str, Any]], None] | None = None,
         **changes: Any) -> dict[str, Any]:
    """Build and run `name` for sim_s; wall-time split and step statistics. `partial`, when given,
    gets the record so far every PARTIAL_EVERY_S simulated seconds."""
    sc = _scenario(name, sim_s, seed)
    if changes:
        sc = dataclasses.replace(sc, arrivals=dataclasses.replace(sc.arrivals, **changes))
    t0 = time.perf_counter()
    cell = build_cell(sc)
    build_s = time.perf_counter() - t0
    sim, d = cell.sim, cell.plant.d
    awake, ncon, scans = [0], [0], [0]

    def count(t: float) -> None:
        awake[0] += d.ntree_awake
        ncon[0] += d.ncon
        scans[0] += 1

    sim.on_scan = count
    w0, c0 = time.perf_counter(), time.process_time()
    with _progress(f"{name} {sim_s:g} s", sim_s) as advance:
        t = 0.0
        while t < sim_s - 1e-9:   # whole minutes of simulated time, then the rest
            t = min(sim_s, t + PROGRESS_CHUNK_S)
            sim.advance(t)
            advance(sim.t)
            if partial is not None and t < sim_s - 1e-9 and \
                    round(t / PROGRESS_CHUNK_S) % round(PARTIAL_EVERY_S / PROGRESS_CHUNK_S) == 0:
                partial(_cpu_figures(_record(name, sc, cell, time.perf_counter() - w0,
                                             time.process_time() - c0, build_s, awake, ncon,
                                             scans)))
    wall, cpu = time.perf_counter() - w0, time.process_time() - c0
    return _cpu_figures(_record(name, sc, cell, wall, cpu, build_s, awake, ncon, scans))


def _cpu_figures(r: dict[str, Any]) -> dict[str, Any]:
    """The Python and physics costs in CPU time: the wall-time split scaled by the run's CPU over
    its wall time. The loop's clocks are wall clocks; on a machine shared with other work the
    process waits for a core, which lengthens physics and Python alike, so the split's shares
    hold while its seconds do not (added to a record that lacks them, e.g. an older file)."""
    if "python_us_per_scan_cpu" not in r:
        busy = min(1.0, r["cpu_s"] / max(r["wall_s"], 1e-9))
        r["cpu_over_wall"] = busy
        r["python_us_per_scan_cpu"] = r["python_us_per_scan"] * busy
        r["physics_us_per_sim_s_cpu"] = r["physics_us_per_sim_s"] * busy
    return r


def _record(name: str, sc: Any, cell: Any, wall: float, cpu: float, build_s: float,
            awake: list[int], ncon: list[int], scans: list[int]) -> dict[str, Any]:
    """The figures of a run so far (see `_run`)."""
    sim = cell.sim
    hooks = sim.wall_hooks_s
    loop = wall - sim.wall_physics_s - sim.wall_io_s - sim.wall_controllers_s - sim.wall_record_s - hooks
    counts = cell.plant.ledger.counts()
    quiet = sim.quiet
    return {"skip_quiescent": quiet is not None,
            "skipped_s": quiet.skipped_s if quiet is not None else 0.0,
            "skipped_steps": quiet.skipped_steps if quiet is not None else 0,
            "scenario": name, "sim_s": sim.t, "wall_s": wall - hooks, "build_s": build_s,
            "rtf": sim.t / (wall - hooks), "cpu_s": cpu, "rtf_cpu": sim.t / max(cpu, 1e-9),
            "steps": sim.steps, "dt_s": cell.plant.m.opt.timestep,
            "scan_s": sc.run.scan_s, "path_period_s": 1.0 / sc.run.path_rate_hz,
            "largest_dt_s": _largest_dt_s(sc.run.scan_s, 1.0 / sc.run.path_rate_hz),
            "split_s": {"physics": sim.wall_physics_s, "controllers": sim.wall_controllers_s,
                        "signals": sim.wall_io_s, "recording": sim.wall_record_s, "loop": loop},
            "us_per_step_physics": sim.wall_physics_s / max(sim.steps - (quiet.skipped_steps if quiet else 0), 1) * 1e6,
            "us_per_scan_logic": (wall - hooks - sim.wall_physics_s) / max(scans[0], 1) * 1e6,
            # The speed specification's two costs: Python (all but mj_step and the coasting) per
            # PLC scan, physics per simulated second; and Python's share of the wall time.
            "python_us_per_scan": (wall - hooks - sim.wall_physics_s) / max(scans[0], 1) * 1e6,
            "physics_us_per_sim_s": sim.wall_physics_s / max(sim.t, 1e-9) * 1e6,
            "python_share": (wall - hooks - sim.wall_physics_s) / max(wall - hooks, 1e-9),
            "scans": scans[0],
            "mean_awake_trees": awake[0] / max(scans[0], 1), "ntree": cell.plant.m.ntree,
            "mean_contacts": ncon[0] / max(scans[0], 1), "parts_completed": counts["parts_completed"],
            "parts_released": counts["parts_released"], "pool": _pool(cell.cmap),
            "events": len(cell.events)}


def _pool(cmap: Any) -> int:
    """Parts the model holds: the pool's bodies, or on the carrier line one part per carrier."""
    bodies = getattr(cmap, "part_bodies", None)
    return len(bodies if bodies is not None else cmap.part_geoms)


def _largest_dt_s(scan_s: float, path_period_s: float) -> float:
    """The largest physics step that divides both the PLC scan and the path-update period (the
    loop requires both to be whole multiples of it): their greatest common divisor, to 1 us."""
    return math.gcd(round(scan_s * 1e6), round(path_period_s * 1e6)) * 1e-6


def _replay(name: str, sim_s: float) -> dict[str, Any]:
    """Raw mj_step on a copy of each state the loop steps from (see the module docstring)."""
    sc = _scenario(name, sim_s, 1)
    cell = build_cell(sc)
    m, sim = cell.plant.m, cell.sim
    shadow = mujoco.MjData(m)
    after = np.empty_like(cell.plant.d.qpos)   # the loop's own state after its last step
    raw, copy = [0.0], [0.0]
    per_step: list[float] = []    # raw s per step of each call
    clock = time.perf_counter

    def step(model: mujoco.MjModel, data: mujoco.MjData, nstep: int = 1) -> None:
        w0 = clock()
        mujoco.mj_copyData(shadow, model, data)
        w1 = clock()
        mujoco.mj_step(model, shadow, nstep=nstep)
        w2 = clock()
        copy[0] += w1 - w0
        raw[0] += w2 - w1
        per_step.append((w2 - w1) / nstep)
        mujoco.mj_step(model, data, nstep=nstep)
        w3 = clock()
        np.copyto(after, data.qpos)
        copy[0] += clock() - w3

    sim.step_fn = step
    w = clock()
    sim.advance(sim_s)
    wall = clock() - w
    # The raw step of the last call's copy against the loop's own step of it, bit for bit (the
    # state at the end of the slice would differ wherever the loop coasted or moved a twin since).
    same = bool((shadow.qpos == after).all())
    # The loop's own run of the same steps: everything but the shadow's copy and raw step.
    loop_s = wall - copy[0] - raw[0]
    stepped = sim.steps - (sim.quiet.skipped_steps if sim.quiet is not None else 0)
    cheapest = sorted(per_step)[len(per_step) // 20] if per_step else 0.0   # 5th percentile
    return {"sim_s": sim.t, "raw_mj_step_s": raw[0], "steps": sim.steps,
            "stepped": stepped, "raw_us_per_step": raw[0] / max(stepped, 1) * 1e6,
            "raw_us_per_step_p05": cheapest * 1e6, "last_state_identical": same,
            "loop_s": loop_s, "loop_over_raw": loop_s / raw[0] if raw[0] > 0 else None,
            # What the loop could reach if everything but mj_step cost nothing: the simulated
            # time over the raw steps' time; and if, besides, every step taken cost no more
            # than the cheapest 5 % of them.
            "physics_ceiling_rtf": sim.t / raw[0] if raw[0] > 0 else None,
            "physics_floor_ceiling_rtf": sim.t / (stepped * cheapest) if cheapest > 0 else None}


def _sweep(workers: int, seeds: list[int], sim_s: float) -> float:
    """Wall time of `workcell sweep` (cell.sweep) over the seeds with `workers` processes."""
    sets = [("run.skip_quiescent", [False])] if SKIP["off"] else []
    w = time.perf_counter()
    sweep("robot_centred", sets, seeds, duration_s=sim_s, workers=workers)
    return time.perf_counter() - w


def _machine() -> dict[str, Any]:
    """The machine the figures were measured on."""
    cpu = ""
    with contextlib.suppress(OSError):
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    return {"cpus": os.cpu_count(), "cpu": cpu, "python": platform.python_version(),
            "mujoco": mujoco.__version__, "platform": platform.platform()}


def _write(results: dict[str, Any], path: Path) -> None:
    """The table on stdout, the JSON at `path` and the picture next to it."""
    table(results)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(results, indent=2))
    picture(results, path.with_suffix(".png"))


def merge(paths: list[Path], out: Path) -> dict[str, Any]:
    """Join the runs of several result files (one scenario each, run side by side) into one."""
    parts = [json.loads(Path(p).read_text()) for p in paths]
    first = parts[0]
    # A --partial file's last run was cut short: it says so (and how far it got, `sim_s`).
    runs = [{**_cpu_figures(r), "partial": bool(res.get("partial")) and i == len(res["runs"]) - 1}
            for res in parts for i, r in enumerate(res["runs"])]
    results = {**first, "runs": runs,
               "merged_from": [str(p) for p in paths],
               "slice_s": max(res["slice_s"] for res in parts),
               "extrapolated": any(res["extrapolated"] for res in parts),
               "date": ", ".join(sorted({res.get("date", "") for res in parts}))}
    for key in ("parts_sweep", "machines_sweep"):
        results[key] = [r for res in parts for r in res.get(key, [])]
    _write(results, out)
    return results


def main(argv: list[str] | None = None) -> dict[str, Any]:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--slice-s", type=float, default=None,
                    help="simulate this many seconds per scenario and extrapolate to the shift "
                         "(default: the whole 8-hour shift)")
    ap.add_argument("--shift", action="store_true", help="simulate the whole 8-hour shift "
                    "(the default; overrides --slice-s)")
    ap.add_argument("--quick", action="store_true",
                    help="a check in a few minutes: " + ", ".join(f"--{k.replace('_', '-')} {v}"
                                                            for k, v in QUICK.items()))
    ap.add_argument("--scenarios", nargs="*", default=list(SCENARIOS))
    ap.add_argument("--replay-s", type=float, default=REPLAY_S,
                    help=f"slice of the raw mj_step replay (default {REPLAY_S:g} s, or the slice "
                         "if shorter)")
    ap.add_argument("--parts", type=int, nargs="*", default=[10, 50, 200])
    ap.add_argument("--machines", type=int, nargs="*", default=sorted(MACHINE_SCENARIOS),
                    help="machining centres around the robot (scenarios of MACHINE_SCENARIOS)")
    ap.add_argument("--sweep-s", type=float, default=60.0, help="simulated seconds per sweep run")
    ap.add_argument("--sweep-runs", type=int, default=4)
    ap.add_argument("--sweep-reps", type=int, default=5, help="alternating 1/2-worker timings")
    ap.add_argument("--layout-s", type=float, default=LAYOUT_RUN_S,
                    help="simulated seconds to run a 3- or 4-machine layout that builds "
                         f"(default {LAYOUT_RUN_S:g})")
    ap.add_argument("--no-skip", action="store_true", help="run.skip_quiescent = false everywhere")
    ap.add_argument("--runs-only", action="store_true",
                    help="only the scenarios' runs (no parts, machines, layouts or sweep)")
    ap.add_argument("--partial", type=Path, default=None,
                    help="write the run so far here every simulated 10 minutes")
    ap.add_argument("--merge", type=Path, nargs="+", default=None,
                    help="join these result files into one table, JSON and picture")
    ap.add_argument("--json", type=Path, default=BENCH_DIR / "results" / "run.json")
    args = ap.parse_args(argv)
    if args.merge:
        return merge(args.merge, args.json)
    if args.quick:
        for key, value in QUICK.items():
            if key != "slice_s" or args.slice_s is None:
                setattr(args, key, value)
    SKIP["off"] = args.no_skip
    whole = (args.shift or args.slice_s is None) and not args.quick
    slice_s = SHIFT_S if whole else args.slice_s
    results: dict[str, Any] = {
        "machine": _machine(),
        "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
        "command": "python bench/run.py " + " ".join(argv if argv is not None else sys.argv[1:]),
        "slice_s": slice_s, "extrapolated": not whole, "skip_quiescent": not args.no_skip,
        "targets": {"rtf": TARGET_RTF, "rtf_by_scenario": dict(TARGET_RTF_BY_SCENARIO),
                    "python_share": TARGET_PYTHON_SHARE, "loop_overhead": TARGET_OVERHEAD,
                    "scaling": TARGET_SCALING},
        "runs": [], "parts_sweep": [], "machines_sweep": []}

    def partial(record: dict[str, Any]) -> None:
        args.partial.parent.mkdir(parents=True, exist_ok=True)
        tmp = args.partial.with_suffix(".tmp")   # whole or not at all, for a reader meanwhile
        tmp.write_text(json.dumps({**results, "runs": results["runs"] + [record],
                                   "partial": True}, indent=2))
        tmp.replace(args.partial)

    for name in args.scenarios:
        r = _run(name, slice_s, partial=partial if args.partial is not None else None)
        rep = _replay(name, min(args.replay_s, slice_s))
        r["replay"] = rep
        # Full loop (physics, controllers, signals) against raw mj_step over the same steps
        # from the same states, both timed in the replay run.
        r["loop_over_raw"] = rep["loop_over_raw"]
        r["shift_wall_s"] = SHIFT_S / r["rtf"]
        results["runs"].append(r)
    if args.runs_only:
        _write(results, args.json)
        return results
    for n in args.parts:
        r = _run("robot_centred", min(args.sweep_s * 2, slice_s), max_queue=n,
                 kind="periodic", period_s=SWEEP_ARRIVAL_PERIOD_S)
        r["parts"] = n
        results["parts_sweep"].append(r)
    for n in args.machines:
        if n not in MACHINE_SCENARIOS:
            raise SystemExit(f"bench/run.py: --machines {n}: no scenario with {n} machines "
                             f"(there are: {sorted(MACHINE_SCENARIOS)})")
        r = _run(MACHINE_SCENARIOS[n], min(args.sweep_s * 2, slice_s))
        r["machines"] = n
        results["machines_sweep"].append(r)
    # Three and four machines around one arm6: what building (and running) those layouts says.
    results["layouts"] = [try_layouts(n, args.layout_s) for n in (3, 4)]
    results["machines_note"] = " ".join(verdict(r) for r in results["layouts"])
    seeds = list(range(1, args.sweep_runs + 1))
    load_avg = os.getloadavg()[0]   # other processes on the machine share the cores
    # The cores' speed drifts on this kind of machine (a virtual one: +-20 % within a minute), so
    # 1 and 2 workers are timed in alternation, every other pair in the other order (a steady
    # drift then favours neither), and the speed-up is the median of the pairs.
    pairs = []
    for rep in range(args.sweep_reps):
        if rep % 2:
            w2 = _sweep(2, seeds, args.sweep_s)
            w1 = _sweep(1, seeds, args.sweep_s)
        else:
            w1 = _sweep(1, seeds, args.sweep_s)
            w2 = _sweep(2, seeds, args.sweep_s)
        pairs.append((w1, w2))
    ratios = sorted(w1 / w2 for w1, w2 in pairs)
    results["scaling"] = {"runs": len(seeds), "sim_s": args.sweep_s,
                          "wall_1_s": [w1 for w1, _ in pairs], "wall_2_s": [w2 for _, w2 in pairs],
                          "speedups": [w1 / w2 for w1, w2 in pairs],
                          "speedup": ratios[len(ratios) // 2] if ratios else None,
                          "loadavg": load_avg}
    _write(results, args.json)
    return results


if __name__ == "__main__":
    main()
