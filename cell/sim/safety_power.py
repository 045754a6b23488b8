"""The robot's drive power: safe torque off with holding brakes, and the return to the path.

`DrivePower.set(False)` is what a category 0 stop (or the end of a category 1 stop) does to the
motors: the drives' torque is removed (IEC 61800-5-2 safe torque off: the position servos' gain and
damping set to zero, their gravity feed-forward removed) and the spring-applied holding brakes
close (a Coulomb friction torque on every joint, `dof_frictionloss`, with a stiff constraint;
on a floor track the carriage's servo and brake too: its axis is the robot's first joint).
`set(True)` releases the brakes and gives the drives their gains back.

`PoweredServo` stands between the robot controller and the motors (what the servo amplifier sees):
while the power is off the controller's setpoints are not followed; when it returns, the drive
starts from where the brakes held the arm and closes the gap to the controller's setpoint at
`RESYNC_RAD_S` per joint, so the arm does not jump back to the path (the controller's stop ramp
may have run on after the brakes caught the arm in a category 0 stop).
"""

from __future__ import annotations

from typing import Any

import mujoco
import numpy as np

from cell.build.cellmap import CellMap
from cell.devices.rail import RAIL_BRAKE_N
from cell.kinematics.arm6 import load_arm6

# Brake friction constraint: the stiffest MuJoCo allows (time constant clamped to 2 timesteps) and
# an impedance near 1, so the braked arm creeps less than 0.1 mm/s under gravity (measured on
# models/arm6/scene.xml: 0.03 mm/s; MuJoCo's default (0.02, 1) solref let it creep 15 mm/s).
BRAKE_SOLREF = (0.002, 1.0)
BRAKE_SOLIMP = (0.999, 0.9999, 0.001, 0.5, 2.0)
# Return-to-path speed after the power comes back, per joint: 0.2 rad/s is 0.2 m/s at the 1 m
# reach of arm6, below the 250 mm/s of reduced speed (ISO 10218-1 5.6), rad/s.
RESYNC_RAD_S = 0.2


class DrivePower:
    """Safe torque off and holding brakes of one robot's joints in the compiled model."""

    def __init__(self, m: mujoco.MjModel, cmap: CellMap) -> None:
        self.m = m
        self.act = np.asarray(cmap.robot_act)
        self.dof = np.asarray(cmap.robot_dof)
        self.bodies = np.array(sorted(cmap.robot_bodies))
        self.gain = m.actuator_gainprm[self.act, 0].copy()
        self.bias = m.actuator_biasprm[self.act, 1:3].copy()
        self.gravcomp = m.body_gravcomp[self.bodies].copy()
        self.friction = m.dof_frictionloss[self.dof].copy()
        # Holding brakes rated at the joints' torque limits (models/arm6/dh.toml: 300, 300, 150,
        # 30, 30, 15 N m), the usual sizing of a servo motor's holding brake (at least the
        # motor's peak torque at the joint); they hold the arm against gravity (at most 165 N m
        # on J2 with a 6 kg payload, models/arm6/README.md), N m.
        self.brake_nm = np.asarray(load_arm6().torque, dtype=float)
        if cmap.rails:   # the floor track's axis first (its joint is the robot's first): N
            self.brake_nm = np.concatenate([[RAIL_BRAKE_N], self.brake_nm])
        m.dof_solref[self.dof] = BRAKE_SOLREF   # used by friction loss only: zero while powered
        m.dof_solimp[self.dof] = BRAKE_SOLIMP
        self.on = True
        self.cuts = 0

    def set(self, on: bool) -> None:
        """Power on (brakes released, servos active) or off (torque off, brakes applied)."""
        if on == self.on:
            return
        m = self.m
        if on:
            m.actuator_gainprm[self.act, 0] = self.gain
            m.actuator_biasprm[self.act, 1:3] = self.bias
            m.body_gravcomp[self.bodies] = self.gravcomp
            m.dof_frictionloss[self.dof] = self.friction
        else:
            m.actuator_gainprm[self.act, 0] = 0.0
            m.actuator_biasprm[self.act, 1:3] = 0.0
            m.body_gravcomp[self.bodies] = 0.0
            m.dof_frictionloss[self.dof] = self.brake_nm
            self.cuts += 1
        self.on = on


class PoweredServo:
    """The robot controller's servo output through the drives; see the module docstring."""

    def __init__(self, robot: Any, power: DrivePower, resync_rad_s: float = RESYNC_RAD_S) -> None:
        self.robot = robot
        self.power = power
        self.resync_rad_s = resync_rad_s
        self._was_on = True
        self._offset: np.ndarray | None = None
        self._t_last: float | None = None

    def __getattr__(self, name: str) -> Any:
        return getattr(self.robot, name)   # the controller's figures (moving, scaler, ...)

    def servo(self, t: float, q_measured: np.ndarray) -> np.ndarray:
        """The controller's setpoint, held at the arm while unpowered, blended back after."""
        q_sp = self.robot.servo(t, q_measured)
        dt = 0.0 if self._t_last is None else t - self._t_last
        self._t_last = t
        if not self.power.on:
            self._was_on = False
            return np.array(q_measured, dtype=float)
        if not self._was_on:
            self._was_on = True
            self._offset = np.asarray(q_measured, dtype=float) - q_sp
        if self._offset is None:
            return q_sp
        shrink = self.resync_rad_s * dt
        self._offset = np.sign(self._offset) * np.maximum(np.abs(self._offset) - shrink, 0.0)
        out = q_sp + self._offset
        if not np.any(self._offset):
            self._offset = None
        return out
