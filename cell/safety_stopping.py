"""Measure the robot's stopping time and distance in the MuJoCo model (plant side).

ISO 10218-1:2011 Annex B asks for the stopping time and distance of a category 2 (and 0/1) stop
of the main axes at full speed; ISO 13855 needs that time in T of S = K T + C. Here the arm's
position servos follow a setpoint that accelerates a joint to the test speed, cruises until the
servos track steadily, and at the trigger decelerates all joints synchronously (the stop keeps the
path) at the deceleration the robot controller uses. The stopping time is the time from the
trigger until the TCP speed (site `tcp`, from MuJoCo's own velocity of the site) falls below
1 mm/s for good; the stopping distance is the TCP path length over that time.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np
from numpy.typing import ArrayLike

from cell.errors import ModelError
from cell.paths import model_path
from cell.safety_distance import StoppingTime

ARM6_SCENE: Path = model_path("arm6", "scene.xml")
# The standstill threshold of the brief: TCP speed below 1 mm/s counts as stopped, m/s.
STANDSTILL_MPS = 0.001
# Standstill must last this long to count (no rebound of the servos afterwards), s.
HOLD_S = 0.1
# Cruise at the test speed before the trigger so the servo lag is steady, s.
CRUISE_S = 0.3
# Give up when the TCP is not still this long after the trigger, s.
MAX_STOP_S = 3.0
# Test pose of arm6 for the axes not under test: shoulder forward, elbow bent, wrist bent, rad.
# The axis under test starts AXIS_MARGIN of its range inside its limit and sweeps away from it.
ARM6_TEST_POSE = (-1.40, 0.50, 0.30, 0.0, 0.60, 0.0)
AXIS_MARGIN = 0.05


@dataclass(frozen=True)
class StoppingMeasurement:
    """Result of one stop test: times in s, distances in m, speeds in m/s."""

    stopping_time_s: float  # trigger -> TCP below STANDSTILL_MPS for good
    stopping_distance_m: float  # TCP path length from the trigger to standstill
    tcp_speed_at_trigger_mps: float
    setpoint_ramp_s: float  # the commanded deceleration time (the analytic part)
    joint_speed: tuple[float, ...]  # test joint speeds, rad/s
    joint_decel: tuple[float, ...]  # deceleration per joint, rad/s^2
    q_trigger: tuple[float, ...]  # measured joint positions at the trigger, rad
    q_stop: tuple[float, ...]  # measured joint positions at standstill, rad


def _names(model: mujoco.MjModel, prefix: str, n: int) -> tuple[list[int], list[int], int]:
    try:
        joints = [model.joint(f"{prefix}joint{i + 1}").id for i in range(n)]
        acts = [model.actuator(f"{prefix}act{i + 1}").id for i in range(n)]
        site = model.site(f"{prefix}tcp").id
    except KeyError as err:
        raise ModelError(f"stop test needs joints {prefix}joint1..{n}, actuators "
                         f"{prefix}act1..{n} and site {prefix}tcp: {err}") from None
    return joints, acts, site


def measure_stopping(
    joint_speed: ArrayLike,
    joint_decel: ArrayLike,
    q0: ArrayLike = ARM6_TEST_POSE,
    model: mujoco.MjModel | None = None,
    prefix: str = "",
    standstill_mps: float = STANDSTILL_MPS,
) -> StoppingMeasurement:
    """Drive the arm at `joint_speed` (rad/s per joint), trigger a category 2 stop, measure it.

    `joint_decel` (rad/s^2 per joint, > 0) is the controller's stopping deceleration; the stop is
    synchronous: every joint's ramp lasts T = max_i |qd_i| / a_i. The ramp up uses the same rates.
    `model` defaults to models/arm6/scene.xml; `prefix` is the arm's name prefix in it.
    """
    m = mujoco.MjModel.from_xml_path(str(ARM6_SCENE)) if model is None else model
    qd = np.asarray(joint_speed, dtype=float)
    a = np.asarray(joint_decel, dtype=float)
    q_start = np.asarray(q0, dtype=float)
    n = len(q_start)
    if qd.shape != (n,) or a.shape != (n,) or np.any(a <= 0.0):
        raise ModelError(f"stop test: expected {n} joint speeds and {n} decelerations > 0")
    joints, acts, site = _names(m, prefix, n)
    qadr = m.jnt_qposadr[joints]
    d = mujoco.MjData(m)
    d.qpos[qadr] = q_start
    d.ctrl[acts] = q_start
    mujoco.mj_forward(m, d)
    dt = m.opt.timestep
    ramp = float(np.max(np.abs(qd) / a))
    if ramp <= 0.0:
        raise ModelError("stop test: expected a non-zero joint speed")
    t_trigger = ramp + CRUISE_S
    t_end = t_trigger + MAX_STOP_S
    vel6 = np.zeros(6)
    setpoint = q_start.copy()
    pos_prev = d.site_xpos[site].copy()
    speed_at_trigger: float | None = None
    q_trigger = q_start.copy()
    path = 0.0
    last_moving = None  # time of the last step with the TCP above the standstill speed
    t = 0.0
    while t < t_end:
        # setpoint speed: trapezoid up, cruise, synchronous ramp down at the trigger
        if t < ramp:
            scale = t / ramp
        elif t < t_trigger:
            scale = 1.0
        else:
            scale = max(0.0, 1.0 - (t - t_trigger) / ramp)
        setpoint = setpoint + qd * scale * dt
        d.ctrl[acts] = setpoint
        mujoco.mj_step(m, d)
        t += dt
        if d.ncon:
            c = d.contact[0]
            raise ModelError(
                f"stop test touched {m.geom(c.geom1).name!r} with {m.geom(c.geom2).name!r} at "
                f"t = {t:.3f} s: choose another q0 or a lower speed"
            )
        mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_SITE, site, vel6, 0)
        speed = float(np.linalg.norm(vel6[3:]))
        pos = d.site_xpos[site].copy()
        if t >= t_trigger:
            if speed_at_trigger is None:
                speed_at_trigger = speed
                q_trigger = d.qpos[qadr].copy()
            path += float(np.linalg.norm(pos - pos_prev))
            if speed >= standstill_mps:
                last_moving = t
            elif last_moving is not None and t - last_moving >= HOLD_S:
                break
        pos_prev = pos
    else:
        raise ModelError(f"stop test: the TCP did not stand still within {MAX_STOP_S} s")
    stop_time = (last_moving if last_moving is not None else t_trigger) - t_trigger
    return StoppingMeasurement(
        stopping_time_s=stop_time,
        stopping_distance_m=path,
        tcp_speed_at_trigger_mps=speed_at_trigger or 0.0,
        setpoint_ramp_s=ramp,
        joint_speed=tuple(float(v) for v in qd),
        joint_decel=tuple(float(v) for v in a),
        q_trigger=tuple(float(v) for v in q_trigger),
        q_stop=tuple(float(v) for v in d.qpos[qadr]),
    )


def measure_arm6_axis(
    axis: int,
    speed_fraction: float = 1.0,
    decel_fraction: float = 1.0,
    braking_time_s: float | None = None,
) -> StoppingMeasurement:
    """ISO 10218-1 Annex B style test of one axis of arm6 (0-based) at a fraction of its vmax.

    The stop decelerates at `decel_fraction` of amax (dh.toml), or, when `braking_time_s` is
    given, ramps the speed down linearly in that time, as the robot controller's path-rate ramp
    does (controllers/robot.py: 1 / override_ramp_per_s from full rate).
    """
    from cell.kinematics.arm6 import load_arm6

    spec = load_arm6()
    qd = np.zeros(6)
    qd[axis] = speed_fraction * spec.vmax[axis]
    decel = decel_fraction * np.asarray(spec.amax, dtype=float)
    if braking_time_s is not None:
        if braking_time_s <= 0.0:
            raise ModelError(f"stop test: braking_time_s = {braking_time_s}: expected > 0 s")
        decel[axis] = abs(qd[axis]) / braking_time_s
    ramp = abs(qd[axis]) / decel[axis]
    sweep = abs(qd[axis]) * (ramp + CRUISE_S)  # ramp up, cruise, ramp down
    lo, hi = spec.qlim[axis]
    if sweep > (1.0 - 2.0 * AXIS_MARGIN) * (hi - lo):
        raise ModelError(f"stop test of axis {axis + 1}: the test sweeps {sweep:.2f} rad, more "
                         f"than its range {hi - lo:.2f} rad; lower speed_fraction")
    q0 = np.array(ARM6_TEST_POSE)
    margin = AXIS_MARGIN * (hi - lo)
    q0[axis] = lo + margin if qd[axis] >= 0.0 else hi - margin
    return measure_stopping(qd, decel, q0)


def arm6_worst_stop(
    speed_fraction: float = 1.0, decel_fraction: float = 1.0, braking_time_s: float | None = None
) -> StoppingMeasurement:
    """The longest of the main-axis (J1-J3) stop tests: the robot part of ISO 13855's T."""
    tests = [measure_arm6_axis(axis, speed_fraction, decel_fraction, braking_time_s)
             for axis in range(3)]
    return max(tests, key=lambda r: r.stopping_time_s)


def curtain_stopping_time(
    measurement: StoppingMeasurement, sensor_response_s: float, controller_response_s: float
) -> StoppingTime:
    """ISO 13855 T from a measured stop plus the curtain's and the controller's response times."""
    return StoppingTime(measurement.stopping_time_s, sensor_response_s, controller_response_s)

