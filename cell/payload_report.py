"""The report's `payload` section: what the payload check found on the moves the robot ran.

Every key is always present. `torque_margin_per_job` gives, per job, the smallest torque margin
1 - |tau| / tau_rated over its moves, per joint (`per_joint`) and for the worst joint (`worst`,
`worst_joint` numbered from 1); `slowed_moves` lists every move that was slowed to fit (job,
move number, the move, the factor its duration was stretched by); `overloaded_moves` the moves
that exceed a rating even at the largest slow-down (gravity alone over the rating).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from cell.kinematics.payload import Payload
from controllers.robot_planner import LoadLog

# Factors within this of 1 are not counted as slowed (rounding of the fit).
SLOWED_MIN_FACTOR = 1.0 + 1e-9


def payload_section(log: LoadLog, payload: Payload | None, rated_torque_nm: Any) -> dict[str, Any]:
    """The `payload` report section from the robot controller's LoadLog (empty lists without a
    check) and the payload the check assumed (flange frame)."""
    per_job: dict[str, dict[str, Any]] = {}
    slowed: list[dict[str, Any]] = []
    overloaded: list[dict[str, Any]] = []
    for (job, index), rec in sorted(log.records.items()):
        entry = per_job.get(job)
        margin = np.asarray(rec.margin, dtype=float)
        if entry is None:
            per_job[job] = entry = {"per_joint": margin.copy()}
        else:
            entry["per_joint"] = np.minimum(entry["per_joint"], margin)
        if rec.factor > SLOWED_MIN_FACTOR:
            slowed.append({"job": job, "move": index, "motion": rec.move, "factor": round(rec.factor, 6)})
        if not rec.fits:
            overloaded.append({"job": job, "move": index, "motion": rec.move})
    margins = {}
    for job, entry in per_job.items():
        m = entry["per_joint"]
        worst = int(np.argmin(m))
        margins[job] = {"worst": round(float(m[worst]), 6), "worst_joint": worst + 1,
                        "per_joint": [round(float(v), 6) for v in m]}
    worst_all = min((v["worst"] for v in margins.values()), default=None)
    return {
        "checked": payload is not None,
        "payload_kg": round(payload.mass_kg, 6) if payload is not None else 0.0,
        "payload_com_flange_m": ([round(v, 6) for v in payload.com_tool_m] if payload is not None
                                 else [0.0, 0.0, 0.0]),
        "rated_torque_nm": [float(v) for v in np.asarray(rated_torque_nm, dtype=float)],
        "min_torque_margin": worst_all,
        "torque_margin_per_job": margins,
        "slowed_moves": slowed,
        "overloaded_moves": overloaded,
    }
