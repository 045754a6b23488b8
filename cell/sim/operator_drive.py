"""The operator (a person model, models/operator) walking the paths the scenario's events give.

Not a device: the person the safety devices sense. `walk(t, waypoints)` starts a walk from where
the operator stands through `waypoints` ((x, y, dwell_s), cell.devices.operator.OperatorPath at
the scenario's `operator_speed_mps`); `write(t)` drives the model's planar servos along it each
scan, and holds the operator at the walk's end (or at `[safety] operator_xy`) otherwise.
"""

from __future__ import annotations

from collections.abc import Sequence

import mujoco
import numpy as np

from cell.devices.operator import SERVO_ACTUATORS, OperatorPath


class OperatorDrive:
    """The operator attached under `prefix` (`op1/`), standing at `xy` (m) until told to walk."""

    def __init__(self, prefix: str, m: mujoco.MjModel, d: mujoco.MjData,
                 xy: tuple[float, float], speed_mps: float) -> None:
        self.d = d
        self.speed_mps = speed_mps
        self.act = np.array([m.actuator(f"{prefix}{a}").id for a in SERVO_ACTUATORS])
        self.qpos = np.array([m.jnt_qposadr[m.joint(f"{prefix}{j}").id] for j in ("x", "y", "yaw")])
        self.path: OperatorPath | None = None
        x0, y0 = xy
        self._hold = np.array([x0, y0, 0.0, 0.0, 0.0, 0.0])
        d.qpos[self.qpos] = (x0, y0, 0.0)
        d.ctrl[self.act] = self._hold
        mujoco.mj_forward(m, d)

    def walk(self, t: float, waypoints: Sequence[Sequence[float]]) -> float:
        """Walk from here through `waypoints` from `t` (s); the time the walk ends, s."""
        here = self.d.qpos[self.qpos]
        points = [(float(here[0]), float(here[1]), 0.0)] + [tuple(w) for w in waypoints]
        self.path = OperatorPath(points, speed_mps=self.speed_mps, mode="dwell", start_s=t,
                                 initial_yaw=float(here[2]))
        end = self.path.position(self.path.end_s)
        self._hold = np.array([end[0], end[1], self.path.yaw(self.path.end_s), 0.0, 0.0, 0.0])
        return self.path.end_s

    def write(self, t: float) -> None:
        """The servo targets of the walk at `t`, or the standing pose."""
        self.d.ctrl[self.act] = self.path.servo_targets(t) if self.path is not None else self._hold
