"""The robot job executor against a fake plant (measured joints = setpoint, or frozen): jobs run
to done, at-home, reduced speed measured from forward kinematics, category 2 stop and resume,
faults on IK failure, singularity and timeout, and the cell's job handshake."""

from __future__ import annotations

import re
from collections.abc import Callable

import numpy as np
import pytest

from cell.errors import ScenarioError
from cell.kinematics import arm6_robot
from cell.kinematics.arm6 import load_arm6
from cell.signals import SignalImage
from cell.trajectory import joint_move_duration, slew
from controllers.job_handshake import JobHandshake
from controllers.robot import REDUCED_SPEED_MPS, RobotController
from controllers.robot_jobs import Job, Move

ARM = load_arm6()
ROBOT = arm6_robot()
SERVO_DT = 0.004   # 250 Hz path-update rate
SCAN_EVERY = 3     # PLC scan every 12 ms
HOME = np.array([0.0, 0.1, 0.4, 0.0, 1.0707963267948966, 0.0])
Q_ABOVE = np.array([0.5, 0.4, 0.3, 0.0, 0.9, 0.2])
GRIPPER = np.eye(4)
GRIPPER[2, 3] = 0.15  # a 150 mm gripper on the flange


def _points() -> dict[str, np.ndarray]:
    robot = ROBOT.with_tool(GRIPPER)
    above = robot.fk(Q_ABOVE)
    pick = above.copy()
    pick[2, 3] -= 0.20
    far = above.copy()
    far[:3, 3] = [2.5, 0.0, 0.5]
    wrist_a = np.array([0.0, 0.3, 0.3, 0.0, 0.4, 0.0])
    wrist_b = wrist_a * np.array([1, 1, 1, 1, -1, 1])
    return {"home": HOME, "above": above, "pick": pick, "far": far, "wrist_a": wrist_a,
            "wrist_b": robot.fk(wrist_b), "side": np.array([-0.8, 0.2, 0.5, 0.3, 0.7, -0.4])}


JOBS = {
    "pick": Job("pick", (Move("joint", "above"), Move("linear", "pick", 0.5), Move("linear", "above"))),
    "home": Job("home", (Move("joint", "home"),)),
    "tour": Job("tour", (Move("slew", "side"), Move("joint", "above"), Move("linear", "pick"),
                         Move("joint", "home"))),
    "unreachable": Job("unreachable", (Move("joint", "above"), Move("linear", "far"))),
    "through_wrist": Job("through_wrist", (Move("joint", "wrist_a"), Move("linear", "wrist_b"))),
    "nothing": Job("nothing", ()),
}


def _controller(**kwargs: object) -> RobotController:
    args = dict(name="r1", robot=ROBOT, vmax=ARM.vmax, amax=ARM.amax, points=_points(), jobs=JOBS,
                tools={"gA": GRIPPER}, zones={"pick": ((0.3, 0.0, 0.0), (0.8, 0.6, 0.30))})
    args.update(kwargs)
    return RobotController(**args)  # type: ignore[arg-type]


Plant = Callable[[np.ndarray, np.ndarray], np.ndarray]


def _follow(q_set: np.ndarray, q_meas: np.ndarray) -> np.ndarray:
    return q_set


def _run(rc: RobotController, img: SignalImage, t0: float, duration: float,
         plant: Plant = _follow, events: dict[float, dict[str, object]] | None = None,
         ) -> tuple[np.ndarray, np.ndarray]:
    """Run servo at 250 Hz and scan every 3rd tick; `events` writes signals at given times."""
    pending = sorted((events or {}).items())
    steps = int(round(duration / SERVO_DT))
    times, qs = np.empty(steps), np.empty((steps, ROBOT.n))
    q_meas = rc.q_measured.copy()
    for k in range(steps):
        t = t0 + k * SERVO_DT
        while pending and pending[0][0] <= t + 1e-12:
            for name, value in pending.pop(0)[1].items():
                img[name] = value
        if k % SCAN_EVERY == 0:
            img.set_time(t)
            rc.scan(t, img)
        q_meas = plant(rc.servo(t, q_meas), q_meas)
        times[k], qs[k] = t, q_meas
    return times, qs


