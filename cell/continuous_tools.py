"""`workcell check` and `workcell sequence` of a continuous in-line cell (transfer.kind =
"continuous").

`check_continuous_line` composes the cell as a run would and solves every station's tracked path
offline (`TrackingServo.dry_run`) for a part started at the window's start distance and for one
started at its maximum start distance, at the scenario's belt speed: a point out of the robot's
reach is an error naming the station's window. `describe_continuous` prints each station's state
table, its work on a part (sync, work, return, with the window's limits) and the line's analytic
estimate (speed / pitch parts per second and where it stops holding).
"""

from __future__ import annotations

from typing import Any

from cell.errors import ScenarioError
from cell.runner import build_cell
from cell.scenario import Scenario


def _check_reach(cell: Any) -> list[tuple[Any, int]]:
    """Each station with its dry run's point count; ScenarioError for a point out of reach."""
    sc = cell.scenario
    v, rate = sc.transfer.speed_mps, sc.run.path_rate_hz
    out = []
    for k, st in enumerate(cell.stations):
        spec = st.spec
        for key, rel in (("window_start_m", spec.window_start_m),
                         ("window_max_start_m", spec.window_max_start_m)):
            n, bad, first = st.robot.dry_run(spec.x_m + rel, v, rate)
            if bad:
                raise ScenarioError(
                    f"{sc.source}: stations[{k}].{key}: robot {st.robot.name} cannot reach its "
                    f"tracked path on a part started there at {v:g} m/s ({bad} of {n} points out "
                    f"of reach, the first {first:.2f} s after the start)")
        out.append((st, n))
    return out


def check_continuous_line(scenario: Scenario) -> str:
    """A short summary of a valid continuous line; raises CellError for the first problem."""
    cell = build_cell(scenario)
    checked = _check_reach(cell)
    m = cell.cmap.model
    tf = scenario.transfer
    est = cell.tracking_analytic()
    lines = [f"{scenario.source}: ok",
             f"  layout in_line, {len(cell.stations)} stations, {len(cell.robots)} robots, "
             f"transfer {tf.name} continuous at {tf.speed_mps:g} m/s, {tf.baseline} baseline, "
             f"parts every {tf.pitch_m:g} m",
             f"  model: {m.nbody} bodies, {m.ngeom} geoms, {m.nu} actuators, {m.nsensor} sensors, "
             f"timestep {m.opt.timestep * 1000:g} ms",
             f"  PLC scan {scenario.run.scan_s * 1000:g} ms ({cell.sim.n_scan} steps), path rate "
             f"{scenario.run.path_rate_hz:g} Hz ({cell.sim.n_path} steps), "
             f"{len(cell.image.names())} signals"]
    for st, n in checked:
        w = st.controller.window
        lines.append(f"  station {st.spec.name} ({st.robot.name}): window {w.start_m:+g} / "
                     f"{w.max_start_m:+g} / {w.end_m:+g} m, tracked path in reach ({n} points "
                     "from either start)")
    lines.append(f"  analytic {est['parts_per_s']:.4f} parts/s (speed / pitch), holds up to "
                 f"{est['holds_up_to_mps']:.4f} m/s ({est['limited_by']}: {est['limit']})")
    return "\n".join(lines)


def describe_continuous(scenario: Scenario) -> str:
    """The stations' state tables, each station's work on a part, the line's estimate."""
    cell = build_cell(scenario)
    tf = scenario.transfer
    header = (f"{scenario.source}: {scenario.name}, transfer continuous at {tf.speed_mps:g} m/s "
              f"({tf.baseline} baseline), PLC scan {scenario.run.scan_s * 1000:g} ms, robot "
              f"path rate {scenario.run.path_rate_hz:g} Hz")
    tables = [item.describe() for item in cell.controllers.items if hasattr(item, "describe")]
    est = cell.tracking_analytic()
    works = []
    for st in cell.stations:
        spec, servo = st.spec, st.robot
        u = spec.x_m + spec.window_start_m
        sync = servo.sync_time_s(u, tf.speed_mps)
        cycle = servo.cycle_s(u, tf.speed_mps)
        lim = est["per_station"][spec.name]
        works.append("\n".join([
            f"robot {servo.name} at station {spec.name}: tracks each part (seam {spec.seam})",
            f"  sync {sync:.3f} s, work {servo.path.duration_s:.3f} s (seam "
            f"{servo.path.seam_length_m * 1000:.0f} mm at {spec.process_speed_mps * 1000:g} "
            f"mm/s), return {cycle - sync - servo.path.duration_s:.3f} s",
            f"  window: start {spec.window_start_m:+g} m, max start {spec.window_max_start_m:+g} m,"
            f" end {spec.window_end_m:+g} m; fits up to {lim['window_mps']:.4f} m/s, keeps up "
            f"with the pitch up to {lim['pitch_mps']:.4f} m/s"]))
    tail = (f"analytic: speed / pitch = {est['parts_per_s']:.4f} parts/s (one part every "
            f"{tf.pitch_m / tf.speed_mps:.2f} s), holds up to {est['holds_up_to_mps']:.4f} m/s "
            f"({est['limited_by']}: {est['limit']})")
    return "\n\n".join([header, *tables, *works, tail])
