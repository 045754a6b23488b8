"""The walking beam's plant side: its drive with its own motion profiles, its limit switches
and the nests' part-in-position sensors.

Outputs `<tf>.lift` and `<tf>.advance` each start a move of their axis to the commanded end
(lift: 0 or the top, `BEAM_DROP_M + lift_m`; advance: 0 or one pitch), timed by a trapezoid
(cell.trajectory.trapezoid) within the axis's speed and acceleration; the position servo's
setpoint follows the profile at every scan. Inputs: the limit switches (`beam_up`, `beam_down`,
`beam_forward`, `beam_back`: the axis's jointpos within `LIMIT_TOL_M` of its end), the axes'
positions (AI), and each nest's sensor (the part's underside within `IN_POSITION_MM` of the
rests' top plane).
"""

from __future__ import annotations

from typing import Any

import mujoco
import numpy as np

from cell.build.inline_transfers import TransferMap
from cell.devices.walking_beam import BEAM_DROP_M, IN_POSITION_MM
from cell.io_decl import SignalDecl
from cell.io_inline import walking_beam_signals
from cell.signals import SignalImage
from cell.sim.blocks.base import DeviceIO, SensorFrame
from cell.trajectory.trapezoid import TrapezoidalProfile, minimum_durations

LIMIT_TOL_M = 0.0005      # a limit switch closes within 0.5 mm of the axis's end (chosen)


class _Axis:
    """One axis of the beam: its servo's setpoint along a trapezoid from where it was."""

    def __init__(self, travel_m: float, speed_mps: float, accel_mps2: float) -> None:
        self.travel_m, self.speed, self.accel = travel_m, speed_mps, accel_mps2
        self.target = 0.0
        self.setpoint = 0.0
        self.profile: TrapezoidalProfile | None = None
        self.t0 = 0.0
        self.moves = 0

    def command(self, t: float, on: bool) -> None:
        target = self.travel_m if on else 0.0
        if target == self.target:
            return
        self.target = target
        self.profile = TrapezoidalProfile([self.setpoint], [target], [self.speed], [self.accel])
        self.t0 = t
        self.moves += 1

    def at(self, t: float) -> float:
        if self.profile is not None:
            self.setpoint = float(self.profile.at_time(t - self.t0)[0][0])
            if t - self.t0 >= self.profile.duration:
                self.profile = None
        return self.setpoint


class WalkingBeamIO(DeviceIO):
    """The walking beam `tm.name`; `nests` the nest sensors' signal names in nest order."""

    def __init__(self, tm: TransferMap, m: mujoco.MjModel, d: mujoco.MjData,
                 frame: SensorFrame, *, pitch_m: float, lift_m: float, speed_mps: float,
                 accel_mps2: float, lift_speed_mps: float, nests: tuple[str, ...]) -> None:
        self.name = tm.name
        self.tm, self.m, self.d, self.frame = tm, m, d, frame
        self.nests = nests
        self.lift = _Axis(BEAM_DROP_M + lift_m, lift_speed_mps, accel_mps2)
        self.advance = _Axis(pitch_m, speed_mps, accel_mps2)
        p = tm.name
        self._sig = {k: f"{p}.{k}" for k in ("lift", "advance", "beam_up", "beam_down",
                                             "beam_forward", "beam_back", "lift_m", "advance_m")}
        self._in_position_m = IN_POSITION_MM / 1000.0

    def signals(self) -> tuple[SignalDecl, ...]:
        return walking_beam_signals(self.name, self.nests)

    def report(self, sim_time_s: float) -> dict[str, Any]:
        """Moves of each axis."""
        return {"lifts": self.lift.moves, "advances": self.advance.moves}

    def read(self, t: float, image: SignalImage) -> None:
        v, tm, s = self.frame.values, self.tm, self._sig
        z, x = v[tm.lift_pos_adr], v[tm.advance_pos_adr]
        image[s["lift_m"]] = z
        image[s["advance_m"]] = x
        image[s["beam_up"]] = z >= self.lift.travel_m - LIMIT_TOL_M
        image[s["beam_down"]] = z <= LIMIT_TOL_M
        image[s["beam_forward"]] = x >= self.advance.travel_m - LIMIT_TOL_M
        image[s["beam_back"]] = x <= LIMIT_TOL_M
        tol = self._in_position_m
        for adr, name in zip(tm.nest_adr, self.nests):
            dist = v[adr]
            image[name] = 0.0 <= dist <= tol

    def write(self, t: float, image: SignalImage, scan_s: float) -> None:
        s, ctrl = self._sig, self.d.ctrl
        self.lift.command(t, bool(image[s["lift"]]))
        self.advance.command(t, bool(image[s["advance"]]))
        ctrl[self.tm.lift_act] = self.lift.at(t)
        ctrl[self.tm.advance_act] = self.advance.at(t)

    def still(self) -> bool:
        return self.lift.profile is None and self.advance.profile is None


def index_time_s(pitch_m: float, lift_m: float, speed_mps: float, accel_mps2: float,
                 lift_speed_mps: float) -> float:
    """The beam's motion time of one index (s): lift, advance, lower, each a rest-to-rest
    trapezoid (cell.trajectory.trapezoid.minimum_durations); the return runs while the
    stations work."""
    h = BEAM_DROP_M + lift_m
    t_lift = float(minimum_durations(np.array([h]), np.array([lift_speed_mps]),
                                     np.array([accel_mps2]))[0])
    t_adv = float(minimum_durations(np.array([pitch_m]), np.array([speed_mps]),
                                    np.array([accel_mps2]))[0])
    return 2.0 * t_lift + t_adv
