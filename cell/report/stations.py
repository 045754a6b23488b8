"""The in-line cell's report sections: `stations` (each station's work and seam quality) and
`transfer` (the transfer's own figures), and `parts_missed` beside the other part counts.

Per station: its robot, its busy share (time working over the run: the line balance), parts
done, missed and rejected, first-pass yield (parts done and not rejected there over parts done),
the seam deviation over its parts (RMS over every part's RMS, the largest maximum; mm, from the
seam gauge, cell.sim.blocks.seam_gauge), the measured station time (robot program, start to
done, mean) and the zone waits. The intermittent transfer: the measured index time (the line's
request to the parts in position, mean), each station's busy share (the line balance), the
bottleneck station (the longest station time), the measured cycle (time between index
requests, steady mean) and the analytic Tc = max(station times) + index time (element times: each station's planned program and the
beam's trapezoids). A cell that is not in-line has an empty `stations` and `transfer.kind` null.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from controllers.zone import ZoneArbiter


def _mean(values: list[float]) -> float | None:
    return float(np.mean(values)) if values else None


def station_entry(cell: Any, st: Any, sim_time_s: float) -> dict[str, Any]:
    """One station's figures (see the module docstring)."""
    ctrl, gauge = st.controller, st.gauge
    busy = ctrl.sm.state_time_s.get("working", 0.0)
    results = gauge.results
    rejected = sum(r.rejected for r in results)
    done = ctrl.parts_done
    waits = ctrl.interlock_waits_s()
    return {
        "robot": st.robot.name,
        "busy_share": busy / sim_time_s if sim_time_s > 0 else 0.0,
        "parts_done": done,
        "parts_missed": ctrl.parts_missed,
        "parts_rejected": rejected,
        "first_pass_yield": (done - rejected) / done if done else None,
        "seam_rms_mm": (float(np.sqrt(np.mean([r.rms_mm ** 2 for r in results])))
                        if results else None),
        "seam_max_mm": max((r.max_mm for r in results), default=None),
        "station_time_s": _mean(ctrl.busy_times_s),
        "zones": list(ctrl.config.zones),
        "zone_wait_s": waits.get("zone_granted", 0.0),
    }


def stations_section(cell: Any) -> dict[str, Any]:
    """`stations`: keyed by station name, in line order; empty for another layout."""
    if not getattr(cell, "inline", False):
        return {}
    t = float(cell.sim.t)
    return {st.spec.name: station_entry(cell, st, t) for st in cell.stations}


def _steady(starts: list[float]) -> float | None:
    """Mean time between index requests, the first interval (start-up) left out when there are
    more."""
    gaps = list(np.diff(starts))
    steady = gaps[1:] if len(gaps) > 1 else gaps
    return _mean(steady)


def transfer_section(cell: Any, stations: dict[str, Any]) -> dict[str, Any]:
    """`transfer`: `kind` and the kind's own figures (its builder's `figures`; kind null: no
    transfer in this layout)."""
    if not getattr(cell, "inline", False):
        return {"kind": None}
    return {"kind": cell.scenario.transfer.kind, **cell.transfer.figures(cell, stations)}


def intermittent_figures(cell: Any, stations: dict[str, Any]) -> dict[str, Any]:
    """The intermittent transfer's figures (see the module docstring)."""
    sc = cell.scenario
    measured = {k: v["station_time_s"] for k, v in stations.items()}
    known = {k: v for k, v in measured.items() if v is not None}
    analytic, _ = cell.analytic()
    return {
        "name": sc.transfer.name,
        "pitch_m": sc.transfer.pitch_m,
        "indexes": len(cell.line.index_times_s),
        "index_time_s": _mean(cell.line.index_times_s),
        "index_time_analytic_s": cell.transfer.index_time_s,
        "station_times_s": measured,
        "station_times_analytic_s": cell.station_times_s(),
        "busy_share": {k: v["busy_share"] for k, v in stations.items()},
        "bottleneck": max(known, key=known.get) if known else None,
        "cycle_s": _steady(cell.line.cycle_starts_s),
        "analytic_cycle_s": analytic,
    }


def inline_robots_section(cell: Any) -> dict[str, Any]:
    """`robots` of an in-line cell: each station robot's zone turns and its (unchecked) payload
    (the machine-tending counts are zero: a station robot carries its tool, no parts)."""
    from cell.payload_report import payload_section
    from controllers.robot_planner import LoadLog
    arbiters = {a.config.name: a for a in cell.controllers.of_type(ZoneArbiter)}
    out: dict[str, Any] = {}
    for st in cell.stations:
        name = st.robot.name
        zones = st.controller.config.zones
        out[name] = {"machines": [], "pallet": "", "picks": 0, "loads": 0, "unloads": 0,
                     "places": 0, "zone": zones[0] if zones else None,
                     "zone_grants": sum(arbiters[z].grants[name] for z in zones),
                     "zone_wait_s": st.controller.interlock_waits_s().get("zone_granted", 0.0),
                     "payload": payload_section(LoadLog(), None, [])}
    return out
