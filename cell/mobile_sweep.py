"""The mobile cell over the number of machines: where the one robot on the track saturates.

`machines_variant(scenario, n)` is the scenario with n machining centres along the track, each
like the first, at the pitch of the first two (a cell of one keeps its first), the travel
lengthened to reach the last. `sweep_machines` runs one variant per count (in worker processes,
rows in count order) and keeps its steady throughput, the robot's and the machines' busy shares
and the run's interference estimate n = (Tm + Ts) / (Ts + Tr) (cell.report.mobile). The robot is
the bottleneck from `simulated_optimum(rows)` on: the fewest machines whose throughput reaches
SATURATION of the highest. `draw(rows, png)` plots it.

    python bench/mobile_machines.py --png docs/mobile_machines.png
"""

from __future__ import annotations

import dataclasses
import math
import multiprocessing as mp
from pathlib import Path
from typing import Any

from cell.errors import ScenarioError
from cell.scenario import Scenario, load

# Throughput within this share of the sweep's highest counts as saturated (the robot's limit):
# the steady cycle of a short run moves by about a scan and a part's arrival, a few per cent.
SATURATION = 0.95
MAX_MACHINES = 12


def machines_variant(scenario: Scenario, n: int) -> Scenario:
    """`scenario` (layout = mobile) with `n` machining centres along its track."""
    if not scenario.mobile:
        raise ScenarioError(f"{scenario.source or scenario.name}: layout: the machine-count sweep "
                            "is for the mobile cell; expected layout = \"mobile\"")
    if not 1 <= n <= MAX_MACHINES:
        raise ScenarioError(f"machines: expected 1 to {MAX_MACHINES} machines, got {n}")
    mcs = scenario.all_machines
    if len(mcs) < 2 and n > 1:
        raise ScenarioError(f"{scenario.source or scenario.name}: machines: expected two or more "
                            "[[machines]] to take the pitch along the track from")
    first = mcs[0]
    step = [b - a for a, b in zip(first.xyz, mcs[1].xyz)] if len(mcs) > 1 else [0.0, 0.0, 0.0]
    machines = tuple(dataclasses.replace(first, name=f"mc{k + 1}",
                                         xyz=tuple(c + k * s for c, s in zip(first.xyz, step)))
                     for k in range(n))
    rail = scenario.rail
    along = rail.length_m
    for mc in machines:   # the track reaches the last machine
        dx, dy = mc.xyz[0] - rail.start_xy[0], mc.xyz[1] - rail.start_xy[1]
        yaw = math.radians(rail.yaw_deg)
        along = max(along, dx * math.cos(yaw) + dy * math.sin(yaw))
    return dataclasses.replace(scenario, name=f"{scenario.name}_{n}mc", machines=machines,
                               machine=machines[0],
                               rail=dataclasses.replace(rail, length_m=round(along, 6)))


def run_count(args: tuple[str, int, float, int]) -> dict[str, Any]:
    """One point: the variant with n machines run for `duration_s` (seed `seed`), its figures."""
    from cell.runner import build_cell, run_cell
    path, n, duration_s, seed = args
    base = load(path)
    sc = machines_variant(base, n)
    sc = dataclasses.replace(sc, run=dataclasses.replace(sc.run, parts=0, duration_s=duration_s,
                                                         seed=seed))
    report = run_cell(build_cell(sc), 0, duration_s)
    util = report["utilization"]
    robot = util.get(sc.robot.name, {})
    machines = [util.get(mc.name, {}).get("busy", 0.0) for mc in sc.all_machines]
    mobile = report["mobile"]
    return {"machines": n, "throughput_per_hour": report["throughput_per_hour"],
            "parts_completed": report["parts_completed"], "cycle_time_s": report["cycle_time_s"]["mean"],
            "robot_busy": robot.get("busy", 0.0), "machine_busy": sum(machines) / len(machines),
            "contacts": len(report["contacts"]),
            **{k: mobile[k] for k in ("automatic_time_s", "service_time_s",
                                      "repositioning_time_s", "interference_n", "travel_time_s")},
            "sim_time_s": report["sim_time_s"], "wall_time_s": report["wall_time_s"]}


