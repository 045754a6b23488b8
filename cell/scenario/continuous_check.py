"""Checks of a continuous in-line cell's scenario (transfer.kind = "continuous") beyond each key's
type and range: where the sync sensor, the parts and the tracking windows lie along the belt.

Belt coordinates are a part centre's distance along the transfer from the load end (x = 0, where
the loader sets the part down), parts `size_m[0]` long along the belt. The sync sensor must lie
past a just-loaded part's leading face, and the parts must not touch (pitch longer than a part).
Each station's window (relative to its `x_m`) must be ordered, start where the part has already
been latched, and end with the part's trailing face still on the belt before the unload end. With
the moving baseline each robot's rail must carry it through the window, and two rails must not
overlap along the line.
"""

from __future__ import annotations

from typing import Any

from cell.build.continuous_model import RAIL_HOME_M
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
    if tf.baseline == "moving":
        _rails_apart(scenario, file)


def _rails_apart(scenario: Any, file: str) -> None:
    import numpy as np
    tf = scenario.transfer
    x_dir = np.array([np.cos(np.radians(tf.yaw_deg)), np.sin(np.radians(tf.yaw_deg))])
    spans = sorted((float(np.asarray(r.base_xyz[:2]) @ x_dir) - RAIL_HOME_M, r.name)
                   for r in scenario.robots)
    for (a, ra), (b, rb) in zip(spans, spans[1:]):
        if b < a + tf.rail_length_m:
            raise ScenarioError(f"{file}: transfer.rail_length_m: the rails of {ra} and {rb} "
                                f"overlap along the line: expected at most {b - a:g} m, got "
                                f"{tf.rail_length_m:g}")
