"""`workcell check` and `workcell sequence` of an in-line cell (layout = "in_line").

`check_inline` composes the whole cell as a run would and plans every station's program once
from home (an approach point out of reach is an error; seam points out of reach are counted:
those parts will be rejected by the seam gauge). `describe_inline` prints the transfer's, the
line's and each station's state table (and the arbiters of shared zones), the station robots'
program table, then each station robot's program with the planned time of every move, then the
analytic estimate.
"""

from __future__ import annotations

from typing import Any

from cell.errors import CellError, ScenarioError
from cell.runner import build_cell
from cell.scenario import Scenario


def _plans(cell: Any) -> list[tuple[Any, list[Any]]]:
    """Each station and its robot's program planned from home; ScenarioError naming the
    station's scenario key when it cannot be planned."""
    out = []
    for k, st in enumerate(cell.stations):
        try:
            out.append((st, st.robot.plan(0.0, st.robot.q_home)))
        except CellError as exc:
            raise ScenarioError(f"{cell.scenario.source}: stations[{k}].seam: {exc}") from None
    return out


def check_inline(scenario: Scenario) -> str:
    """A short summary of a valid in-line scenario; raises CellError for the first problem."""
    if scenario.transfer.kind == "continuous":
        from cell.continuous_tools import check_continuous_line
        return check_continuous_line(scenario)
    cell = build_cell(scenario)
    plans = _plans(cell)
    m = cell.cmap.model
    estimate, _ = cell.analytic()
    tf = scenario.transfer
    lines = [f"{scenario.source}: ok",
             f"  layout in_line, {len(cell.stations)} stations, {len(cell.robots)} robots, "
             f"transfer {tf.name} {tf.kind}, {len(cell.cmap.nests)} nests at {tf.pitch_m:g} m",
             f"  model: {m.nbody} bodies, {m.ngeom} geoms, {m.nu} actuators, {m.nsensor} sensors, "
             f"timestep {m.opt.timestep * 1000:g} ms",
             f"  PLC scan {scenario.run.scan_s * 1000:g} ms ({cell.sim.n_scan} steps), path rate "
             f"{scenario.run.path_rate_hz:g} Hz ({cell.sim.n_path} steps), "
             f"{len(cell.image.names())} signals"]
    if hasattr(cell, "check_programs"):      # every part type's program (non_synchronous)
        lines += cell.check_programs()
        plans = []
    for st, phases in plans:
        seam = st.robot.program.seam
        lines.append(f"  station {st.spec.name} ({st.robot.name}): seam {st.spec.seam} "
                     f"{seam.length * 1000:.0f} mm at {st.spec.process_speed_mps * 1000:g} mm/s, "
                     f"{st.robot.planned_unreachable} seam points out of reach")
    if cell.zones:
        lines.append("  shared zones: " + ", ".join(f"{z.name} ({', '.join(z.robots)})"
                                                     for z in cell.zones))
    lines.append(f"  analytic cycle estimate {estimate:.2f} s")
    return "\n".join(lines)


def describe_inline(scenario: Scenario) -> str:
    """The line's state tables, each robot's program with planned times, the estimate."""
    if scenario.transfer.kind == "continuous":
        from cell.continuous_tools import describe_continuous
        return describe_continuous(scenario)
    cell = build_cell(scenario)
    header = (f"{scenario.source}: {scenario.name}, transfer {scenario.transfer.kind}, "
              f"PLC scan {scenario.run.scan_s * 1000:g} ms, robot path rate "
              f"{scenario.run.path_rate_hz:g} Hz")
    tables = list(dict.fromkeys(item.describe() for item in cell.controllers.items
                                if hasattr(item, "describe")))   # the robots' program table once
    rate = scenario.run.path_rate_hz
    programs = []
    for st, phases in _plans(cell):
        rows = [f"robot {st.robot.name} at station {st.spec.name}: program on each part "
                f"(seam {st.spec.seam})", f"{'move':<12}  {'process':<7}  time s"]
        total = 0.0
        for p in phases:
            t = (len(p.q) - 1) / rate
            total += t
            rows.append(f"{p.name:<12}  {'on' if p.process else '-':<7}  {t:6.3f}")
        rows.append(f"station time (robot motion): {total:.3f} s")
        programs.append("\n".join(rows))
    estimate, breakdown = cell.analytic()
    parts = ", ".join(f"{k} {v:.2f}" for k, v in breakdown.items())
    tail = (f"analytic cycle Tc = max(station times) + index time = {estimate:.2f} s ({parts})")
    if hasattr(cell, "describe_programs"):   # programs by part type (non_synchronous)
        programs, tail = cell.describe_programs()
    return "\n\n".join([header, *tables, *programs, tail])
