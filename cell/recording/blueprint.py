"""The default Rerun layout of a workcell recording.

Left: the 3D cell (every geom, and the TCP path as a trail of the last `tcp_trail_s` seconds)
above the event log. Right: tabs of time
series: per robot the joint positions, velocities, torques and the TCP speed against its limit;
per device its signals; controller states; cycle times; documents such as the run's summary;
and a text log of string signals and state names. Collision geoms (MuJoCo group 3 and up) start hidden, as in MuJoCo's own viewer.
"""

from __future__ import annotations

from collections.abc import Iterable

import rerun.blueprint as rrb

from cell.recording import paths
from cell.recording.paths import TIMELINE

# Length of the TCP trail in the 3D view, s: about one cycle of the first cell (13.7 s measured
# in the prototype, MUJOCO-NOTES.md), so one whole cycle's path is visible behind the cursor.
DEFAULT_TCP_TRAIL_S = 15.0


def robot_views(robot: str) -> list[rrb.View]:
    """Time series of one robot: q, qd, tau per joint and the TCP speed with its limit."""
    base = f"{paths.ROBOT}/{paths.part(robot)}"
    return [
        rrb.TimeSeriesView(name=f"{robot} q (rad)", origin=f"{base}/joint/q"),
        rrb.TimeSeriesView(name=f"{robot} qd (rad/s)", origin=f"{base}/joint/qd"),
        rrb.TimeSeriesView(name=f"{robot} tau (N m)", origin=f"{base}/joint/tau"),
        rrb.TimeSeriesView(name=f"{robot} TCP speed (m/s)", origin=f"{base}/tcp",
                           contents=["$origin/speed", "$origin/speed_limit"]),
    ]


def tcp_trail(seconds: float) -> rrb.VisibleTimeRanges:
    """Show the TCP points of the last `seconds` up to the time cursor."""
    return rrb.VisibleTimeRanges([rrb.VisibleTimeRange(
        TIMELINE, start=rrb.TimeRangeBoundary.cursor_relative(seconds=-seconds),
        end=rrb.TimeRangeBoundary.cursor_relative())])


def default_blueprint(*, robots: Iterable[str], devices: Iterable[str],
                      hidden_entities: Iterable[str] = (), documents: Iterable[str] = (),
                      tcp_trail_s: float = DEFAULT_TCP_TRAIL_S) -> rrb.Blueprint:
    """The layout described in the module docstring for the given robots and signal devices.

    `documents`: entities holding a TextDocument (the run's summary), each a tab of its own.
    """
    robots = list(robots)
    overrides: dict[str, rrb.EntityBehavior | rrb.VisibleTimeRanges] = {
        entity: rrb.EntityBehavior(visible=False) for entity in hidden_entities}
    for robot in robots:
        overrides[paths.tcp_entity(robot, "path")] = tcp_trail(tcp_trail_s)
    cell_3d = rrb.Spatial3DView(
        name="cell", origin="/", contents=[f"{paths.WORLD}/**", f"{paths.ROBOT}/*/tcp/path"],
        overrides=overrides)
    events = rrb.TextLogView(name="events", origin=paths.EVENTS)
    series: list[rrb.View] = []
    for robot in robots:
        series.extend(robot_views(robot))
    for device in devices:
        series.append(rrb.TimeSeriesView(name=f"signals {device}",
                                         origin=f"{paths.SIGNALS}/{paths.part(device)}"))
    series.append(rrb.TimeSeriesView(name="controller states", origin=paths.STATE))
    series.append(rrb.TimeSeriesView(name="cycle time (s)", origin=paths.CYCLES))
    series.extend(rrb.TextDocumentView(name=entity.strip("/") or "document", origin=entity)
                  for entity in documents)
    text = rrb.TextLogView(name="states and text signals", origin="/",
                           contents=[f"{paths.STATE}/**", f"{paths.SIGNALS}/**", paths.CYCLES])
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Vertical(cell_3d, events, row_shares=[3, 1]),
            rrb.Vertical(rrb.Tabs(*series), text, row_shares=[3, 1]),
            column_shares=[3, 2]),
        collapse_panels=False)
