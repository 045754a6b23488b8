"""The safety scanner's plant side: the operator's distance to the robot, `safety.operator_distance_m`.

Input: `safety.operator_distance_m`, the horizontal distance from the operator's outline to the
nearest robot point, m, for speed and separation monitoring (ISO/TS 15066; controllers/safety.py).
The robot points are its bodies' origins and the TCP, as a scanner's protective field around the
robot would be drawn; the uncertainty terms of SSM cover the link radii. The person is measured
at their pelvis, less `OPERATOR_HALF_BREADTH_M`. No outputs. A cell has the scanner only when
`[safety.ssm]` is enabled.
"""

from __future__ import annotations

from collections.abc import Iterable

import mujoco
import numpy as np

from cell.io_decl import SignalDecl, safety_scanner_signals
from cell.signals import SignalImage
from cell.sim.blocks.base import DeviceIO

# Half the operator's overall breadth with the arms (models/operator/README.md: 0.55 m): the sensed
# distance is to the person's outline, not to the pelvis, m.
OPERATOR_HALF_BREADTH_M = 0.275


class SafetyScannerIO(DeviceIO):
    """The scanner watching the operator attached under `operator_prefix` (`op1/`) and the robot
    given by its bodies and TCP site."""

    def __init__(self, m: mujoco.MjModel, d: mujoco.MjData, operator_prefix: str,
                 robot_bodies: Iterable[int], tcp_site: int, name: str = "scanner") -> None:
        self.name = name
        self.d = d
        self.op_site = m.site(f"{operator_prefix}pelvis").id
        self.robot_points = np.array(sorted(robot_bodies))
        self.tcp_site = tcp_site
        (self._sig_distance,) = (s.name for s in safety_scanner_signals())

    def signals(self) -> tuple[SignalDecl, ...]:
        return safety_scanner_signals()

    def operator_distance_m(self) -> float:
        """Sensed horizontal distance from the operator's outline to the nearest robot point, m."""
        p = self.d.site_xpos[self.op_site][:2]
        pts = np.vstack([self.d.xpos[self.robot_points][:, :2], self.d.site_xpos[self.tcp_site][:2]])
        return max(0.0, float(np.min(np.linalg.norm(pts - p, axis=1))) - OPERATOR_HALF_BREADTH_M)

    def read(self, t: float, image: SignalImage) -> None:
        image[self._sig_distance] = self.operator_distance_m()