def _image(rc: RobotController) -> SignalImage:
    img = SignalImage()
    rc.declare(img)
    return img


def _start(img: SignalImage, job: str) -> None:
    img["r1.job"] = job
    img["r1.start"] = True


def _tcp_speeds(qs: np.ndarray, times: np.ndarray, tool: np.ndarray = GRIPPER) -> np.ndarray:
    robot = ROBOT.with_tool(tool)
    p = np.array([robot.fk(q)[:3, 3] for q in qs])
    return np.linalg.norm(np.diff(p, axis=0), axis=1) / np.diff(times)


def test_job_runs_to_done_and_home_reports_at_home() -> None:
    rc = _controller()
    img = _image(rc)
    assert rc.at_home()
    _start(img, "pick")
    times, qs = _run(rc, img, 0.0, 3.0, events={0.05: {"r1.start": False}})
    assert img["r1.done"] and not img["r1.busy"] and not img["r1.fault"]
    assert not img["r1.at_home"]
    robot = ROBOT.with_tool(GRIPPER)
    np.testing.assert_allclose(robot.fk(qs[-1]), _points()["above"], atol=1e-9)
    busy_times = [t for t, name, v in img.changes if name == "r1.busy"]
    assert busy_times[1] - busy_times[0] == pytest.approx(rc.plan_job_duration("pick"), abs=0.03)
    # The pick pose is inside the zone: in_zone rose and fell with the measured FK.
    zone = [v for _, name, v in img.changes if name == "r1.in_zone.pick"]
    assert zone == [True, False]
    _start(img, "home")
    _run(rc, img, 3.0, 2.0, events={3.05: {"r1.start": False}})
    assert img["r1.at_home"] and img["r1.done"]
    np.testing.assert_allclose(rc.q_measured, HOME, atol=1e-12)


def test_plan_job_duration_is_the_sum_of_closed_form_moves() -> None:
    rc = _controller()
    side = _points()["side"]
    q_above = rc.planner.joint_target("above", "gA", side)
    t_lin = rc.planner.plan_move(Move("linear", "pick"), "gA", q_above).trajectory.duration
    q_pick = rc.planner.plan_move(Move("linear", "pick"), "gA", q_above).trajectory.q_end
    expected = (slew(HOME, side, ARM.vmax, ARM.amax).duration
                + joint_move_duration(side, q_above, ARM.vmax, ARM.amax)
                + t_lin + joint_move_duration(q_pick, HOME, ARM.vmax, ARM.amax))
    assert rc.plan_job_duration("tour") == pytest.approx(expected, rel=1e-12)
    assert "job tour" in rc.describe() and "linear pick" in rc.describe()


@pytest.mark.parametrize("job", ["pick", "tour"])
def test_reduced_speed_keeps_every_tcp_below_250_mm_s(job: str) -> None:
    rc = _controller()
    img = _image(rc)
    img["r1.reduced_speed"] = True
    _start(img, job)
    times, qs = _run(rc, img, 0.0, 18.0, events={0.05: {"r1.start": False}})
    assert img["r1.done"]
    # Measured from forward kinematics of the joints, at the gripper TCP and at the flange.
    assert np.max(_tcp_speeds(qs, times)) <= REDUCED_SPEED_MPS
    assert np.max(_tcp_speeds(qs, times, np.eye(4))) <= REDUCED_SPEED_MPS
    assert np.max(_tcp_speeds(qs, times)) > 0.5 * REDUCED_SPEED_MPS  # not needlessly slow


