"""Physics to signals to the safety controller: an operator walks through the light curtain and
onto the floor mat in MuJoCo; the controller's state follows the sensed beams and force."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from cell.devices.floor_mat import FloorMatGeometry, add_floor_mat, mat_pressed
from cell.devices.light_curtain import LightCurtainGeometry, add_light_curtain, curtain_clear
from cell.devices.operator import SERVO_ACTUATORS, OperatorPath
from cell.paths import MODELS_DIR
from cell.signals import SignalImage
from controllers.safety import NORMAL, PROTECTIVE, REDUCED, SafetyController

MODELS = MODELS_DIR
SCAN_S = 0.01
CURTAIN = LightCurtainGeometry(width_m=1.0, height_m=1.5, resolution_mm=30.0)
CURTAIN_X = -1.0  # the curtain's plane
MAT = FloorMatGeometry()
MAT_X = 0.6  # mat centre; it spans x = 0.0 .. 1.2


def _run(path: OperatorPath, reset_at: float, t_end: float) -> list[tuple[float, bool, bool, str]]:
    spec = mujoco.MjSpec.from_file(str(MODELS / "operator" / "scene.xml"))
    add_light_curtain(spec, "lc1/", CURTAIN, pos=(CURTAIN_X, -0.5, 0.0))
    add_floor_mat(spec, "mat1/", MAT, pos=(MAT_X, 0.0, 0.0))
    m = spec.compile()
    d = mujoco.MjData(m)
    start = path.position(0.0)
    d.qpos[[m.joint("x").qposadr[0], m.joint("y").qposadr[0]]] = start
    adr = [m.sensor(f"lc1/beam{k}").adr[0] for k in range(CURTAIN.n_beams)]
    mat_adr = m.sensor("mat1/mat").adr[0]
    act = [m.actuator(n).id for n in SERVO_ACTUATORS]
    img = SignalImage()
    safety = SafetyController()
    safety.declare(img)
    steps = round(SCAN_S / m.opt.timestep)
    log = []
    for t in np.arange(0.0, t_end, SCAN_S):
        t = float(t)
        d.ctrl[act] = path.servo_targets(t)
        mujoco.mj_step(m, d, nstep=steps)
        beams = d.sensordata[adr]
        img.set_time(t)
        img["safety.curtain_clear"] = curtain_clear(beams, CURTAIN.width_m)
        img["safety.mat_pressed"] = mat_pressed(float(d.sensordata[mat_adr]))
        img["safety.reset"] = reset_at <= t < reset_at + 0.1
        safety.scan(t, img)
        log.append((t, bool(img["safety.curtain_clear"]), bool(img["safety.mat_pressed"]),
                    safety.state))
    return log


def test_intrusion_through_the_curtain_stops_until_reset_after_leaving() -> None:
    # from outside (x = -2.5) through the curtain onto the mat, stay 2 s, back out
    path = OperatorPath([(-2.5, 0.0, 0.3), (MAT_X, 0.0, 2.0), (-2.5, 0.0, 0.0)])
    reset_at = path.end_s + 1.0
    log = _run(path, reset_at, reset_at + 0.5)
    broken = [t for t, clear, _, _ in log if not clear]
    first_break = broken[0]
    assert all(s == NORMAL for t, _, _, s in log if t < first_break)
    assert all(s == PROTECTIVE for t, _, _, s in log if first_break <= t < reset_at)
    assert any(pressed for _, _, pressed, _ in log)  # the mat saw the operator's weight
    # crossing in and out: two separate intervals of broken beams, each about the body depth
    gaps = np.diff(broken)
    assert int(np.sum(gaps > 2 * SCAN_S)) == 1
    assert log[-1][1:] == (True, False, NORMAL)
    # the curtain was first broken when the body's front (toes, 0.17 m ahead) reached its plane
    x_front = path.position(first_break)[0] + 0.17
    assert x_front == pytest.approx(CURTAIN_X, abs=0.05)


def test_mat_alone_gives_reduced_speed_and_ends_without_reset() -> None:
    # from the far side (x = 3) onto the mat and back, never near the curtain
    path = OperatorPath([(3.0, 0.0, 0.3), (MAT_X, 0.0, 2.0), (3.0, 0.0, 0.0)])
    log = _run(path, reset_at=1e9, t_end=path.end_s + 0.5)
    assert all(clear for _, clear, _, _ in log)
    on_mat = [(pressed, s) for _, _, pressed, s in log]
    assert any(p for p, _ in on_mat)
    assert all(s == REDUCED for p, s in on_mat if p)
    assert all(s == NORMAL for p, s in on_mat if not p)
