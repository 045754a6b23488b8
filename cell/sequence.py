"""`workcell sequence SCENARIO`: the cell's state tables and the robot's jobs with element times.

Prints, for the composed cell of a scenario (nothing is simulated): the conveyor's, the machines'
and the cell controllers' state tables (one per robot, with its pallet handling; the arbiter of a
shared zone), each as the controller itself describes it; then each robot's jobs of one steady
cycle in the order its cell controller starts them, every move with its motion type, target point
and planned time (and the inputs a move waits for before it starts: a robot on a floor track
waits for the rail's in-position and station zone before its work at a station), each job planned from where the previous one ends (the element times of the
analytic estimate); then the estimate.
"""

from __future__ import annotations

import numpy as np

from cell.analytic import analytic_cycle, cycle_jobs, cycle_start_q
from cell.runner import Cell, build_cell
from cell.scenario import RobotSpec, load
from controllers.robot import RobotController
from controllers.robot_planner import PlanningError


def describe_sequence(scenario_name: str | None) -> str:
    """The state tables, the robot's cycle jobs with planned times, and the analytic estimate."""
    scenario = load(scenario_name)
    if scenario.in_line:
        from cell.inline_tools import describe_inline
        return describe_inline(scenario)
    cell = build_cell(scenario)
    tables = [item.describe() for item in cell.controllers.items
              if hasattr(item, "describe") and not isinstance(item, RobotController)]
    header = (f"{scenario.source}: {scenario.name}, gripper {scenario.gripper.kind}, "
              f"PLC scan {scenario.run.scan_s * 1000:g} ms, robot path rate "
              f"{scenario.run.path_rate_hz:g} Hz")
    robots = zip(cell.robots or [cell.robot], cell.scenario.all_robots)
    cycles = [robot_cycle_table(cell, rc, rs) for rc, rs in robots]
    return "\n\n".join([header, *tables, *cycles, _estimate(cell)])


def robot_cycle_table(cell: Cell, rc: RobotController | None = None,
                      rs: RobotSpec | None = None) -> str:
    """The jobs of one steady cycle of robot `rc` (default: the first), each move with its
    planned time (s)."""
    rc = rc or cell.robot
    rs = rs or cell.scenario.robot
    double = cell.scenario.gripper.kind == "double"
    machines = tuple(mc.name for mc in cell.scenario.served_machines(rs))
    q = cycle_start_q(rc, double, machines)
    rows: list[tuple[str, str, str, str, str]] = []
    total = 0.0
    for name in cycle_jobs(double, machines):
        job = rc.jobs[name]
        try:
            plans = rc.planner.plan_job(job, q)
        except PlanningError as exc:
            rows.append((name, job.tool, "-", f"not plannable: {exc}", "-"))
            continue
        job_s = sum(p.trajectory.duration for p in plans)
        total += job_s
        for i, p in enumerate(plans):
            if p.move.wait_for:   # the program's WAIT before the move (the rail's interlocks)
                rows.append((name if i == 0 else "", job.tool if i == 0 else "", "   wait",
                             " and ".join(p.move.wait_for), "-"))
            first = i == 0 and not p.move.wait_for
            rows.append((name if first else "", job.tool if first else "",
                         f"{i + 1}. {p.move.kind}", p.move.point, f"{p.trajectory.duration:.3f}"))
        rows.append(("", "", "", f"job {name}", f"{job_s:.3f}"))
        if plans:
            q = plans[-1].trajectory.q_end
    header = ("job", "tool", "move", "to point", "time s")
    widths = [max(len(r[i]) for r in [header, *rows]) for i in range(5)]
    fmt = "  ".join("{:<%d}" % w for w in widths[:4]) + "  {:>%d}" % widths[4]
    what = "cycle" if len(machines) == 1 else f"round of the {len(machines)} machines"
    lines = [f"robot {rc.name}: jobs of one steady {what} (each planned from the end of the one "
             f"before; joints ({_deg(cycle_start_q(rc, double, machines))}) deg at the start)",
             fmt.format(*header), "  ".join("-" * w for w in widths)]
    lines += [fmt.format(*r).rstrip() for r in rows]
    lines.append(f"robot motion in one {what.split(' ')[0]}: {total:.3f} s")
    return "\n".join(lines)


def _deg(q: np.ndarray) -> str:
    return ", ".join(f"{v:.1f}" for v in np.degrees(q) + 0.0)


def _estimate(cell: Cell) -> str:
    total, breakdown = analytic_cycle(cell)
    parts = ", ".join(f"{k} {v:.2f}" for k, v in breakdown.items())
    return f"analytic (element-time) cycle estimate: {total:.2f} s ({parts})"
