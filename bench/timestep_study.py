"""Timestep convergence of the cell: what the physics step changes in what the cell reports.

    python bench/timestep_study.py [--scenario robot_centred] [--sim-s 150] [--dt-ms 0.5 1 2 4]
                                   [--scan-s 0.012] [--path-rate-hz 250] [--json PATH]

The same scenario is run with each MuJoCo timestep, every other setting equal: one PLC scan and
one path-update period that every step divides (by default a 12 ms scan and the 4 ms, 250 Hz path
update, so 4 ms is possible), quiescent-time skipping as the scenario has it. Against the 1 ms run
(the reference) it compares:
- the completion time of each finished part and the steady cycle time (the report's);
- the grasp time of every grasp: from each rising edge of `<robot>.<tool>.close` to the next
  rising edge of `<robot>.<tool>.grasp_ok` (the signal log);
- the events (kind and detail must be the same; their times may move);
- the contact forces on the parts, sampled at every scan with mj_contactForce: the squeeze of a
  held part between the robot's pads (sum of the normal forces between the part and the robot's
  geoms), mean and peak over the scans that hold a part, and the peak normal force on any part;
- the servo tracking error of the arm at every scan: |setpoint - measured joint| (rad), the
  largest and the RMS over the scans of the whole run;
and the wall time (real-time factor) of each run. Writes a table on stdout and the figures as
JSON (bench/results/timestep_study.json). Nothing here asserts on wall time.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import time
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
from rich.console import Console
from rich.table import Table

from cell.compose.cell import build_cell
from cell.report.production import cycle_times
from cell.runner import scenario_with
from cell.scenario import load

BENCH_DIR = Path(__file__).resolve().parent
DT_MS = (0.5, 1.0, 2.0, 4.0)
REFERENCE_DT_MS = 1.0
SCAN_S = 0.012          # a scan that 0.5, 1, 2 and 4 ms all divide
PATH_RATE_HZ = 250.0    # a 4 ms path period: the cell's own
SIM_S = 150.0           # seven parts of robot_centred (about 19 s a cycle after the first)


def _grasp_times(changes: list[tuple[float, str, Any]], robot: str, tools: list[str]) -> list[float]:
    """Seconds from each close edge of a gripper to its next grasp_ok edge, in log order."""
    out: list[float] = []
    t_close: dict[str, float | None] = {tool: None for tool in tools}
    for t, name, value in changes:
        for tool in tools:
            if name == f"{robot}.{tool}.close" and value:
                t_close[tool] = t
            elif name == f"{robot}.{tool}.grasp_ok" and value and t_close[tool] is not None:
                out.append(t - t_close[tool])
                t_close[tool] = None
    return out


def run_one(name: str, dt_s: float, sim_s: float, scan_s: float, path_rate_hz: float) -> dict[str, Any]:
    """Run `name` with timestep dt_s; the figures of the module docstring."""
    sc = scenario_with(load(name), 0, sim_s, 1)
    sc = dataclasses.replace(sc, run=dataclasses.replace(
        sc.run, physics_dt_s=dt_s, scan_s=scan_s, path_rate_hz=path_rate_hz))
    cell = build_cell(sc)
    m, d, cmap = cell.plant.m, cell.plant.d, cell.cmap
    is_part = np.zeros(m.ngeom, dtype=bool)
    is_part[np.asarray(cmap.part_geoms)] = True
    is_robot = np.isin(m.geom_bodyid, sorted(cmap.robot_bodies))
    qadr, act = np.asarray(cmap.robot_qpos), np.asarray(cmap.robot_act)
    force6 = np.zeros(6)
    squeeze: list[float] = []
    peak_part = [0.0]
    err_max, err_sq, n_err = [0.0], [0.0], [0]

    def sample(t: float) -> None:
        e = np.abs(d.ctrl[act] - d.qpos[qadr])
        err_max[0] = max(err_max[0], float(e.max()))
        err_sq[0] += float(e @ e) / len(e)
        n_err[0] += 1
        held = 0.0
        for i in range(d.ncon):
            g1, g2 = d.contact.geom[i]
            if not (is_part[g1] or is_part[g2]):
                continue
            mujoco.mj_contactForce(m, d, i, force6)
            fn = abs(float(force6[0]))
            peak_part[0] = max(peak_part[0], fn)
            if is_robot[g1] or is_robot[g2]:
                held += fn
        if held > 0.0:
            squeeze.append(held)

    cell.sim.on_scan = sample
    w = time.perf_counter()
    cell.sim.advance(sim_s)
    wall = time.perf_counter() - w - cell.sim.wall_hooks_s
    ledger = cell.plant.ledger
    done = sorted(p.completed_s for p in ledger.parts if p.completed_s is not None)
    ct = cycle_times(ledger)
    tools = list(cmap.tools)
    return {"dt_ms": dt_s * 1e3, "sim_s": cell.sim.t, "wall_s": wall, "rtf": cell.sim.t / wall,
            "completed_s": done, "cycle_times_s": ct,
            "steady_cycle_s": float(np.mean(ct[1:])) if len(ct) > 1 else None,
            "grasp_times_s": _grasp_times(cell.image.changes, sc.robot.name, tools),
            "events": [(e["t"], e["kind"], e["detail"]) for e in cell.events],
            "squeeze_mean_n": float(np.mean(squeeze)) if squeeze else 0.0,
            "squeeze_peak_n": float(np.max(squeeze)) if squeeze else 0.0,
            "part_force_peak_n": peak_part[0],
            "tracking_max_rad": err_max[0],
            "tracking_rms_rad": float(np.sqrt(err_sq[0] / max(n_err[0], 1)))}


def _max_shift(a: list[float], b: list[float]) -> float | None:
    """Largest |a_i - b_i| over the pairs both have; None when the counts differ."""
    if len(a) != len(b):
        return None
    return float(np.max(np.abs(np.subtract(a, b)))) if a else 0.0


def compare(runs: list[dict[str, Any]], reference_dt_ms: float = REFERENCE_DT_MS) -> list[dict[str, Any]]:
    """Each run against the reference run: shifts of completions, cycle, grasps, events."""
    ref = next(r for r in runs if r["dt_ms"] == reference_dt_ms)
    out = []
    for r in runs:
        same_events = [e[1:] for e in r["events"]] == [e[1:] for e in ref["events"]]
        out.append({
            "dt_ms": r["dt_ms"], "rtf": r["rtf"], "parts": len(r["completed_s"]),
            "completion_shift_max_s": _max_shift(r["completed_s"], ref["completed_s"]),
            "steady_cycle_s": r["steady_cycle_s"],
            "steady_cycle_shift_s": (None if r["steady_cycle_s"] is None or ref["steady_cycle_s"] is None
                                     else r["steady_cycle_s"] - ref["steady_cycle_s"]),
            "grasp_mean_s": float(np.mean(r["grasp_times_s"])) if r["grasp_times_s"] else None,
            "grasp_shift_max_s": _max_shift(r["grasp_times_s"], ref["grasp_times_s"]),
            "same_events": same_events,
            "event_shift_max_s": (_max_shift([e[0] for e in r["events"]], [e[0] for e in ref["events"]])
                                  if same_events else None),
            "squeeze_mean_n": r["squeeze_mean_n"], "squeeze_peak_n": r["squeeze_peak_n"],
            "part_force_peak_n": r["part_force_peak_n"],
            "tracking_max_rad": r["tracking_max_rad"], "tracking_rms_rad": r["tracking_rms_rad"]})
    return out


def _fmt(x: float | None, spec: str) -> str:
    return "-" if x is None else format(x, spec)


def _table(rows: list[dict[str, Any]], title: str) -> None:
    t = Table(title=title)
    for col in ("dt ms", "RTF", "parts", "completion shift s", "steady cycle s", "cycle shift s",
                "grasp s", "grasp shift s", "events", "event shift s", "squeeze N (peak)",
                "part peak N", "tracking max mrad", "tracking rms mrad"):
        t.add_column(col, justify="right")
    for r in rows:
        t.add_row(f"{r['dt_ms']:g}", f"{r['rtf']:.1f}", str(r["parts"]),
                  _fmt(r["completion_shift_max_s"], ".3f"), _fmt(r["steady_cycle_s"], ".3f"),
                  _fmt(r["steady_cycle_shift_s"], "+.3f"), _fmt(r["grasp_mean_s"], ".3f"),
                  _fmt(r["grasp_shift_max_s"], ".3f"), "same" if r["same_events"] else "differ",
                  _fmt(r["event_shift_max_s"], ".3f"),
                  f"{r['squeeze_mean_n']:.1f} ({r['squeeze_peak_n']:.0f})",
                  f"{r['part_force_peak_n']:.0f}", f"{1e3 * r['tracking_max_rad']:.2f}",
                  f"{1e3 * r['tracking_rms_rad']:.3f}")
    Console(width=200).print(t)


def main(argv: list[str] | None = None) -> dict[str, Any]:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default="robot_centred")
    ap.add_argument("--sim-s", type=float, default=SIM_S)
    ap.add_argument("--dt-ms", type=float, nargs="+", default=list(DT_MS))
    ap.add_argument("--scan-s", type=float, default=SCAN_S)
    ap.add_argument("--path-rate-hz", type=float, default=PATH_RATE_HZ)
    ap.add_argument("--json", type=Path, default=BENCH_DIR / "results" / "timestep_study.json")
    args = ap.parse_args(argv)
    if REFERENCE_DT_MS not in args.dt_ms:
        raise SystemExit(f"bench/timestep_study.py: --dt-ms must include the {REFERENCE_DT_MS:g} ms reference")
    runs = [run_one(args.scenario, dt * 1e-3, args.sim_s, args.scan_s, args.path_rate_hz)
            for dt in args.dt_ms]
    rows = compare(runs)
    _table(rows, f"{args.scenario}: timestep against {REFERENCE_DT_MS:g} ms ({args.sim_s:g} s, "
                 f"scan {1e3 * args.scan_s:g} ms, path {1e3 / args.path_rate_hz:g} ms)")
    result = {"scenario": args.scenario, "sim_s": args.sim_s, "scan_s": args.scan_s,
              "path_rate_hz": args.path_rate_hz, "reference_dt_ms": REFERENCE_DT_MS,
              "rows": rows, "runs": runs}
    args.json.parent.mkdir(parents=True, exist_ok=True)
    args.json.write_text(json.dumps(result, indent=2))
    return result


if __name__ == "__main__":
    main()
