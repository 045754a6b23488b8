"""Operator: the path follower hits its waypoints and dwell times; the model tracks it."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from cell.devices.operator import SERVO_ACTUATORS, WALKING_SPEED_MPS, OperatorPath
from cell.errors import ScenarioError
from cell.paths import MODELS_DIR

MODELS = MODELS_DIR
# walk 3 m east, stay 4 s at the station, 4 m north, stay 2 s, leave 5 m west
DWELL = [(0.0, 0.0, 1.0), (3.0, 0.0, 4.0), (3.0, 4.0, 2.0), (-2.0, 4.0, 0.0)]
# arrival times by hand at 1.6 m/s: 1 + 3/1.6; + 4 + 4/1.6; + 2 + 5/1.6
ARRIVE = [0.0, 1.0 + 1.875, 6.875 + 2.5, 11.375 + 3.125]
LEAVE = [1.0, 6.875, 11.375, 14.5]


@pytest.mark.parametrize("k", range(len(DWELL)))
def test_dwell_path_hits_each_waypoint_and_stays(k: int) -> None:
    p = OperatorPath(DWELL)
    v = p.visits[k]
    assert (v.arrive_s, v.leave_s) == pytest.approx((ARRIVE[k], LEAVE[k]))
    for t in np.linspace(ARRIVE[k], LEAVE[k], 5):
        np.testing.assert_allclose(p.position(t), DWELL[k][:2], atol=1e-12)
        if t < LEAVE[k]:
            np.testing.assert_allclose(p.velocity(t), 0.0, atol=1e-12)


@pytest.mark.parametrize("t", [1.5, 2.5, 8.0, 12.0, 14.0])
def test_walks_at_the_iso_13855_speed_between_waypoints(t: float) -> None:
    p = OperatorPath(DWELL)
    assert np.linalg.norm(p.velocity(t)) == pytest.approx(WALKING_SPEED_MPS)
    # velocity is the derivative of the position (central difference)
    h = 1e-4
    np.testing.assert_allclose((p.position(t + h) - p.position(t - h)) / (2 * h), p.velocity(t),
                               atol=1e-9)


def test_heading_faces_the_walk_and_is_kept_while_standing() -> None:
    p = OperatorPath(DWELL)
    assert p.yaw(0.5) == pytest.approx(0.0)
    assert p.yaw(5.0) == pytest.approx(0.0)
    assert p.yaw(8.0) == pytest.approx(math.pi / 2)
    assert p.yaw(12.0) == pytest.approx(math.pi)
    assert p.yaw(100.0) == pytest.approx(math.pi)


def test_before_and_after_the_path_the_operator_stands_at_its_ends() -> None:
    p = OperatorPath(DWELL, start_s=10.0)
    np.testing.assert_allclose(p.position(0.0), [0.0, 0.0])
    assert p.visits[1].arrive_s == pytest.approx(10.0 + ARRIVE[1])
    np.testing.assert_allclose(p.position(1e3), [-2.0, 4.0])
    np.testing.assert_allclose(p.velocity(1e3), 0.0)


def test_timed_waypoints_interpolate_linearly() -> None:
    p = OperatorPath([(2.0, 0.0, 0.0), (4.0, 2.0, 0.0), (9.0, 2.0, 0.0), (10.0, 2.0, 1.0)],
                     mode="timed")
    np.testing.assert_allclose(p.position(3.0), [1.0, 0.0])
    np.testing.assert_allclose(p.position(6.0), [2.0, 0.0])
    np.testing.assert_allclose(p.velocity(3.0), [1.0, 0.0])
    np.testing.assert_allclose(p.position(9.5), [2.0, 0.5])


@pytest.mark.parametrize(
    ("waypoints", "mode", "match"),
    [
        ([(0.0, 0.0, 0.0), (1.0, 5.0, 0.0)], "timed", "5.00 m/s"),
        ([(1.0, 0.0, 0.0), (0.5, 0.0, 0.0)], "timed", "before the previous"),
        ([(0.0, 0.0, -1.0)], "dwell", "dwell_s"),
        ([], "dwell", "at least one"),
        ([(0.0, 0.0)], "dwell", r"\(x, y, dwell_s\)"),
    ],
)
def test_bad_waypoints_are_scenario_errors(waypoints: list, mode: str, match: str) -> None:
    with pytest.raises(ScenarioError, match=match):
        OperatorPath(waypoints, mode=mode)  # type: ignore[arg-type]


def test_operator_model_tracks_the_path_in_mujoco() -> None:
    m = mujoco.MjModel.from_xml_path(str(MODELS / "operator" / "scene.xml"))
    d = mujoco.MjData(m)
    p = OperatorPath([(0.0, 0.0, 0.5), (2.0, 1.0, 1.0), (0.0, 2.0, 0.0)])
    act = [m.actuator(n).id for n in SERVO_ACTUATORS]
    qx, qy, qyaw = (m.joint(n).qposadr[0] for n in ("x", "y", "yaw"))
    errors = []
    scan = 0.01  # the plant sets the targets every PLC scan
    steps = round(scan / m.opt.timestep)
    for t in np.arange(0.0, p.end_s + 1.0, scan):
        d.ctrl[act] = p.servo_targets(float(t))
        mujoco.mj_step(m, d, nstep=steps)
        errors.append(np.linalg.norm(d.qpos[[qx, qy]] - p.position(float(t) + scan)))
    assert max(errors) < 0.03  # 3 cm while walking at 1.6 m/s, corners included
    np.testing.assert_allclose(d.qpos[[qx, qy]], [0.0, 2.0], atol=1e-3)
    assert d.qpos[qyaw] == pytest.approx(p.yaw(p.end_s), abs=0.01)
