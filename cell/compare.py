"""Layouts side by side: `workcell compare A B ...` runs each scenario to its report (in worker
processes or on Ray, cell.backend) and sets the figures a layout engineer chooses by in one table.

Each scenario's entry is its whole report (the keys `workcell run --json` writes) plus the
comparison's own columns under `compare` (`columns`), all taken from the report but the floor:

- throughput (steady, parts per hour), cycle time (steady mean), first-part time, parts finished;
- the robots and the machines (the devices of the timeline's `robot` and `machine` lanes, so a
  layout with other devices lists them the same way) and each one's busy share (a robot
  without a lane of its own, as a tracking station's, takes its station's: `utilization_lane`);
- waits at interlocks (their sum over the interlocks, and the longest), time lost to safety
  stops and slow-downs (`safety.time_lost_total_s`) and to faults (`faults.time_lost_s`);
- parts scrapped and dropped, grasps missed and retried; on a line, parts missed (passed a
  station unserved) and rejected (seam out of tolerance);
- the floor rectangle of the compiled model (cell.floor_area: the bounding rectangle of every
  geom fixed to the world, robot at home) and its area;
- parts per robot-hour (steady throughput / robots) and per square metre of that floor
  (steady throughput / floor area, parts per hour and m^2).
Entries come back in the order the scenarios were given. Nothing here depends on the layout
but through the report and the compiled model, so a new layout (a robot on a rail, an in-line
cell) is compared as it is; its own figures join as a key of `columns` and a row of
`TABLE_ROWS`.
"""

from __future__ import annotations

import dataclasses
import io
from typing import Any, Callable

from cell import backend as backends
from cell.errors import CellError, ScenarioError
from cell.floor_area import floor_rectangle
from cell.scenario import load
from cell.sweep import parse_set


@dataclasses.dataclass(frozen=True)
class Case:
    """One scenario of the comparison, with the run limits and overrides every case shares."""
    index: int
    scenario: str
    overrides: tuple[tuple[str, Any], ...] = ()
    parts: int | None = None
    duration_s: float | None = None
    seed: int | None = None


def parse_overrides(args: list[str]) -> tuple[tuple[str, Any], ...]:
    """`--set KEY=VALUE` arguments (one value each) as (key, value) pairs."""
    out: dict[str, Any] = {}
    for arg in args:
        key, values = parse_set(arg)
        if len(values) != 1:
            raise ScenarioError(f"--set {arg}: expected one value (a run, or every scenario of "
                                "a compare, takes one; a grid of values is `workcell sweep`)")
        if key in out:
            raise ScenarioError(f"--set {key}: expected each key once")
        out[key] = values[0]
    return tuple(out.items())


def devices(report: dict[str, Any], role: str) -> list[str]:
    """The devices of the report's timeline lanes of `role`, in lane order."""
    return list(dict.fromkeys(iv["lane"] for iv in report["timeline"] if iv["role"] == role))


def columns(report: dict[str, Any], floor: tuple[float, float, float, float],
            layout: str, source: str) -> dict[str, Any]:
    """The comparison's columns of one scenario's report and its floor rectangle
    (x_lo, y_lo, x_hi, y_hi), m."""
    robots, machines = devices(report, "robot"), devices(report, "machine")
    lanes = {name: name for name in robots + machines}
    if not robots:   # a line whose station's state table is its robot's (continuous tracking)
        lanes.update({st["robot"]: name for name, st in report.get("stations", {}).items()})
        robots = [r for r in lanes if r not in machines]
    waits = report["interlock_waits_s"]
    longest = max(waits, key=lambda k: (waits[k], k)) if waits else None
    x_m, y_m = floor[2] - floor[0], floor[3] - floor[1]
    area = x_m * y_m
    tput = report["throughput_per_hour"]
    return {
        "source": source,
        "layout": layout,
        "robots": robots,
        "machines": machines,
        "parts_completed": report["parts_completed"],
        "throughput_per_hour": tput,
        "cycle_time_s": report["cycle_time_s"]["mean"],
        "analytic_cycle_time_s": report["analytic_cycle_time_s"],
        "first_part_s": report["first_part_s"],
        "busy": {name: report["utilization"][lane]["busy"] for name, lane in lanes.items()},
        "utilization_lane": lanes,
        "interlock_waits_total_s": sum(waits.values()),
        "longest_wait": longest,
        "longest_wait_s": waits[longest] if longest is not None else 0.0,
        "safety_lost_s": report["safety"]["time_lost_total_s"],
        "fault_lost_s": report["faults"]["time_lost_s"],
        "parts_scrapped": report["parts_scrapped"],
        "parts_dropped": report["faults"]["parts_dropped"],
        "parts_missed": report["parts_missed"],
        "parts_rejected": sum(st["parts_rejected"] for st in report.get("stations", {}).values()),
        "grasp_retries": report["faults"]["grasp_retries"],
        "floor_rect_m": list(floor),
        "floor_x_m": x_m,
        "floor_y_m": y_m,
        "floor_area_m2": area,
        "parts_per_robot_hour": tput / len(robots) if robots else None,
        "parts_per_m2_hour": tput / area if area > 0 else None,
    }


