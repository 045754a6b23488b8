"""Shared by the in-line lines' recording tests: a recorded run read back with Rerun's reader,
and the bodies of a run missing from its recording."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import mujoco

from cell.recording.paths import body_entity, signal_entity
from cell.recording.readback import read_recording
from cell.recording.session import attach_recorder, finish_recording, make_recorder
from cell.runner import build_cell, run_cell, scenario_with
from cell.scenario import load


def record_line(name: str, duration_s: float, folder: Path) -> tuple[Any, Any]:
    """Run scenario `name` for `duration_s` (seed 0) with a recorder; the cell and the recording."""
    scenario = scenario_with(load(name), 0, duration_s, None)
    path = folder / "line.rrd"
    recorder = make_recorder(scenario, path)
    cell = build_cell(scenario, recorder=recorder)
    attach_recorder(cell, recorder)
    report = run_cell(cell, 0, duration_s)
    finish_recording(cell, recorder, report, path)
    return cell, read_recording(path)


def missing_signals(cell: Any, rec: Any) -> list[str]:
    """Signals of the cell's image with no entity in the recording."""
    return [n for n in cell.image.names() if signal_entity(n) not in rec.entities]


def missing_bodies(cell: Any, rec: Any, bodies: list[int]) -> list[str]:
    """Names of the MuJoCo bodies among `bodies` with no entity in the recording."""
    m = cell.cmap.model
    return [mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_BODY, b) for b in bodies
            if body_entity(m, b) not in rec.entities]
