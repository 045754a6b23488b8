"""`workcell check`: validate a scenario without running it.

Loads and validates every key, assembles and compiles the cell model, derives the taught points
and checks every one with IK (a station out of reach is an error naming its scenario key).
"""

from __future__ import annotations

from cell.build.cellmap import compile_cell
from cell.build.program import build_program
from cell.scenario import load


def check_scenario(name: str | None) -> str:
    """A short summary of a valid scenario; raises CellError for the first problem found."""
    scenario = load(name)
    cmap = compile_cell(scenario)
    program = build_program(scenario, cmap)
    m = cmap.model
    lines = [f"{scenario.source}: ok",
             f"  layout {scenario.layout}, gripper {scenario.gripper.kind}, "
             f"{len(program.points)} taught points, {len(program.jobs)} jobs, all within reach",
             f"  model: {m.nbody} bodies, {m.ngeom} geoms, {m.nu} actuators, {m.nsensor} sensors, "
             f"timestep {m.opt.timestep * 1000:g} ms"]
    return "\n".join(lines)
