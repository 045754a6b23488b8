"""The report of an in-line cell that has run (cell.compose.inline.InlineCell): every key of
the machine-tending cell's report (cell.report.assemble), filled from the line's pieces, plus the
`stations` and `transfer` sections (cell.report.stations).
"""

from __future__ import annotations

from typing import Any

from cell.fault_report import faults_section
from cell.halt import halt_section
from cell.payload_report import payload_section
from cell.report.mobile import empty_mobile_section
from cell.report.stations import inline_robots_section, stations_section, transfer_section
from cell.sim.safety_record import disabled_safety_section
from cell.timeline import timeline_intervals
from controllers.robot_planner import LoadLog


def make_inline_report(cell: Any, wall_time_s: float) -> dict[str, Any]:
    """The whole report of an in-line run."""
    from cell.report.assemble import _simulation_section, build_report
    sim_t = cell.sim.t
    ledger = cell.plant.ledger
    analytic, breakdown = cell.analytic()
    stations = stations_section(cell)
    extra = {**_simulation_section(cell),
             "timeline": timeline_intervals(cell),
             "safety": disabled_safety_section(sim_t, ledger.counts()["parts_completed"]),
             "faults": faults_section(cell),
             "payload": payload_section(LoadLog(), None, []),
             "robots": inline_robots_section(cell),
             "halt": halt_section(cell),
             "devices": {b.name: b.report(sim_t) for b in cell.plant.blocks},
             "mobile": empty_mobile_section(0),
             "stations": stations,
             "transfer": transfer_section(cell, stations)}
    return build_report(scenario=cell.scenario.name, ledger=ledger, sim_time_s=sim_t,
                        wall_time_s=wall_time_s, utilization=cell.controllers.utilization(sim_t),
                        interlock_waits_s=cell.controllers.interlock_waits_s(),
                        analytic_cycle_time_s=analytic, analytic_breakdown=breakdown,
                        events=sorted(cell.events, key=lambda e: e["t"]), extra=extra)
