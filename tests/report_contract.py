"""The JSON report contract of issue 3, written out once for the tests that check a report.

The keys and types below are copied from the issue text (`--json` "writes the same data with at
least these keys"), not from cell/report/, so a renamed or retyped key fails the tests;
`schema_problems` checks a report against the package's JSON Schema, which holds every key.
"""

from __future__ import annotations

import math
from typing import Any

TOP_KEYS: dict[str, type | tuple[type, ...]] = {
    "scenario": str, "parts_released": int, "parts_completed": int, "parts_in_process": int,
    "parts_scrapped": int, "sim_time_s": float, "wall_time_s": float, "realtime_factor": float,
    "cycle_time_s": dict, "throughput_per_hour": float, "utilization": dict,
    "interlock_waits_s": dict, "analytic_cycle_time_s": float, "events": list,
}
CYCLE_KEYS = ("mean", "p50", "p95", "min", "max")
UTILIZATION_KEYS = ("busy", "idle", "blocked", "starved")
EVENT_KEYS: dict[str, type | tuple[type, ...]] = {"t": (int, float), "kind": str, "detail": str}


def _is(value: Any, tp: type | tuple[type, ...]) -> bool:
    """isinstance, with bool not counted as an int and an int accepted as a float."""
    if isinstance(value, bool):
        return tp is bool
    if tp is float:
        return isinstance(value, (int, float)) and math.isfinite(value)
    return isinstance(value, tp)


def contract_problems(report: dict[str, Any]) -> list[str]:
    """Every way `report` breaks the contract (empty when it keeps it)."""
    out = [f"{k}: missing" for k in TOP_KEYS if k not in report]
    out += [f"{k}: {type(report[k]).__name__}, expected {tp}" for k, tp in TOP_KEYS.items()
            if k in report and not _is(report[k], tp)]
    if out:
        return out
    ct = report["cycle_time_s"]
    out += [f"cycle_time_s.{k}: {ct.get(k)!r}" for k in CYCLE_KEYS if not _is(ct.get(k), float)]
    if not report["utilization"]:
        out.append("utilization: empty")
    for name, row in report["utilization"].items():
        for k in UTILIZATION_KEYS:
            v = row.get(k)
            if not _is(v, float) or not 0.0 <= v <= 1.0:
                out.append(f"utilization.{name}.{k}: {v!r}, expected a fraction")
    for name, s in report["interlock_waits_s"].items():
        if not isinstance(name, str) or not _is(s, float) or s < 0.0:
            out.append(f"interlock_waits_s.{name}: {s!r}, expected seconds >= 0")
    for i, e in enumerate(report["events"]):
        out += [f"events[{i}].{k}: {e.get(k)!r}" for k, tp in EVENT_KEYS.items()
                if not _is(e.get(k), tp)]
    return out


def schema_problems(report: dict[str, Any]) -> list[str]:
    """Every way `report` breaks the package's JSON Schema (cell/report/schema.json), as
    `path: message` lines (empty when it validates)."""
    import jsonschema

    from cell.report import report_schema

    validator = jsonschema.Draft202012Validator(report_schema())
    return [f"{e.json_path}: {e.message}" for e in validator.iter_errors(report)]
