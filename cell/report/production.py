"""The ledger's figures of the report: part counts, cycle time, lead time, throughput, scrap.

Cycle time is the time between successive finished parts leaving the cell (the first part's is
measured from its release, so a one-part run has a cycle time too); the steady figures leave the
first one (the start-up) out when there are more. `lead_time_s` is each part's time from release
to completion.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from cell.sim.parts import SCRAPPED, Ledger

SECONDS_PER_HOUR = 3600.0


def stats(values: list[float]) -> dict[str, float | None]:
    """mean, p50, p95, min, max of a list (None when empty)."""
    if not values:
        return {"mean": None, "p50": None, "p95": None, "min": None, "max": None}
    a = np.asarray(values, dtype=float)
    return {"mean": float(a.mean()), "p50": float(np.percentile(a, 50)),
            "p95": float(np.percentile(a, 95)), "min": float(a.min()), "max": float(a.max())}


def cycle_times(ledger: Ledger) -> list[float]:
    """Intervals between successive completions (first one from the first part's release)."""
    done = sorted(p.completed_s for p in ledger.parts if p.completed_s is not None)
    if not done:
        return []
    first_release = min(p.released_s for p in ledger.parts)
    return [done[0] - first_release] + list(np.diff(done))


def production_section(ledger: Ledger, sim_time_s: float) -> dict[str, Any]:
    """Counts, cycle and lead times and throughput of a run of `sim_time_s` seconds.

    Keys in report order: the counts of `Ledger.counts`, then `cycle_time_s`, `first_part_s`,
    `lead_time_s`, `throughput_per_hour` (steady, 3600 / mean cycle) and
    `throughput_run_per_hour` (finished parts over the whole run); `scrapped` is listed apart
    as `scrapped_parts(ledger)` because the report places it after the interlock figures.
    """
    counts = ledger.counts()
    ct = cycle_times(ledger)
    steady = ct[1:] if len(ct) > 1 else ct
    completed = counts["parts_completed"]
    return {
        **counts,
        "cycle_time_s": stats(steady),
        "first_part_s": ct[0] if ct else None,
        "lead_time_s": stats([p.completed_s - p.released_s for p in ledger.parts
                              if p.completed_s is not None]),
        "throughput_per_hour": SECONDS_PER_HOUR / float(np.mean(steady)) if steady else 0.0,
        "throughput_run_per_hour": (completed / sim_time_s * SECONDS_PER_HOUR
                                    if sim_time_s > 0 else 0.0),
    }


def scrapped_parts(ledger: Ledger) -> list[dict[str, Any]]:
    """Every scrapped part with its reason."""
    return [{"part": p.id, "reason": p.scrap_reason} for p in ledger.parts if p.state == SCRAPPED]
