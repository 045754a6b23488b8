"""Measure the floor track's stop in the cell's own MuJoCo model: the carriage with the arm on it.

The robot controller stops a robot on a track along its path, the carriage with the arm: the
path rate ramps down linearly in the braking time (IEC 60204-1 category 2, controllers/robot.py).
The test here drives the carriage's servo setpoint from rest at the rail's acceleration to its
speed, cruises until the servo lags steadily, and at the trigger ramps the speed down linearly in
`braking_time_s`; the arm's servos hold its home pose. The stopping time runs from the trigger
until both the carriage (the slide joint's qvel) and the TCP (MuJoCo's own velocity of the site)
stay below 1 mm/s: the carriage part of ISO 13855's T, beside the arm's (cell.safety_stopping).
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
from numpy.typing import ArrayLike

from cell.errors import ModelError
from cell.safety_stopping import CRUISE_S, HOLD_S, MAX_STOP_S, STANDSTILL_MPS

START_M = 0.05   # the test starts this far from the travel's start, m


@dataclass(frozen=True)
class TrackStop:
    """One carriage stop: times in s, distances in m, speeds in m/s."""
    stopping_time_s: float        # trigger -> carriage and TCP below STANDSTILL_MPS for good
    stopping_distance_m: float    # carriage travel from the trigger to standstill
    speed_at_trigger_mps: float   # carriage speed (qvel) at the trigger


def measure_track_stop(model: mujoco.MjModel, track_qpos: int, track_dof: int, track_act: int,
                       robot_qpos: ArrayLike, robot_act: ArrayLike, q_home: ArrayLike,
                       tcp_site: int, speed_mps: float, accel_mps2: float,
                       braking_time_s: float, travel_m: float) -> TrackStop:
    """Drive the carriage at `speed_mps` along its travel (`travel_m` long) and stop it in
    `braking_time_s` (see the module docstring); the arm's joints (`robot_qpos`, actuators
    `robot_act`, the track's first) hold `q_home`."""
    if speed_mps <= 0.0 or accel_mps2 <= 0.0 or braking_time_s <= 0.0:
        raise ModelError("track stop test: expected a speed, an acceleration and a braking "
                         "time > 0")
    ramp_s = speed_mps / accel_mps2
    need = speed_mps * (ramp_s / 2.0 + CRUISE_S + braking_time_s / 2.0)
    if START_M + need > travel_m:
        raise ModelError(f"track stop test: it needs {START_M + need:.2f} m of track, the travel "
                         f"is {travel_m:.2f} m")
    d = mujoco.MjData(model)
    q = np.array(q_home, dtype=float)
    q[0] = START_M
    d.qpos[np.asarray(robot_qpos)] = q
    d.ctrl[np.asarray(robot_act)] = q
    mujoco.mj_forward(model, d)
    dt = model.opt.timestep
    t_trigger = ramp_s + CRUISE_S
    vel6 = np.zeros(6)
    setpoint, t, last_moving = START_M, 0.0, None
    s_trigger = v_trigger = None
    while t < t_trigger + MAX_STOP_S:
        if t < ramp_s:
            v = accel_mps2 * t
        elif t < t_trigger:
            v = speed_mps
        else:
            v = speed_mps * max(0.0, 1.0 - (t - t_trigger) / braking_time_s)
        setpoint += v * dt
        d.ctrl[track_act] = setpoint
        mujoco.mj_step(model, d)
        t += dt
        if t < t_trigger:
            continue
        if s_trigger is None:
            s_trigger, v_trigger = float(d.qpos[track_qpos]), float(d.qvel[track_dof])
        mujoco.mj_objectVelocity(model, d, mujoco.mjtObj.mjOBJ_SITE, tcp_site, vel6, 0)
        if max(abs(float(d.qvel[track_dof])), float(np.linalg.norm(vel6[3:]))) >= STANDSTILL_MPS:
            last_moving = t
        elif last_moving is not None and t - last_moving >= HOLD_S:
            break
    else:
        raise ModelError(f"track stop test: the carriage did not stand still within {MAX_STOP_S} s")
    return TrackStop(stopping_time_s=(last_moving if last_moving is not None else t_trigger)
                     - t_trigger,
                     stopping_distance_m=float(d.qpos[track_qpos]) - (s_trigger or 0.0),
                     speed_at_trigger_mps=v_trigger or 0.0)