def run_case(case: Case) -> dict[str, Any]:
    """Run one case to its entry: the report with its `compare` columns."""
    from cell.runner import build_cell, run_cell, scenario_with
    sc = scenario_with(load(case.scenario, dict(case.overrides)), case.parts, case.duration_s,
                       case.seed)
    cell = build_cell(sc)
    floor = floor_rectangle(cell.cmap.model, cell.plant.d.qpos)   # robot at home, t = 0
    report = run_cell(cell, sc.run.parts, sc.run.duration_s)
    report["compare"] = columns(report, tuple(floor), sc.layout, sc.source)
    return {"index": case.index, "entry": report}


def _task(case: Case) -> dict[str, Any]:
    try:
        return run_case(case)
    except CellError as exc:   # e.g. a station out of reach: say which scenario
        raise type(exc)(f"compare {case.scenario}: {exc}") from None


def compare(scenarios: list[str], *, parts: int | None = None, duration_s: float | None = None,
            seed: int | None = None, overrides: tuple[tuple[str, Any], ...] = (),
            workers: int = 1, backend: str = "local", address: str | None = None,
            on_case: Callable[[int, int], None] | None = None) -> list[dict[str, Any]]:
    """Run every scenario (each loaded and checked first) and return their entries in order."""
    if not scenarios:
        raise ScenarioError("compare: expected one or more scenarios")
    backends.check_backend(backend, address)
    for name in scenarios:
        load(name, dict(overrides))
    cases = [Case(i, name, overrides, parts, duration_s, seed) for i, name in enumerate(scenarios)]
    out: list[dict[str, Any]] = []
    for res in backends.run_tasks(_task, cases, workers, backend=backend, address=address):
        out.append(res)
        if on_case is not None:
            on_case(len(out), len(cases))
    return [r["entry"] for r in sorted(out, key=lambda r: r["index"])]


# ------------------------------------------------------------------------------------ the table
def _pct(x: float | None) -> str:
    return "-" if x is None else f"{100 * x:.0f} %"


def _num(x: float | None, digits: int = 2) -> str:
    return "-" if x is None else f"{x:.{digits}f}"


TABLE_ROWS: tuple[tuple[str, Callable[[dict[str, Any]], str]], ...] = (
    ("layout", lambda c: c["layout"]),
    ("parts finished", lambda c: str(c["parts_completed"])),
    ("throughput, parts/h", lambda c: _num(c["throughput_per_hour"], 1)),
    ("cycle time, s", lambda c: _num(c["cycle_time_s"])),
    ("analytic cycle, s", lambda c: _num(c["analytic_cycle_time_s"])),
    ("first part, s", lambda c: _num(c["first_part_s"])),
    ("robots busy", lambda c: "\n".join(f"{r} {_pct(c['busy'][r])}" for r in c["robots"]) or "-"),
    ("machines busy",
     lambda c: "\n".join(f"{m} {_pct(c['busy'][m])}" for m in c["machines"]) or "-"),
    ("interlock waits, s (sum)", lambda c: _num(c["interlock_waits_total_s"], 1)),
    ("longest wait, s", lambda c: (f"{c['longest_wait']}\n{c['longest_wait_s']:.1f}"
                                   if c["longest_wait"] else "-")),
    ("safety losses, s", lambda c: _num(c["safety_lost_s"], 1)),
    ("fault losses, s", lambda c: _num(c["fault_lost_s"], 1)),
    ("scrapped / dropped", lambda c: f"{c['parts_scrapped']} / {c['parts_dropped']}"),
    ("missed / rejected (line)", lambda c: f"{c['parts_missed']} / {c['parts_rejected']}"),
    ("missed grasps retried", lambda c: str(c["grasp_retries"])),
    ("floor, m", lambda c: f"{c['floor_x_m']:.2f} x {c['floor_y_m']:.2f}"),
    ("floor area, m2", lambda c: _num(c["floor_area_m2"])),
    ("parts per robot-hour", lambda c: _num(c["parts_per_robot_hour"], 1)),
    ("parts/h per m2", lambda c: _num(c["parts_per_m2_hour"], 1)),
)


def format_table(entries: list[dict[str, Any]], wall_time_s: float | None = None) -> str:
    """The entries side by side: a column per scenario, a row per figure."""
    from rich.console import Console
    from rich.table import Table
    title = f"{len(entries)} layouts compared"
    if wall_time_s is not None:
        title += f" in {wall_time_s:.1f} s wall"
    t = Table(title=title)
    t.add_column("")
    for e in entries:
        t.add_column(e["scenario"], justify="right")
    for label, cell_text in TABLE_ROWS:
        t.add_row(label, *(cell_text(e["compare"]) for e in entries))
    con = Console(width=40 + 24 * len(entries), record=True, file=io.StringIO())
    con.print(t)
    return con.export_text()
