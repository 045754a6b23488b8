"""The default Rerun layout of a workcell recording.

Left: the 3D cell (every geom, and the TCP path as a trail of the last `tcp_trail_s` seconds)
above the event log. Right: tabs of time
series: per robot the joint positions, velocities, torques and the TCP speed against its limit;
per device its signals; controller states; cycle times; documents such as the run's summary;
and a text log of string signals and state names. Collision geoms (MuJoCo group 3 and up) start hidden, as in MuJoCo's own viewer.

The 3D view opens on the cell's working area (`working_area_eye`): it looks at the centre of the
bounding box of the stations' points and stands back far enough for the box's bounding sphere to
fit the view. Without it Rerun frames the whole scene, which holds the parts store outside the
cell, and the cell sits small in a corner.
"""

from __future__ import annotations

import math
from collections.abc import Iterable

import numpy as np
import rerun.blueprint as rrb
from numpy.typing import ArrayLike

from cell.recording import paths
from cell.recording.paths import TIMELINE

# Length of the TCP trail in the 3D view, s: about one cycle of the first cell (13.7 s measured
# in the prototype, MUJOCO-NOTES.md), so one whole cycle's path is visible behind the cursor.
DEFAULT_TCP_TRAIL_S = 15.0
# Vertical field of view of Rerun's 3D eye, rad (re_view_spatial, eye.rs: DEFAULT_FOV_Y = 55 deg).
EYE_FOV_Y_RAD = math.radians(55.0)
# Where the eye stands, seen from the working area's centre: towards +x +y (the conveyor and
# pallet side; the machines' doors face the robot, so they are seen past it) and 35 deg above the
# floor. Chosen.
EYE_AZIMUTH_RAD = math.radians(45.0)
EYE_ELEVATION_RAD = math.radians(35.0)
# The bounding sphere of the working area fills 1 / FRAME_MARGIN of the view's height.
FRAME_MARGIN = 1.15
# Smallest radius framed, m: one station alone is still seen with its surroundings.
MIN_FRAME_RADIUS_M = 0.5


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


def eye_direction() -> np.ndarray:
    """Unit vector from the looked-at point to the eye (EYE_AZIMUTH_RAD, EYE_ELEVATION_RAD)."""
    c = math.cos(EYE_ELEVATION_RAD)
    return np.array([c * math.cos(EYE_AZIMUTH_RAD), c * math.sin(EYE_AZIMUTH_RAD),
                     math.sin(EYE_ELEVATION_RAD)])


def working_area_eye(points: ArrayLike) -> rrb.EyeControls3D:
    """An orbit eye on the bounding box of `points` (n x 3, world frame, m).

    It looks at the box's centre c from c + d u (u = `eye_direction()`), where the box's bounding
    sphere of radius r fits the vertical field of view: d = FRAME_MARGIN r / sin(fov_y / 2).
    """
    xyz = np.asarray(points, dtype=float).reshape(-1, 3)
    lo, hi = xyz.min(axis=0), xyz.max(axis=0)
    centre = 0.5 * (lo + hi)
    radius = max(0.5 * float(np.linalg.norm(hi - lo)), MIN_FRAME_RADIUS_M)
    distance = FRAME_MARGIN * radius / math.sin(0.5 * EYE_FOV_Y_RAD)
    return rrb.EyeControls3D(kind=rrb.Eye3DKind.Orbital,
                             position=(centre + distance * eye_direction()).tolist(),
                             look_target=centre.tolist(), eye_up=[0.0, 0.0, 1.0])


def default_blueprint(*, robots: Iterable[str], devices: Iterable[str],
                      hidden_entities: Iterable[str] = (), documents: Iterable[str] = (),
                      tcp_trail_s: float = DEFAULT_TCP_TRAIL_S,
                      working_area: ArrayLike | None = None) -> rrb.Blueprint:
    """The layout described in the module docstring for the given robots and signal devices.

    `documents`: entities holding a TextDocument (the run's summary), each a tab of its own.
    `working_area`: points (n x 3, m) the 3D view opens on (`working_area_eye`); without them
    Rerun frames the whole scene.
    """
    robots = list(robots)
    overrides: dict[str, rrb.EntityBehavior | rrb.VisibleTimeRanges] = {
        entity: rrb.EntityBehavior(visible=False) for entity in hidden_entities}
    for robot in robots:
        overrides[paths.tcp_entity(robot, "path")] = tcp_trail(tcp_trail_s)
    cell_3d = rrb.Spatial3DView(
        name="cell", origin="/", contents=[f"{paths.WORLD}/**", f"{paths.ROBOT}/*/tcp/path"],
        overrides=overrides,
        eye_controls=None if working_area is None else working_area_eye(working_area))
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
