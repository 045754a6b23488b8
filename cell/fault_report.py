"""The report's `faults` section: alarms with their times, time lost, MTBF and MTTR.

A failure is a connected stretch of time in which an alarm was active or the cell controller was
in a fault-recovery state (regrasp, grasp fault, drop stop and the recovery moves after it),
from when the fault was detected to when it cleared: its length is the time to restoration.
MTBF = (run time - restoration time) / failures, MTTR = restoration time / failures (IEC 60050-192:
mean operating time between failures, mean time to restoration); both None without a failure.
The time lost is shorter: only the part of a failure in which the sequence was halted by it
(recovering, or waiting at an interlock while an alarm is active); throughput without the fault
losses is the finished parts over the run time less that.
"""

from __future__ import annotations

from typing import Any

from controllers.cell_controller import CellController


def merge(intervals: list[tuple[float, float]]) -> list[tuple[float, float]]:
    """Union of closed intervals [(t0, t1), ...] as sorted disjoint intervals."""
    out: list[tuple[float, float]] = []
    for t0, t1 in sorted(intervals):
        if out and t0 <= out[-1][1]:
            out[-1] = (out[-1][0], max(out[-1][1], t1))
        else:
            out.append((t0, t1))
    return out


def faults_figures(alarms: list[dict[str, Any]], recovery: list[dict[str, Any]],
                   halted: list[dict[str, Any]], sim_time_s: float,
                   parts_completed: int) -> dict[str, Any]:
    """Failures, restoration and lost time, MTBF, MTTR, throughput with and without losses."""
    spans = [(a["t_on"], a["t_on"] + a["duration_s"]) for a in alarms]
    spans += [(r["t_start"], r["t_start"] + r["duration_s"]) for r in recovery]
    down = merge(spans)
    restoring = sum(t1 - t0 for t0, t1 in down)
    failures = len(down)
    lost = sum(t1 - t0 for t0, t1 in merge([(h["t_start"], h["t_start"] + h["duration_s"])
                                            for h in halted]))
    by_alarm: dict[str, float] = {}
    for a in alarms:
        by_alarm[a["name"]] = by_alarm.get(a["name"], 0.0) + a["duration_s"]
    up = sim_time_s - lost
    return {
        "failures": failures,
        "failure_intervals": [{"t_start": t0, "t_end": t1} for t0, t1 in down],
        "time_to_restore_s": restoring,
        "time_lost_s": lost,
        "alarm_time_by_name_s": by_alarm,
        "mtbf_s": (sim_time_s - restoring) / failures if failures else None,
        "mttr_s": restoring / failures if failures else None,
        "throughput_run_per_hour": parts_completed / sim_time_s * 3600.0 if sim_time_s > 0 else 0.0,
        "throughput_without_fault_losses_per_hour": (parts_completed / up * 3600.0
                                                     if up > 0 else 0.0),
    }


def _spans(spans: list[tuple[float, float | None, str]], t_end: float) -> list[dict[str, Any]]:
    return [{"t_start": t0, "t_end": t1, "duration_s": (t_end if t1 is None else t1) - t0,
             "cause": cause} for t0, t1, cause in spans]


def faults_section(cell: Any) -> dict[str, Any]:
    """The `faults` section of a cell that has run (cell.runner.Cell)."""
    from cell.sim.faults import FaultInjector

    t_end = cell.sim.t
    alarms: list[dict[str, Any]] = []
    recovery: list[dict[str, Any]] = []
    halted: list[dict[str, Any]] = []
    retries = drops = 0
    for ctrl in cell.controllers.of_type(CellController):
        sup = ctrl.faults
        alarms += [r.as_dict(t_end) for r in sup.alarms.records]
        recovery += _spans(sup.episodes, t_end)
        halted += _spans(sup.halted, t_end)
        retries += sup.retries_total
        drops += sup.drops
    injected = [f for b in cell.sim.io_blocks if isinstance(b, FaultInjector) for f in b.report()]
    completed = cell.plant.ledger.counts()["parts_completed"]
    return {"alarms": sorted(alarms, key=lambda a: a["t_on"]), "injected": injected,
            "recovery": recovery, "halted": halted, "grasp_retries": retries,
            "parts_dropped": drops, **faults_figures(alarms, recovery, halted, t_end, completed)}
