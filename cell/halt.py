"""The report's `halt` key: whether the cell ended the run stopped on an alarm, since when, why.

A halt is the cell stopped on an alarm with no part finished since: at the end of the run the
cell controller's `alarm.active` names an alarm that rose after the last finished part left
the cell (or before any did). `t_s` is when the first such alarm still active rose, `reason` its
name and detail (`robot_fault: timeout: job 'place.0' ...`); several are joined with "; ".
The key is always there: `{"halted": false, "t_s": null, "reason": null}` when the cell was
producing or idle without an alarm at the end.
"""

from __future__ import annotations

from typing import Any

from controllers.alarms import AlarmRecord
from controllers.cell_controller import CellController


def halt_of(active: list[AlarmRecord], last_finished_s: float | None) -> dict[str, Any]:
    """The `halt` key from the alarms still active at the end and the last finish time (s)."""
    since = [a for a in active if last_finished_s is None or a.t_on >= last_finished_s]
    if not since:
        return {"halted": False, "t_s": None, "reason": None}
    since.sort(key=lambda a: (a.t_on, a.name))
    reason = "; ".join(f"{a.name}: {a.detail}" if a.detail else a.name for a in since)
    return {"halted": True, "t_s": since[0].t_on, "reason": reason}


def halt_section(cell: Any) -> dict[str, Any]:
    """The `halt` key of a cell that has run (cell.runner.Cell)."""
    active: list[AlarmRecord] = []
    for ctrl in cell.controllers.of_type(CellController):
        alarms = ctrl.faults.alarms
        named = {n for n in str(cell.image[alarms.active_signal]).split(",") if n}
        active += [r for r in alarms.records if r.t_off is None and r.name in named]
    done = [p.completed_s for p in cell.plant.ledger.parts if p.completed_s is not None]
    return halt_of(active, max(done) if done else None)