def test_reduced_speed_is_reached_within_the_reaction_and_braking_time() -> None:
    rc = _controller()
    img = _image(rc)
    _start(img, "tour")
    t_on = 0.3
    times, qs = _run(rc, img, 0.0, 16.0, events={0.05: {"r1.start": False},
                                                 t_on: {"r1.reduced_speed": True}})
    v = _tcp_speeds(qs, times)
    assert np.max(v[times[1:] < t_on]) > 2 * REDUCED_SPEED_MPS  # it was fast before
    reach = t_on + SCAN_EVERY * SERVO_DT + rc.braking_time_s + SERVO_DT
    assert np.max(v[times[1:] > reach]) <= REDUCED_SPEED_MPS
    assert img["r1.done"]


def test_stop_decelerates_holds_and_resumes_on_release() -> None:
    rc = _controller()
    img = _image(rc)
    _start(img, "tour")
    t_stop, t_release = 0.25, 1.5
    times, qs = _run(rc, img, 0.0, 8.0, events={0.05: {"r1.start": False},
                                                t_stop: {"r1.stop": True},
                                                t_release: {"r1.stop": False}})
    qd = np.abs(np.diff(qs, axis=0)) / SERVO_DT
    tm = times[1:]
    stopped_by = t_stop + SCAN_EVERY * SERVO_DT + rc.braking_time_s + SERVO_DT
    assert np.max(qd[tm < t_stop]) > 1.0  # moving fast when the stop came
    held = (tm > stopped_by) & (tm < t_release)
    assert np.all(qd[held] == 0.0)
    # Controlled deceleration, not a jump: the speed falls monotonically within the ramp.
    braking = (tm >= t_stop) & (tm <= stopped_by)
    speed = np.max(qd[braking], axis=1)
    assert np.all(np.diff(speed) <= 1e-6 * np.max(speed) + 1e-9)
    assert img["r1.done"] and not img["r1.fault"]
    np.testing.assert_allclose(qs[-1], HOME, atol=1e-12)
    # The move stayed on its planned path: the stop only delayed it.
    plain = _controller()
    img2 = _image(plain)
    _start(img2, "tour")
    _, qs_plain = _run(plain, img2, 0.0, 8.0, events={0.05: {"r1.start": False}})
    path = np.unique(np.round(qs_plain, 6), axis=0)
    nearest = np.min(np.max(np.abs(qs[:, None, :] - path[None, ::1, :]), axis=2), axis=1)
    assert np.max(nearest) < 0.05


def test_stop_while_idle_holds_the_start_of_the_next_job() -> None:
    rc = _controller()
    img = _image(rc)
    img["r1.stop"] = True
    _start(img, "pick")
    times, qs = _run(rc, img, 0.0, 1.0)
    assert img["r1.busy"] and np.all(qs == HOME)
    _run(rc, img, 1.0, 3.0, events={1.0: {"r1.stop": False}})
    assert img["r1.done"]


@pytest.mark.parametrize("override", [0.5, 0.25])
def test_speed_override_scales_the_job_time(override: float) -> None:
    rc = _controller()
    img = _image(rc)
    img["r1.speed_override"] = override
    _start(img, "tour")
    _run(rc, img, 0.0, 12.0)
    busy = [t for t, name, v in img.changes if name == "r1.busy"]
    planned = rc.plan_job_duration("tour")
    assert busy[1] - busy[0] == pytest.approx(planned / override, abs=0.05)


@pytest.mark.parametrize("job, reason", [
    ("unreachable", "move 2 .*linear far.*UnreachableError.*out of reach"),
    ("through_wrist", "move 2 .*linear wrist_b.*SingularityError.*singularity"),
    ("no_such_job", "unknown job 'no_such_job'; jobs: .*home.*pick"),
])
def test_job_that_cannot_be_planned_faults_before_moving(job: str, reason: str) -> None:
    rc = _controller()
    img = _image(rc)
    _start(img, job)
    _, qs = _run(rc, img, 0.0, 0.5)
    assert img["r1.fault"] and not img["r1.busy"] and not img["r1.done"]
    assert pytest.approx(qs) == np.broadcast_to(HOME, qs.shape)
    assert re.search(reason, img["r1.fault_reason"]), img["r1.fault_reason"]
    # A new start clears the fault and runs the job.
    img["r1.start"] = False
    _run(rc, img, 0.5, 0.1)
    _start(img, "pick")
    _run(rc, img, 0.6, 3.0)
    assert img["r1.done"] and not img["r1.fault"] and img["r1.fault_reason"] == ""


