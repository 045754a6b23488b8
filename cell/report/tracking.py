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
