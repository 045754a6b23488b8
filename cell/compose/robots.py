"""The servo of a cell with several robots: each robot controller's servo on its own joints.

The simulation loop calls one servo per path-update period with the measured joints of every
robot, one robot after the other (the plant's `robot_q`), and commands the setpoints it returns
the same way (`set_robot_setpoint`). `RobotGroup` splits the vector by robot, runs each robot
controller's `servo` on its slice and joins the setpoints; it is moving while any robot is.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np


class RobotGroup:
    """Robot controllers (`servo(t, q) -> q_setpoint`, `moving`) as one servo of all joints."""

    def __init__(self, robots: Sequence[Any]) -> None:
        self.robots = list(robots)
        sizes = [r.robot.n for r in self.robots]
        ends = np.cumsum(sizes)
        self._slices = [slice(int(e - n), int(e)) for n, e in zip(sizes, ends)]
        self._q_sp = np.zeros(int(ends[-1]))

    def servo(self, t: float, q_measured: np.ndarray) -> np.ndarray:
        """Every robot's setpoint for its slice of `q_measured` (rad, or m for a slide)."""
        q_sp = self._q_sp.copy()
        for robot, s in zip(self.robots, self._slices):
            q_sp[s] = robot.servo(t, q_measured[s])
        return q_sp

    @property
    def moving(self) -> bool:
        """Whether any robot has an active trajectory."""
        return any(r.moving for r in self.robots)
