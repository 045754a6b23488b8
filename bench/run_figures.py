"""The benchmark's figures as a table on the terminal and a picture (bench/run.py's results).

A table of the whole runs (real-time factor, Python and physics costs, the wall-time split,
coasting), the ceilings the raw mj_step replay gives, the cost as parts and machines are added
and the sweep's scaling; the picture shows the same per simulated minute (bench/results/run.png).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from rich.console import Console

SHIFT_S = 28_800.0                     # an 8-hour shift, s (the speed specification)


def table(results: dict[str, Any]) -> None:
    from rich.table import Table
    con = Console(width=250)
    t = Table(title=f"workcell speed ({results['machine']['cpus']} cpus, "
                    f"{'whole shift' if not results['extrapolated'] else 'slice'} "
                    f"{results['slice_s']:g} s, {results.get('date', '')})")
    t.add_column("scenario", no_wrap=True)
    for col in ("sim s", "RTF", "RTF cpu", "shift wall s", "shift cpu s", "target",
                "parts done", "py us/scan cpu",
                "phys us/sim s cpu", "py share", "physics", "controllers", "signals", "recording",
                "loop", "us/step phys", "ceiling RTF", "awake trees", "contacts", "skipped"):
        t.add_column(col, justify="right")
    for r in results["runs"]:
        sp = r["split_s"]
        tot = r["wall_s"]
        pct = {k: f"{100 * v / tot:.0f} %" for k, v in sp.items()}
        target = results["targets"]["rtf_by_scenario"].get(r["scenario"])
        # A run shorter than the shift: cut short (a --partial record) or a slice extrapolated.
        short = " (cut short)" if r.get("partial") else (
            " (slice)" if r["sim_s"] < SHIFT_S - 1.0 else "")
        t.add_row(r["scenario"] + short, f"{r['sim_s']:.0f}", f"{r['rtf']:.1f}",
                  f"{r['rtf_cpu']:.1f}", f"{SHIFT_S / r['rtf']:.0f}",
                  f"{SHIFT_S / r['rtf_cpu']:.0f}", "-" if target is None else f"{target:g}",
                  str(r["parts_completed"]),
                  f"{r['python_us_per_scan_cpu']:.0f}", f"{r['physics_us_per_sim_s_cpu']:.0f}",
                  f"{100 * r['python_share']:.0f} %", pct["physics"],
                  pct["controllers"], pct["signals"], pct["recording"], pct["loop"],
                  f"{r['us_per_step_physics']:.1f}", _ceiling(r.get("replay", {})),
                  f"{r['mean_awake_trees']:.1f}/{r['ntree']}", f"{r['mean_contacts']:.1f}",
                  f"{100 * r['skipped_s'] / r['sim_s']:.0f} %" if r["skip_quiescent"] else "off")
    con.print(t)
    for r in results["runs"]:
        targets = results["targets"]
        con.print(_verdict(r, targets["rtf_by_scenario"].get(r["scenario"])))
    if not results["parts_sweep"] and not results["machines_sweep"] and "scaling" not in results:
        return   # --runs-only or a merge: the whole-run table alone
    s = Table(title="cost as the work grows (parts in the system)")
    for col in ("parts (pool)", "released", "RTF", "us/step phys", "us/scan logic", "awake trees", "contacts"):
        s.add_column(col, justify="right")
    for r in results["parts_sweep"]:
        s.add_row(f"{r['parts']} ({r['pool']})", str(r["parts_released"]), f"{r['rtf']:.1f}",
                  f"{r['us_per_step_physics']:.1f}", f"{r['us_per_scan_logic']:.0f}",
                  f"{r['mean_awake_trees']:.1f}/{r['ntree']}", f"{r['mean_contacts']:.1f}")
    con.print(s)
    m = Table(title="cost as the work grows (machines served by the robot)")
    for col in ("machines", "parts done", "parts/h", "RTF", "us/step phys", "us/scan logic",
                "awake trees", "contacts", "skipped"):
        m.add_column(col, justify="right")
    for r in results["machines_sweep"]:
        m.add_row(str(r["machines"]), str(r["parts_completed"]),
                  f"{3600.0 * r['parts_completed'] / r['sim_s']:.0f}", f"{r['rtf']:.1f}",
                  f"{r['us_per_step_physics']:.1f}", f"{r['us_per_scan_logic']:.0f}",
                  f"{r['mean_awake_trees']:.1f}/{r['ntree']}", f"{r['mean_contacts']:.1f}",
                  f"{100 * r['skipped_s'] / r['sim_s']:.0f} %" if r["skip_quiescent"] else "off")
    con.print(m)
    con.print(results.get("machines_note", ""))
    sc = results.get("scaling")
    if not sc or not sc["speedups"]:
        return
    each = ", ".join(f"{a:.1f}/{b:.1f} s" for a, b in zip(sc["wall_1_s"], sc["wall_2_s"]))
    con.print(f"sweep of {sc['runs']} runs x {sc['sim_s']:g} s, 1/2 workers: {each}: median "
              f"{sc['speedup']:.2f}x (of {', '.join(f'{r:.2f}' for r in sc['speedups'])}; load "
              f"average at start {sc['loadavg']:.2f})")


def _ceiling(rep: dict[str, Any]) -> str:
    a, b = rep.get("physics_ceiling_rtf"), rep.get("physics_floor_ceiling_rtf")
    return "-" if a is None else f"{a:.0f}" + ("" if b is None else f" ({b:.0f})")


def _verdict(r: dict[str, Any], target: float | None) -> str:
    """Whether the target real-time factor is within reach of the physics alone (a cell without
    a target, the mobile one: the ceiling alone)."""
    rep = r.get("replay", {})
    a, b = rep.get("physics_ceiling_rtf"), rep.get("physics_floor_ceiling_rtf")
    if not rep:
        return f"{r['scenario']}: cut short before the raw mj_step replay"
    if a is None or b is None:
        return f"{r['scenario']}: no physics step taken in the replay"
    return (f"{r['scenario']}: raw mj_step alone, the loop at no cost: RTF {a:.0f} over the "
            f"replay's {rep['sim_s']:g} s ({rep['raw_us_per_step']:.0f} us per step taken, "
            f"{rep['stepped']} steps); RTF {b:.0f} if every step cost the cheapest 5 % "
            f"({rep['raw_us_per_step_p05']:.0f} us). Step {1e3 * r['dt_s']:g} ms; the largest "
            f"that divides the {1e3 * r['scan_s']:g} ms scan and the "
            f"{1e3 * r['path_period_s']:g} ms path period: {1e3 * r['largest_dt_s']:g} ms."
            + ("" if target is None else
               f" Target {target:g}: {'within' if max(a, b) >= target else 'beyond'} reach of "
               "the physics."))


def picture(results: dict[str, Any], path: Path) -> None:
    """The results as a PNG: per scenario, CPU seconds per simulated minute split by where they
    go (the wall split scaled by CPU over wall, as the table's CPU figures are), against raw
    mj_step; and, with the parts and machines sweeps, the cost per simulated minute as they grow."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    sweeps = bool(results["parts_sweep"] or results["machines_sweep"])
    if sweeps:
        fig, (ax, bx, cx) = plt.subplots(1, 3, figsize=(15, 4.6), width_ratios=(1.3, 1, 0.8))
    else:   # --runs-only or a merge of shifts: the runs alone
        fig, ax = plt.subplots(figsize=(9, 4.6))
    parts = ("physics", "controllers", "signals", "recording", "loop")
    colours = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:gray")
    runs = results["runs"]
    names = [r["scenario"] for r in runs]
    bottom = [0.0] * len(runs)
    for key, colour in zip(parts, colours):
        vals = [60.0 * r["split_s"][key] * r.get("cpu_over_wall", 1.0) / r["sim_s"] for r in runs]
        ax.bar(names, vals, bottom=bottom, color=colour, label=key)
        bottom = [b + v for b, v in zip(bottom, vals)]
    # Raw mj_step for the same work: the bar over the loop/raw ratio timed on the same steps.
    # (none for a run cut short before its replay).
    replayed = [(n, top / r["loop_over_raw"]) for n, r, top in zip(names, runs, bottom)
                if r.get("loop_over_raw")]
    ax.scatter([n for n, _ in replayed], [y for _, y in replayed], marker="_", s=900,
               color="black", zorder=3, label="raw mj_step, same steps")
    for x, (r, top) in enumerate(zip(runs, bottom)):
        ax.annotate(f"RTF {r.get('rtf_cpu', r['rtf']):.1f}", (x, top), ha="center", va="bottom",
                    fontsize=8)
    for x, r in enumerate(runs):   # each cell's target real-time factor
        target = results["targets"]["rtf_by_scenario"].get(r["scenario"])
        if target is not None:
            ax.plot([x - 0.4, x + 0.4], [60.0 / target] * 2, color="tab:purple", ls="--", lw=1,
                    label="target" if x == 0 else None)
    ax.set_ylabel("CPU s per simulated minute")
    ax.tick_params(axis="x", labelrotation=25, labelsize=8)
    short = any(r["sim_s"] < SHIFT_S - 1.0 for r in runs)
    ax.set_title(f"where the time goes ({'runs of up to' if short else 'shifts of'} "
                 f"{results['slice_s']:g} s)")
    ax.set_ylim(0.0, 1.7 * max(bottom))   # room for the legend above the bars
    ax.legend(fontsize=8, loc="upper left", ncol=2)
    if not sweeps:
        fig.tight_layout()
        fig.savefig(path, dpi=110)
        plt.close(fig)
        return
    _cost_panel(bx, results["parts_sweep"], "parts",
                "parts in the system (belt queue, arrivals every 2 s)", "cost as the work grows",
                log=True)
    _cost_panel(cx, results["machines_sweep"], "machines", "machines served by the robot",
                "cost as machines are added")
    for r in results["machines_sweep"]:
        cx.annotate(f"{3600.0 * r['parts_completed'] / r['sim_s']:.0f} parts/h",
                    (r["machines"], 60.0 / r["rtf"]), textcoords="offset points",
                    xytext=(0, 6), ha="center", fontsize=8)
    if results["machines_sweep"]:
        n = [r["machines"] for r in results["machines_sweep"]]
        cx.set_xlim(min(n) - 0.5, max(n) + 0.5)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _cost_panel(ax: Any, rows: list[dict[str, Any]], key: str, xlabel: str, title: str,
                log: bool = False) -> None:
    """Wall seconds per simulated minute, whole loop and physics, against `row[key]`."""
    if log:
        ax.set_xscale("log")
    if rows:
        n = [r[key] for r in rows]
        ax.plot(n, [60.0 / r["rtf"] for r in rows], "o-", label="whole loop")
        ax.plot(n, [60.0 * r["split_s"]["physics"] / r["sim_s"] for r in rows], "s--",
                label="physics")
        ax.set_xticks(n, [str(k) for k in n])
        ax.legend(fontsize=8)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("wall s per simulated minute")
    ax.set_title(title)
