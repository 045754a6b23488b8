"""The report as text for a terminal (what `workcell run` prints): tables and summary lines.

Sections that are always in the report but hold nothing for this cell print one line
(`safety: not enabled`).
"""

from __future__ import annotations

import io
from typing import Any

from rich.console import Console
from rich.table import Table

# Interlocks waited at for less than this are listed on one line, not in the table, s (one
# PLC scan at the fastest scan period of the schema, run.scan_s >= 1 ms).
WAIT_SHOWN_S = 0.001


def _value(v: Any) -> str:
    """A scalar of a report section as text: floats to two decimals."""
    return f"{v:.2f}" if isinstance(v, float) else "-" if v is None else str(v)


def _fmt(x: float | None, unit: str = "", digits: int = 2) -> str:
    return "-" if x is None else f"{x:.{digits}f}{unit}"


def format_report(r: dict[str, Any]) -> str:
    """The report as text tables for a terminal."""
    buf = io.StringIO()
    con = Console(file=buf, width=100, force_terminal=False, color_system=None)
    con.print(f"workcell report: {r['scenario']}")
    con.print(f"parts released {r['parts_released']}, completed {r['parts_completed']}, "
              f"in process {r['parts_in_process']}, waiting {r['parts_waiting']}, "
              f"scrapped {r['parts_scrapped']}"
              + (f", missed {r['parts_missed']}" if r.get("parts_missed") else ""))
    ct = r["cycle_time_s"]
    t = Table(title="cycle time (s)", show_edge=False)
    for col in ("mean", "p50", "p95", "min", "max", "analytic"):
        t.add_column(col, justify="right")
    t.add_row(*[_fmt(ct[k]) for k in ("mean", "p50", "p95", "min", "max")],
              _fmt(r["analytic_cycle_time_s"]))
    con.print(t)
    con.print(f"first part {_fmt(r['first_part_s'], ' s')}; throughput "
              f"{_fmt(r['throughput_per_hour'], ' parts/h', 1)} (steady), "
              f"{_fmt(r['throughput_run_per_hour'], ' parts/h', 1)} over the run")
    u = Table(title="utilization (fraction of the run)", show_edge=False)
    for col in ("device", "busy", "idle", "blocked", "starved"):
        u.add_column(col, justify="right" if col != "device" else "left")
    for name, row in r["utilization"].items():
        u.add_row(name, *[_fmt(row.get(k), digits=3) for k in ("busy", "idle", "blocked", "starved")])
    con.print(u)
    w = Table(title="waits at interlocks (s)", show_edge=False)
    w.add_column("interlock")
    w.add_column("total", justify="right")
    waits = sorted(r["interlock_waits_s"].items(), key=lambda kv: (-kv[1], kv[0]))
    for name, s in waits:
        if s >= WAIT_SHOWN_S:
            w.add_row(name, _fmt(s))
    con.print(w)
    unused = [name for name, s in waits if s < WAIT_SHOWN_S]
    if unused:
        con.print("no wait at: " + ", ".join(unused))
    br = r.get("analytic_breakdown_s", {})
    if br:
        con.print("analytic (element-time) estimate: " + ", ".join(f"{k} {v:.2f}" for k, v in br.items()))
        steady = ct["mean"] is not None and r["parts_completed"] >= 2   # not the start-up alone
        gap = ct["mean"] - r["analytic_cycle_time_s"] if steady else None
        if gap is not None:
            con.print(f"simulated minus analytic: {gap:+.2f} s per cycle (I/O handshakes, scan "
                      "latency, sensor dwell, grasp sensing, waits at interlocks)")
    for key in ("safety", "faults"):
        section = r.get(key)
        if not section:
            continue
        if section.get("enabled") is False:
            con.print(f"{key}: not enabled")
            continue
        con.print(f"{key}: " + ", ".join(f"{k} {_value(v)}" for k, v in section.items()
                                         if k != "enabled" and not isinstance(v, (list, dict))))
    mobile = r.get("mobile") or {}
    if mobile.get("rail"):   # a robot on a floor track
        waits = mobile["machine_wait_for_robot_s"]
        con.print(f"mobile: rail {mobile['rail']}, travel {_fmt(mobile['travel_time_s'], ' s')} "
                  f"({_fmt(mobile['travel_share'], digits=3)} of the run, "
                  f"{mobile['track_moves']} moves, {_fmt(mobile['track_distance_m'], ' m')}); "
                  "machines waiting for the robot "
                  + ", ".join(f"{k} {v:.1f} s" for k, v in waits.items()))
        con.print(f"machine interference: Tm {_fmt(mobile['automatic_time_s'], ' s')}, "
                  f"Ts {_fmt(mobile['service_time_s'], ' s')}, "
                  f"Tr {_fmt(mobile['repositioning_time_s'], ' s')}: n = (Tm + Ts) / (Ts + Tr) "
                  f"= {_fmt(mobile['interference_n'])} machines for {mobile['machines']} here "
                  "(the simulated optimum: python bench/mobile_machines.py)")
    if r.get("stations"):   # an in-line cell
        _print_line(con, r)
    con.print(f"simulated {r['sim_time_s']:.1f} s in {r['wall_time_s']:.1f} s wall "
              f"(real-time factor {_fmt(r['realtime_factor'], digits=1)})")
    return buf.getvalue().rstrip()


def _print_line(con: Console, r: dict[str, Any]) -> None:
    """An in-line cell's stations (line balance, yield, seam deviation) and its transfer."""
    t = Table(title="stations", show_edge=False)
    for col in ("station", "robot", "busy", "time s", "done", "rejected", "yield",
                "RMS mm", "max mm", "zone s"):
        t.add_column(col, justify="left" if col in ("station", "robot") else "right")
    for name, st in r["stations"].items():
        t.add_row(name, st["robot"], _fmt(st["busy_share"], digits=3), _fmt(st["station_time_s"]),
                  str(st["parts_done"]), str(st["parts_rejected"]),
                  _fmt(st["first_pass_yield"], digits=3), _fmt(st["seam_rms_mm"], digits=3),
                  _fmt(st["seam_max_mm"], digits=3), _fmt(st["zone_wait_s"]))
    con.print(t)
    tf = r["transfer"]
    if tf.get("kind") == "continuous":
        from cell.report.tracking import continuous_lines
        for line in continuous_lines(tf):
            con.print(line)
    if tf.get("kind") == "intermittent":
        con.print(f"transfer {tf['name']} intermittent: {tf['indexes']} indexes, index time "
                  f"{_fmt(tf['index_time_s'], ' s')} (motion {_fmt(tf['index_time_analytic_s'], ' s')}),"
                  f" bottleneck {tf['bottleneck']}; cycle {_fmt(tf['cycle_s'], ' s')}, analytic "
                  f"Tc = max(station times) + index time = {_fmt(tf['analytic_cycle_s'], ' s')}")
    elif tf.get("kind") == "non_synchronous":
        from cell.report.nsync_report import nsync_summary
        con.print(nsync_summary(tf))