def test_move_not_in_position_times_out() -> None:
    rc = _controller(timeout_s=2.0)
    img = _image(rc)
    _start(img, "pick")
    frozen = HOME.copy()
    _, qs = _run(rc, img, 0.0, 3.0, plant=lambda q_set, q_meas: frozen)
    assert img["r1.fault"] and not img["r1.busy"]
    assert img["r1.fault_reason"].startswith("timeout: job 'pick' move 1 (joint above)")
    t_fault = [t for t, name, v in img.changes if name == "r1.fault" and v][0]
    assert t_fault == pytest.approx(2.0, abs=(SCAN_EVERY + 1) * SERVO_DT + 1e-9)


def test_job_handshake_of_the_cell_sees_every_job_end() -> None:
    rc = _controller()
    img = _image(rc)
    hs = JobHandshake("r1")
    ends = []
    for job in ("nothing", "pick", "home", "nothing"):
        hs.start(img, job)
        t0 = img.t
        times = t0 + np.arange(1, 2000) * SERVO_DT
        for k, t in enumerate(times):
            if k % SCAN_EVERY == 0:
                img.set_time(t)
                rc.scan(t, img)
                hs.update(img)
                if hs.done(img):
                    ends.append(job)
                    break
            rc.servo(t, rc.q_setpoint)
    assert ends == ["nothing", "pick", "home", "nothing"]
    assert rc.jobs_completed == 4


@pytest.mark.parametrize("kwargs, match", [
    (dict(home="nowhere"), "home point 'nowhere'"),
    (dict(jobs={"x": Job("x", (Move("joint", "nowhere"),))}), "unknown point 'nowhere'"),
    (dict(jobs={"x": Job("x", (Move("joint", "home"),), tool="gB")}), "tool 'gB'"),
    (dict(points={"home": np.zeros(5)}), "joint vector of 6 values"),
])
def test_bad_program_is_refused(kwargs: dict, match: str) -> None:
    with pytest.raises(ScenarioError, match=match):
        _controller(**kwargs)


def test_move_kind_and_speed_are_checked() -> None:
    with pytest.raises(ScenarioError, match="slew, joint, linear"):
        Move("circular", "home")
    with pytest.raises(ScenarioError, match=r"\(0, 1\]"):
        Move("joint", "home", 1.5)


def test_plan_sequence_chains_the_jobs() -> None:
    rc = _controller()
    times = rc.plan_sequence(["pick", "home", "pick"])
    assert times[0] == pytest.approx(rc.plan_job_duration("pick"))
    assert times[2] == pytest.approx(times[0])  # home returns to the same start
    q_after_pick = rc.planner.plan_job(JOBS["pick"], HOME)[-1].trajectory.q_end
    assert times[1] == pytest.approx(joint_move_duration(q_after_pick, HOME, ARM.vmax, ARM.amax))


@pytest.mark.parametrize("job", ["pick", "home"])
def test_peak_tcp_speed_is_the_highest_of_tcp_speeds_at_the_samples(job: str) -> None:
    """The planner's peak (all samples at once) is max over the samples of `tcp_speeds` (one
    Jacobian per sample, v + w x r for the flange and every TCP)."""
    rc = _controller()
    start = HOME if job == "pick" else rc.planner.plan_job(JOBS["pick"], HOME)[-1].trajectory.q_end
    for planned in rc.planner.plan_job(JOBS[job], start):
        _, q, qd, _ = planned.trajectory.sample(rc.planner.path_rate_hz)
        each = max(float(np.max(rc.planner.tcp_speeds(qk, qdk))) for qk, qdk in zip(q, qd))
        assert planned.peak_tcp_speed_mps == pytest.approx(each, rel=1e-12, abs=1e-15)
        assert planned.peak_tcp_speed_mps > 0.0
