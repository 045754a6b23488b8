"""arm6 in MuJoCo (models/arm6/scene.xml) tracks the motion types: the position servos follow a
joint-interpolated move, and during straight-line moves the `tcp` site of the simulation (MjData
site_xpos, not the setpoint) stays within 1 mm of the line; under reduced speed the simulated
TCP stays below 250 mm/s."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from cell.kinematics import arm6_robot
from cell.kinematics.arm6 import load_arm6
from cell.paths import MODELS_DIR
from cell.signals import SignalImage
from cell.trajectory import joint_move
from controllers.robot import REDUCED_SPEED_MPS, RobotController
from controllers.robot_jobs import Job, Move

SCENE = MODELS_DIR / "arm6" / "scene.xml"
ARM = load_arm6()
ROBOT = arm6_robot()
SERVO_DT = 0.004      # 250 Hz path-update rate
SCAN_EVERY = 3        # PLC scan every 12 ms
LINE_TOL_M = 1e-3     # issue 2: the TCP within 1 mm of the line
Q_A = np.array([0.2, 0.3, 0.4, 0.1, 0.8, -0.3])


@pytest.fixture(scope="module")
def model() -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_path(str(SCENE))


def _sim(model: mujoco.MjModel) -> tuple[mujoco.MjData, int, int]:
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    mujoco.mj_forward(model, data)
    n_sub = int(round(SERVO_DT / model.opt.timestep))
    assert n_sub * model.opt.timestep == pytest.approx(SERVO_DT)
    return data, model.site("tcp").id, n_sub


def _off_line(points: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    d = (b - a) / np.linalg.norm(b - a)
    rel = points - a
    return np.linalg.norm(rel - np.outer(rel @ d, d), axis=1)


def test_servos_track_a_joint_interpolated_move(model: mujoco.MjModel) -> None:
    data, tcp, n_sub = _sim(model)
    q0 = data.qpos[:6].copy()
    q1 = np.array([-0.6, 0.5, 0.2, 0.8, 0.6, 1.0])
    tr = joint_move(q0, q1, ARM.vmax, ARM.amax)
    t, q_ref, _, _ = tr.sample(1.0 / SERVO_DT)
    settle = int(0.3 / SERVO_DT)
    q_meas = np.empty((t.shape[0] + settle, 6))
    for k in range(q_meas.shape[0]):
        data.ctrl[:6] = q_ref[min(k, t.shape[0] - 1)]
        mujoco.mj_step(model, data, nstep=n_sub)
        q_meas[k] = data.qpos[:6]
    # The servo lags its setpoint by about kv / kp = 14 ms on every axis (models/arm6/README.md):
    # compare with the setpoint delayed by that lag.
    lag = int(round(0.014 / SERVO_DT))
    ref_delayed = q_ref[np.clip(np.arange(t.shape[0]) - lag + 1, 0, t.shape[0] - 1)]
    assert np.max(np.abs(q_meas[: t.shape[0]] - ref_delayed)) < 0.03
    np.testing.assert_allclose(q_meas[-1], q1, atol=1e-3)
    np.testing.assert_allclose(data.site_xpos[tcp], ROBOT.fk(q1)[:3, 3], atol=1e-3)


def _run_job(model: mujoco.MjModel, points: dict[str, np.ndarray], job: Job, tcp_speed: float,
             reduced: bool = False, seconds: float = 8.0, stop: tuple[float, float] | None = None,
             ) -> tuple[RobotController, dict[int, np.ndarray], np.ndarray]:
    """Run the job through the RobotController; TCP site positions per move index, per servo tick.

    `stop` = (t_on, t_off) raises r1.stop over that interval.
    """
    data, tcp, n_sub = _sim(model)
    rc = RobotController("r1", ROBOT, ARM.vmax, ARM.amax, points, {job.name: job},
                         tcp_speed_mps=tcp_speed, tcp_accel_mps2=4.0)
    img = SignalImage()
    rc.declare(img)
    img["r1.job"] = job.name
    img["r1.start"] = True
    img["r1.reduced_speed"] = reduced
    per_move: dict[int, list[np.ndarray]] = {}
    ticks = []
    for k in range(int(seconds / SERVO_DT)):
        t = k * SERVO_DT
        if stop is not None:
            img["r1.stop"] = stop[0] <= t < stop[1]
        if k % SCAN_EVERY == 0:
            img.set_time(t)
            rc.scan(t, img)
            if img["r1.done"] or img["r1.fault"]:
                break
        data.ctrl[:6] = rc.servo(t, data.qpos[:6].copy())
        index = rc.move_index
        for _ in range(n_sub):
            mujoco.mj_step(model, data)
            per_move.setdefault(index, []).append(data.site_xpos[tcp].copy())
        ticks.append(data.site_xpos[tcp].copy())
    assert img["r1.done"] and not img["r1.fault"], img["r1.fault_reason"]
    return rc, {i: np.array(p) for i, p in per_move.items()}, np.array(ticks)


@pytest.mark.parametrize("tcp_speed", [0.5, 1.0, 2.0])
def test_tcp_site_stays_within_1_mm_of_the_line(model: mujoco.MjModel, tcp_speed: float) -> None:
    a, b, c = _lines()
    home = np.array(model.key("home").qpos[:6])
    job = Job("lines", (Move("joint", "a"), Move("linear", "b"), Move("linear", "c"),
                        Move("joint", "home")))
    _, per_move, _ = _run_job(model, {"home": home, "a": a, "b": b, "c": c}, job, tcp_speed)
    # Move 2 (index 1) runs a -> b, move 3 b -> c, each measured until the next move starts.
    assert np.max(_off_line(per_move[1], a[:3, 3], b[:3, 3])) < LINE_TOL_M
    assert np.max(_off_line(per_move[2], b[:3, 3], c[:3, 3])) < LINE_TOL_M
    # And the TCP really travelled the whole line.
    assert np.linalg.norm(per_move[1][-1] - b[:3, 3]) < LINE_TOL_M
    assert np.linalg.norm(per_move[2][-1] - c[:3, 3]) < LINE_TOL_M


def _lines() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    a = ROBOT.fk(Q_A)
    b = a.copy()
    b[:3, 3] += [0.0, 0.3, -0.2]
    c = b.copy()
    c[:3, 3] += [-0.2, -0.1, 0.25]
    return a, b, c


def test_stop_on_a_line_brakes_along_it_holds_and_resumes(model: mujoco.MjModel) -> None:
    a, b, c = _lines()
    home = np.array(model.key("home").qpos[:6])
    job = Job("lines", (Move("joint", "a"), Move("linear", "b"), Move("linear", "c")))
    t_stop, t_release = 0.5, 1.5  # the first line runs from about 0.24 s to 0.85 s
    rc, per_move, ticks = _run_job(model, {"home": home, "a": a, "b": b, "c": c}, job, 1.0,
                                   stop=(t_stop, t_release))
    assert np.max(_off_line(per_move[1], a[:3, 3], b[:3, 3])) < LINE_TOL_M
    assert np.linalg.norm(per_move[2][-1] - c[:3, 3]) < LINE_TOL_M
    t = (np.arange(ticks.shape[0]) + 1) * SERVO_DT
    speed = np.r_[0.0, np.linalg.norm(np.diff(ticks, axis=0), axis=1) / SERVO_DT]
    assert np.max(speed[t < t_stop]) > 0.5
    # Standstill (below 1 mm/s) after one scan, the braking ramp and 0.1 s of servo settling.
    still = t_stop + SCAN_EVERY * SERVO_DT + rc.braking_time_s + 0.1
    assert np.max(speed[(t > still) & (t < t_release)]) < 1e-3
    assert np.max(speed[t > t_release]) > 0.5  # it resumed


def test_reduced_speed_measured_at_the_tcp_site(model: mujoco.MjModel) -> None:
    home = np.array(model.key("home").qpos[:6])
    a = ROBOT.fk(Q_A)
    b = a.copy()
    b[:3, 3] += [0.0, 0.3, -0.2]
    job = Job("reduced", (Move("slew", "side"), Move("joint", "a"), Move("linear", "b"),
                          Move("joint", "home")))
    points = {"home": home, "a": a, "b": b, "side": np.array([-0.8, 0.2, 0.5, 0.3, 0.7, -0.4])}
    _, _, ticks = _run_job(model, points, job, 1.0, reduced=True, seconds=25.0)
    speed = np.linalg.norm(np.diff(ticks, axis=0), axis=1) / SERVO_DT
    assert np.max(speed) <= REDUCED_SPEED_MPS
    assert np.max(speed) > 0.6 * REDUCED_SPEED_MPS
