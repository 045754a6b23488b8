"""Run a composed cell and report: scenario -> cell (cell.compose) -> run -> report.

`build_cell` and `Cell` are re-exported from cell.compose, the one place that composes.
"""

from __future__ import annotations

import dataclasses
import time
from typing import Any

from cell.compose.cell import Cell, build_cell
from cell.report import make_report
from cell.scenario import Scenario, load

__all__ = ["Cell", "build_cell", "make_report", "run_cell", "run_scenario", "scenario_with"]


def run_cell(cell: Cell, parts: int, duration_s: float, progress: bool = False,
             chunk_s: float = 1.0) -> dict[str, Any]:
    """Run until `parts` are finished (0: no limit) or `duration_s` has passed; return the report."""
    sim, ledger = cell.sim, cell.plant.ledger
    wall0 = time.perf_counter()
    bar = _progress(progress, parts, duration_s)
    t = 0.0
    while t < duration_s - 1e-9:
        t = min(duration_s, sim.t + chunk_s)
        sim.advance(t)
        done = ledger.counts()["parts_completed"]
        if bar is not None:
            bar.update(done, sim.t)
        if parts and done >= parts:
            break
    if bar is not None:
        bar.close()
    wall = time.perf_counter() - wall0
    return make_report(cell, wall)


def scenario_with(scenario: Scenario, parts: int | None, duration_s: float | None,
                  seed: int | None) -> Scenario:
    """The scenario with the CLI's overrides of run.parts, run.duration_s and run.seed."""
    run = scenario.run
    changes = {k: v for k, v in (("parts", parts), ("duration_s", duration_s), ("seed", seed))
               if v is not None}
    if "parts" in changes and "duration_s" not in changes and changes["parts"] > 0:
        # Enough time for the parts asked for: a generous bound, the part count stops the run.
        changes["duration_s"] = max(run.duration_s, 120.0 * changes["parts"])
    return dataclasses.replace(scenario, run=dataclasses.replace(run, **changes))


def run_scenario(name: str | None = None, *, parts: int | None = None,
                 duration_s: float | None = None, seed: int | None = None,
                 rrd: str | None = None, rrd_rate_hz: float = 30.0,
                 progress: bool = False,
                 overrides: tuple[tuple[str, Any], ...] = ()) -> dict[str, Any]:
    """Load, build and run a scenario; the report as a dict (see cell.report). `overrides`
    are (key, value) pairs set in the scenario as `--set KEY=VALUE` does."""
    scenario = scenario_with(load(name, dict(overrides)) if overrides else load(name), parts,
                             duration_s, seed)
    recorder = None
    if rrd:
        from cell.recording.session import make_recorder
        recorder = make_recorder(scenario, rrd, rate_hz=rrd_rate_hz)
    cell = build_cell(scenario, recorder=recorder)
    if recorder is not None:
        from cell.recording.session import attach_recorder
        attach_recorder(cell, recorder)
    report = run_cell(cell, scenario.run.parts, scenario.run.duration_s, progress=progress)
    if recorder is not None:
        from cell.recording.session import finish_recording
        finish_recording(cell, recorder, report, rrd)
    return report


class _Bar:
    """A rich progress bar over parts (or simulated time when no part count is given)."""

    def __init__(self, parts: int, duration_s: float) -> None:
        from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn
        self.parts = parts
        self.p = Progress(TextColumn("[progress.description]{task.description}"), BarColumn(),
                          TextColumn("{task.completed:.0f}/{task.total:.0f}"), TimeElapsedColumn(),
                          transient=True)
        self.task = self.p.add_task("parts" if parts else "sim s", total=parts or duration_s)
        self.p.start()

    def update(self, done: int, t: float) -> None:
        self.p.update(self.task, completed=done if self.parts else t,
                      description=f"t={t:7.1f} s parts {done}")

    def close(self) -> None:
        self.p.stop()


def _progress(enabled: bool, parts: int, duration_s: float) -> _Bar | None:
    return _Bar(parts, duration_s) if enabled else None
