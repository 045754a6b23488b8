"""`workcell check`: validate a scenario without running it.

Loads and validates every key, assembles and compiles the cell model, derives the taught points
and checks every one with IK (a station out of reach is an error naming its scenario key), then
composes the whole cell as a run would (plant, controllers, signal image, the PLC scan and the
path-update period as whole multiples of the physics timestep) and plans every job of one steady
cycle, so a scenario that passes the check starts running. Nothing is simulated.
"""

from __future__ import annotations

from cell.analytic import analytic_cycle
from cell.errors import ScenarioError
from cell.runner import build_cell
from cell.scenario import load
from controllers.robot_planner import PlanningError


def check_scenario(name: str | None) -> str:
    """A short summary of a valid scenario; raises CellError for the first problem found."""
    scenario = load(name)
    if scenario.in_line:
        from cell.inline_tools import check_inline
        return check_inline(scenario)
    cell = build_cell(scenario)
    source = scenario.source or scenario.name
    try:
        estimate, _ = analytic_cycle(cell)
    except PlanningError as exc:
        raise ScenarioError(f"{source}: robot program: {exc}") from None
    m = cell.cmap.model
    programs = cell.programs or [cell.program]
    points = sum(len(p.points) for p in programs)
    jobs = sum(len(p.jobs) for p in programs)
    robots = f"{len(programs)} robots, " if len(programs) > 1 else ""
    lines = [f"{source}: ok",
             f"  layout {scenario.layout}, {robots}gripper {scenario.gripper.kind}, "
             f"{points} taught points, {jobs} jobs, all within reach",
             f"  model: {m.nbody} bodies, {m.ngeom} geoms, {m.nu} actuators, {m.nsensor} sensors, "
             f"timestep {m.opt.timestep * 1000:g} ms",
             f"  PLC scan {scenario.run.scan_s * 1000:g} ms ({cell.sim.n_scan} steps), path rate "
             f"{scenario.run.path_rate_hz:g} Hz ({cell.sim.n_path} steps), "
             f"{len(cell.image.names())} signals",
             f"  analytic cycle estimate {estimate:.2f} s"]
    return "\n".join(lines)
