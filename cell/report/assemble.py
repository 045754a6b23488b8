"""The one place the run's report is put together, from the sections of the pieces that own them.

Each section comes from the piece that holds its data: the part ledger (counts, cycle and lead
times, throughput: cell.report.production), the controllers (utilization, waits at interlocks),
the analytic estimate (cell.analytic), the simulation (contacts, timing, signal changes), the
timeline (cell.timeline), the safety devices (`CellSafety.report`, or
`cell.sim.safety_record.disabled_safety_section` for a cell without them) and the fault supervision
(cell.fault_report), each robot's share (`robots`), the floor track's (`mobile`), an in-line cell's stations and
transfer (`stations`, `transfer`: cell.report.stations; empty and kind null elsewhere). Every key is always present, whatever the cell holds; `schema.json` in
this package is the JSON Schema of the result. The keys are a contract users script against:
extend them, never rename or drop them.
"""

from __future__ import annotations

from typing import Any

from cell.analytic import analytic_cycle
from cell.fault_report import faults_section
from cell.halt import halt_section
from cell.payload_report import payload_section
from cell.report.mobile import mobile_section
from cell.report.stations import stations_section, transfer_section
from cell.report.production import production_section, scrapped_parts
from cell.sim.parts import Ledger
from cell.sim.safety_record import disabled_safety_section
from cell.timeline import timeline_intervals
from controllers.cell_controller import CellController
from controllers.zone import ZoneArbiter


def build_report(*, scenario: str, ledger: Ledger, sim_time_s: float, wall_time_s: float,
                 utilization: dict[str, dict[str, float]], interlock_waits_s: dict[str, float],
                 analytic_cycle_time_s: float, analytic_breakdown: dict[str, float],
                 events: list[dict[str, Any]], extra: dict[str, Any] | None = None) -> dict[str, Any]:
    """The report's figures in report order, then the further sections of `extra`."""
    production = production_section(ledger, sim_time_s)
    counts = {k: v for k, v in production.items() if k.startswith("parts_")}
    report: dict[str, Any] = {
        "scenario": scenario,
        **counts,
        "sim_time_s": sim_time_s,
        "wall_time_s": wall_time_s,
        "realtime_factor": sim_time_s / wall_time_s if wall_time_s > 0 else None,
        **{k: v for k, v in production.items() if k not in counts},
        "utilization": utilization,
        "interlock_waits_s": interlock_waits_s,
        "analytic_cycle_time_s": analytic_cycle_time_s,
        "analytic_breakdown_s": analytic_breakdown,
        "scrapped": scrapped_parts(ledger),
        "events": events,
    }
    if extra:
        report.update(extra)
    return report


def _simulation_section(cell: Any) -> dict[str, Any]:
    """The seed, the unwanted contacts, the wall time split and the signal changes of the run."""
    sim = cell.sim
    return {"seed": cell.scenario.run.seed,
            "contacts": [{"t": t, "a": a, "b": b} for (a, b), t in sim.contacts.pairs.items()],
            "timing_s": {"physics": sim.wall_physics_s, "logic_and_signals": sim.wall_logic_s},
            "signal_changes": len(cell.image.changes)}


def safety_section(cell: Any, sim_time_s: float, parts_completed: int) -> dict[str, Any]:
    """The `safety` section: the safety devices' own, or the one of a cell without them."""
    if cell.safety is None:
        return disabled_safety_section(sim_time_s, parts_completed)
    return cell.safety.report(sim_time_s, parts_completed)


def _payload(robot: Any, check: Any) -> dict[str, Any]:
    """A `payload` section: the payload check's findings on the moves `robot` ran."""
    return payload_section(robot.load_log, check.payload if check else None,
                           check.rated if check else [])


def robots_section(cell: Any) -> dict[str, Any]:
    """The `robots` section: per robot its stations, parts handled, shared zone and payload."""
    robots = getattr(cell, "robots", None) or [cell.robot]
    checks = getattr(cell, "payload_checks", None) or [cell.payload_check]
    sequences = {cc.config.robot: cc for cc in cell.controllers.of_type(CellController)}
    arbiters = {a.config.name: a for a in cell.controllers.of_type(ZoneArbiter)}
    out: dict[str, Any] = {}
    for rc, check in zip(robots, checks):
        cc = sequences[rc.name]
        zone = cc.config.zone or None
        out[rc.name] = {
            "machines": list(cc.config.all_machines), "pallet": cc.config.pallet,
            "picks": cc.picks, "loads": cc.loads, "unloads": cc.unloads, "places": cc.places,
            "zone": zone,
            "zone_grants": arbiters[zone].grants[rc.name] if zone in arbiters else 0,
            "zone_wait_s": cc.interlock_waits_s().get("zone_granted", 0.0),
            "payload": _payload(rc, check)}
    return out


def make_report(cell: Any, wall_time_s: float) -> dict[str, Any]:
    """The report of a cell that has run (cell.runner.Cell), with every section; an in-line
    cell's comes from cell.report.inline_report."""
    if getattr(cell, "inline", False):
        from cell.report.inline_report import make_inline_report
        return make_inline_report(cell, wall_time_s)
    sim_t = cell.sim.t
    ledger = cell.plant.ledger
    analytic, breakdown = analytic_cycle(cell)
    events = sorted(cell.events, key=lambda e: e["t"])
    timeline = timeline_intervals(cell)
    extra = {**_simulation_section(cell),
             "timeline": timeline,
             "safety": safety_section(cell, sim_t, ledger.counts()["parts_completed"]),
             "faults": faults_section(cell),
             "payload": _payload(cell.robot, cell.payload_check),
             "robots": robots_section(cell),
             "halt": halt_section(cell),
             "devices": {b.name: b.report(sim_t) for b in cell.plant.blocks},
             "mobile": mobile_section(cell, timeline),
             "stations": stations_section(cell)}
    extra["transfer"] = transfer_section(cell, extra["stations"])
    return build_report(scenario=cell.scenario.name, ledger=ledger, sim_time_s=sim_t,
                        wall_time_s=wall_time_s, utilization=cell.controllers.utilization(sim_t),
                        interlock_waits_s=cell.controllers.interlock_waits_s(),
                        analytic_cycle_time_s=analytic, analytic_breakdown=breakdown,
                        events=events, extra=extra)
