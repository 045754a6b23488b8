"""The report's `transfer` section of a continuous line: belt, sync, tracking, missed parts, estimate.

Figures come from the pieces that hold them: the belt block (travel, encoder, latches), each
station's tracking probe (sync times and tracking error measured in MuJoCo,
cell.sim.tracking_probe), each station controller (missed parts by cause) and the analytic
estimate (controllers.tracking_window.analytic_line). Every key is always present.
"""

from __future__ import annotations

import math
from collections import Counter
from typing import Any

from controllers.tracking_window import MISSED_CAUSES


def continuous_transfer_section(*, name: str, speed_mps: float, pitch_m: float, baseline: str,
                                resolution_m: float, belt: dict[str, Any],
                                stations: dict[str, dict[str, Any]],
                                probes: dict[str, dict[str, Any]],
                                analytic: dict[str, Any]) -> dict[str, Any]:
    """`stations` and `probes` map a station to its controller's and its probe's report."""
    missed: Counter[str] = Counter({c: 0 for c in MISSED_CAUSES})
    for st in stations.values():
        missed.update(st["missed_by_cause"])
    synced = [p for p in probes.values() if p["parts_synced"]]
    n = sum(p["parts_synced"] for p in synced)
    per_station = {}
    for st, rep in stations.items():
        p = probes[st]
        per_station[st] = {"parts_done": rep["parts_done"], "parts_missed": rep["parts_missed"],
                           "missed_by_cause": {c: rep["missed_by_cause"].get(c, 0)
                                               for c in MISSED_CAUSES},
                           "alarm": rep["alarm"], "parts_synced": p["parts_synced"],
                           "sync_mean_s": p["sync_mean_s"], "sync_max_s": p["sync_max_s"],
                           "tracking_rms_mm": p["tracking_rms_mm"],
                           "tracking_max_mm": p["tracking_max_mm"]}
    return {
        "kind": "continuous",
        "name": name,
        "speed_mps": speed_mps,
        "pitch_m": pitch_m,
        "baseline": baseline,
        "encoder_resolution_m": resolution_m,
        "belt_travel_m": belt["travel_m"],
        "encoder_count": belt["encoder_count"],
        "parts_latched": belt["parts_latched"],
        "sync_time_mean_s": (sum(p["sync_mean_s"] * p["parts_synced"] for p in synced) / n
                             if n else 0.0),
        "sync_time_max_s": max((p["sync_max_s"] for p in synced), default=0.0),
        "tracking_rms_mm": (math.sqrt(sum(p["tracking_rms_mm"] ** 2 * p["parts_synced"]
                                          for p in synced) / n) if n else 0.0),
        "tracking_max_mm": max((p["tracking_max_mm"] for p in synced), default=0.0),
        "parts_missed": sum(missed.values()),
        "missed_by_cause": dict(missed),
        "per_station": per_station,
        "analytic": analytic,
    }


def _mean(values: list[float]) -> float | None:
    return sum(values) / len(values) if values else None


def continuous_station_entry(st: Any, sim_time_s: float) -> dict[str, Any]:
    """One tracking station's `stations` entry (the keys of cell.report.stations'): busy while
    tracking or returning, parts done and missed (controller), rejected and seam deviation (the
    seam gauge), the measured station time (sync start to back home, mean)."""
    ctrl, gauge = st.controller, st.gauge
    times = ctrl.sm.state_time_s
    busy = times.get("tracking", 0.0) + times.get("returning", 0.0)
    results = gauge.results
    rejected = sum(r.rejected for r in results)
    done = ctrl.done
    return {
        "robot": st.robot.name,
        "busy_share": busy / sim_time_s if sim_time_s > 0 else 0.0,
        "parts_done": done,
        "parts_missed": sum(ctrl.missed.values()),
        "parts_rejected": rejected,
        "first_pass_yield": (done - rejected) / done if done else None,
        "seam_rms_mm": (math.sqrt(sum(r.rms_mm ** 2 for r in results) / len(results))
                        if results else None),
        "seam_max_mm": max((r.max_mm for r in results), default=None),
        "station_time_s": _mean(st.robot.cycle_times_s),
        "zones": [],
        "zone_wait_s": 0.0,
    }


def continuous_transfer(cell: Any) -> dict[str, Any]:
    """The `transfer` section of a composed continuous cell (cell.compose.continuous)."""
    tf = cell.scenario.transfer
    return continuous_transfer_section(
        name=tf.name, speed_mps=tf.speed_mps, pitch_m=tf.pitch_m, baseline=tf.baseline,
        resolution_m=tf.encoder_resolution_m, belt=cell.transfer.belt.report(cell.sim.t),
        stations={s.spec.name: s.controller.report() for s in cell.stations},
        probes={s.spec.name: s.probe.report() for s in cell.stations},
        analytic=cell.tracking_analytic())


def continuous_lines(tf: dict[str, Any]) -> list[str]:
    """The text report's lines for a continuous `transfer` section."""
    est = tf["analytic"]
    missed = ", ".join(f"{st} {v['parts_missed']}" + (
        " (" + ", ".join(f"{c} {n}" for c, n in v["missed_by_cause"].items() if n) + ")"
        if v["parts_missed"] else "") for st, v in tf["per_station"].items())
    return [f"transfer {tf['name']} continuous at {tf['speed_mps']:g} m/s, {tf['baseline']} "
            f"baseline: {tf['parts_latched']} parts latched, belt {tf['belt_travel_m']:.2f} m "
            f"({tf['encoder_count']} counts of {tf['encoder_resolution_m'] * 1000:g} mm); in sync "
            f"after {tf['sync_time_mean_s']:.2f} s (max {tf['sync_time_max_s']:.2f} s), tracking "
            f"error RMS {tf['tracking_rms_mm']:.2f} mm, max {tf['tracking_max_mm']:.2f} mm",
            f"missed parts {tf['parts_missed']}: {missed}",
            f"analytic speed / pitch = {est['parts_per_s']:.4f} parts/s, holds up to "
            f"{est['holds_up_to_mps']:.4f} m/s ({est['limited_by']}: its {est['limit']})"
            + ("" if est["holds"] else " - NOT at this speed")]