def sweep_machines(path: str, counts: list[int], duration_s: float, seed: int = 1,
                   workers: int = 1) -> list[dict[str, Any]]:
    """One run per machine count, in `workers` processes; rows in the order of `counts`."""
    for n in counts:
        machines_variant(load(path), n)   # every point checked before anything runs
    tasks = [(path, n, duration_s, seed) for n in counts]
    if workers <= 1:
        rows = [run_count(t) for t in tasks]
    else:
        ctx = mp.get_context("fork" if "fork" in mp.get_all_start_methods() else "spawn")
        with ctx.Pool(min(workers, len(tasks))) as pool:
            rows = pool.map(run_count, tasks)
    return rows


def simulated_optimum(rows: list[dict[str, Any]], saturation: float = SATURATION) -> int:
    """The fewest machines whose throughput reaches `saturation` of the sweep's highest."""
    best = max(r["throughput_per_hour"] for r in rows)
    return min(r["machines"] for r in rows if r["throughput_per_hour"] >= saturation * best)


def format_rows(rows: list[dict[str, Any]]) -> str:
    """The sweep as a table, with the simulated optimum and the interference estimates."""
    lines = ["machines  parts/h  robot busy  machine busy  Tm s   Ts s   Tr s   n estimate"]
    for r in rows:
        def f(key: str, fmt: str) -> str:
            return "-" if r[key] is None else format(r[key], fmt)
        lines.append(f"{r['machines']:>8}  {r['throughput_per_hour']:7.1f}  "
                     f"{r['robot_busy']:10.2f}  {r['machine_busy']:12.2f}  "
                     f"{f('automatic_time_s', '5.1f')}  {f('service_time_s', '5.1f')}  "
                     f"{f('repositioning_time_s', '5.1f')}  {f('interference_n', '10.2f')}")
    lines.append(f"simulated optimum: {simulated_optimum(rows)} machines (throughput within "
                 f"{SATURATION:.0%} of the highest)")
    return "\n".join(lines)


def draw(rows: list[dict[str, Any]], png: str | Path, title: str = "") -> Path:
    """Throughput and busy shares over the number of machines, the simulated optimum and the
    interference estimate from the times measured in the optimum's run."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    path = Path(png)
    ns = [r["machines"] for r in rows]
    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.plot(ns, [r["throughput_per_hour"] for r in rows], "o-", color="tab:blue",
            label="throughput (parts/h)")
    ax.set_xlabel("machines served by the robot on the track")
    ax.set_ylabel("parts per hour")
    ax2 = ax.twinx()
    ax2.plot(ns, [r["robot_busy"] for r in rows], "s--", color="tab:red", label="robot busy")
    ax2.plot(ns, [r["machine_busy"] for r in rows], "^--", color="tab:green",
             label="machine busy (mean)")
    ax2.set_ylim(0, 1.05)
    ax2.set_ylabel("busy share")
    best = simulated_optimum(rows)
    ax.axvline(best, color="grey", ls=":", label=f"simulated optimum: {best}")
    n_est = next(r["interference_n"] for r in rows if r["machines"] == best)
    if n_est is not None:   # the estimate from the times measured in the optimum's own run
        ax.axvline(n_est, color="tab:purple", ls="-.",
                   label=f"(Tm + Ts) / (Ts + Tr) = {n_est:.2f} (run with {best})")
    lines = ax.get_legend_handles_labels()
    lines2 = ax2.get_legend_handles_labels()
    ax.legend(lines[0] + lines2[0], lines[1] + lines2[1], loc="lower right", fontsize=8)
    ax.set_xticks(ns)
    ax.set_title(title or "Mobile work cell: the optimum number of machines", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
