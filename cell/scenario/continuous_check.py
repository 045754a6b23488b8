"""Checks of a continuous in-line cell's scenario (transfer.kind = "continuous") beyond each key's
type and range: where the sync sensor, the parts and the tracking windows lie along the belt.

Belt coordinates are a part centre's distance along the transfer from the load end (x = 0, where
the loader sets the part down), parts `size_m[0]` long along the belt. The sync sensor must lie
past a just-loaded part's leading face, and the parts must not touch (pitch longer than a part).
Each station's window (relative to its `x_m`) must be ordered, start where the part has already
been latched, and end with the part's trailing face still on the belt before the unload end. With
the moving baseline each robot's rail must carry it through the window. On the floor, no robot's
pedestal (or rail, with its end stops) may stand on the belt's footprint or on another robot's.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from cell.build.assemble import PEDESTAL_HALF_XY_M, polygons_overlap
from cell.build.continuous_model import RAIL_HOME_M
from cell.build.inline_model import world_T_transfer
from cell.devices.rail import BEAM_HALF_WIDTH_M, BEAM_OVERRUN_M
from cell.devices.tracking_belt import BELT_OVERRUN_M, belt_half_width_m
from cell.errors import ScenarioError


def check_continuous(scenario: Any, file: str) -> None:
    """Raise ScenarioError naming the file, the key and what was expected (module docstring)."""
    tf = scenario.transfer
    length = float(scenario.part.size_m[0])
    half = length / 2
    if tf.sync_sensor_m <= half:
        raise ScenarioError(f"{file}: transfer.sync_sensor_m: expected more than half a part "
                            f"length past the load end (> {half:g} m), got {tf.sync_sensor_m:g}")
    if tf.pitch_m <= length:
        raise ScenarioError(f"{file}: transfer.pitch_m: expected more than the part's length "
                            f"along the belt ({length:g} m, part.size_m[0]), got {tf.pitch_m:g}")
    latched_at = tf.sync_sensor_m - half
    for k, st in enumerate(scenario.stations):
        key = f"stations[{k}]"
        if not st.window_start_m <= st.window_max_start_m:
            raise ScenarioError(f"{file}: {key}.window_max_start_m: expected at least "
                                f"window_start_m ({st.window_start_m:g}), got "
                                f"{st.window_max_start_m:g}")
        if not st.window_max_start_m < st.window_end_m:
            raise ScenarioError(f"{file}: {key}.window_end_m: expected more than "
                                f"window_max_start_m ({st.window_max_start_m:g}), got "
                                f"{st.window_end_m:g}")
        if st.x_m + st.window_start_m <= latched_at:
            raise ScenarioError(f"{file}: {key}.window_start_m: the window must start downstream "
                                f"of where the sync sensor latches a part (x = {latched_at:g} m): "
                                f"expected more than {latched_at - st.x_m:g}, got "
                                f"{st.window_start_m:g}")
        if st.x_m + st.window_end_m + half > tf.length_m:
            raise ScenarioError(f"{file}: {key}.window_end_m: the window must end with the part "
                                f"on the belt before the unload end ({tf.length_m:g} m): expected "
                                f"at most {tf.length_m - half - st.x_m:g}, got {st.window_end_m:g}")
        if tf.baseline == "moving":
            need = RAIL_HOME_M + st.window_end_m - st.window_start_m
            if tf.rail_length_m < need:
                raise ScenarioError(f"{file}: transfer.rail_length_m: the rail of station "
                                    f"{st.name} must carry its robot through the window: expected "
                                    f"at least {need:g} m, got {tf.rail_length_m:g}")
    _footprints_apart(scenario, file)


def _rectangle(x0: float, x1: float, half_y: float, T: np.ndarray, y0: float = 0.0) -> np.ndarray:
    """Corners on the floor of x0..x1 along the transfer, y0 +- half_y across it."""
    local = np.array([[x0, y0 - half_y], [x1, y0 - half_y], [x1, y0 + half_y], [x0, y0 + half_y]])
    return local @ T[:2, :2].T + T[:2, 3]


def _footprints_apart(scenario: Any, file: str) -> None:
    """ScenarioError naming the robot's base_xyz when its pedestal (or its rail) overlaps the
    belt's footprint or another robot's."""
    tf = scenario.transfer
    T = world_T_transfer(scenario)
    half_w = belt_half_width_m(float(scenario.part.size_m[1]))
    placed = [(f"the belt of transfer {tf.name}",
               _rectangle(-BELT_OVERRUN_M, tf.length_m + BELT_OVERRUN_M, half_w, T))]
    inv = np.linalg.inv(T)
    for k, rb in enumerate(scenario.robots):
        base = np.asarray(rb.base_xyz[:2], dtype=float)
        if tf.baseline == "moving":
            local = inv[:2, :2] @ base + inv[:2, 3]
            x0 = local[0] - RAIL_HOME_M
            mine = _rectangle(x0 - BEAM_OVERRUN_M, x0 + tf.rail_length_m + BEAM_OVERRUN_M,
                              BEAM_HALF_WIDTH_M, T, local[1])
            what = f"robot {rb.name}'s rail"
        else:
            h = PEDESTAL_HALF_XY_M
            mine = np.array([[-h, -h], [h, -h], [h, h], [-h, h]]) + base
            what = f"robot {rb.name}'s pedestal"
        for other, theirs in placed:
            if polygons_overlap(mine, theirs):
                raise ScenarioError(f"{file}: robots[{k}].base_xyz: {what} at {list(rb.base_xyz)} "
                                    f"overlaps {other} on the floor; expected the footprints apart")
        placed.append((what, mine))
