"""The rail device (cell.devices.rail): travel as the joint's and the servo's range, the servo
settling at its command, the robot's mount at the carriage height, from MuJoCo's own state."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from cell.devices.rail import build_rail


@pytest.mark.parametrize("length_m, height_m", [(2.0, 0.45), (5.5, 0.8)])
def test_travel_range_servo_and_mount(length_m: float, height_m: float) -> None:
    model = build_rail(length_m, height_m).compile()
    data = mujoco.MjData(model)
    joint, act = model.joint("track"), model.actuator("track")
    np.testing.assert_allclose(model.jnt_range[joint.id], [0.0, length_m])
    np.testing.assert_allclose(model.actuator_ctrlrange[act.id], [0.0, length_m])
    target = 0.7 * length_m
    data.ctrl[act.id] = target
    mujoco.mj_step(model, data, nstep=int(1.0 / model.opt.timestep))
    assert data.qpos[joint.qposadr[0]] == pytest.approx(target, abs=1e-3)
    assert data.sensor("track_pos").data[0] == pytest.approx(data.qpos[joint.qposadr[0]])
    mujoco.mj_kinematics(model, data)
    mount = data.site("mount").xpos
    np.testing.assert_allclose(mount, [data.qpos[joint.qposadr[0]], 0.0, height_m], atol=1e-12)
