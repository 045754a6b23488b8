"""The safety devices' blocks (cell.sim.blocks) against MuJoCo's own state and hand-worked timings.

The gate's switch against the hinge joint's angle in MuJoCo as the gate swings open and shut;
the floor mat's release delay and the reset button's pulse, worked by hand on a 10 ms scan; the
drives' power cut against the compiled model's actuator gains and joint friction.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from cell.devices.floor_mat import MAT_PRESSED_N
from cell.kinematics.arm6 import load_arm6
from cell.runner import Cell, build_cell
from cell.scenario import load
from cell.sim.blocks.base import DeviceIO, SensorFrame
from cell.sim.blocks.buttons import EStopIO, ResetButtonIO
from cell.sim.blocks.drive_power import DrivePowerIO
from cell.sim.blocks.floor_mat import MAT_RELEASE_DELAY_S, FloorMatIO
from cell.sim.blocks.gate import GateIO

SCAN_S = 0.01
GATE_SWITCH_RAD = math.radians(2.0)   # cell/devices/fence.py: the switch opens past 2 degrees


@pytest.fixture()
def cell() -> Cell:
    return build_cell(load("safety_estop"))


def _block(cell: Cell, kind: type) -> DeviceIO:
    (block,) = [b for b in cell.safety.io.blocks if isinstance(b, kind)]
    return block


def test_the_gate_switch_follows_the_hinge_in_mujoco(cell: Cell) -> None:
    gate = _block(cell, GateIO)
    m, d, img = cell.plant.m, cell.plant.d, cell.image
    hinge = d.joint("fence1/gate")
    n_scan = round(SCAN_S / m.opt.timestep)
    seen = []
    for k in range(300):   # open for 1.5 s, then shut for 1.5 s
        t = k * SCAN_S
        gate.set_open(k < 150)
        gate.write(t, img, SCAN_S)
        mujoco.mj_step(m, d, nstep=n_scan)
        cell.plant.frame.values = d.sensordata.tolist()
        gate.read(t, img)
        angle = float(hinge.qpos[0])
        assert bool(img["safety.gate_closed"]) == (angle < GATE_SWITCH_RAD), (t, angle)
        seen.append(angle)
    assert max(seen) > math.radians(80.0) and seen[-1] < GATE_SWITCH_RAD


def test_the_mat_holds_its_output_for_the_release_delay(cell: Cell) -> None:
    """Force above the threshold on the scans at 0 .. 40 ms, none after: pressed from the first
    scan, and until 40 ms + 100 ms (the release delay), released after."""
    frame = SensorFrame()
    mat = FloorMatIO("mat1/", cell.plant.m, frame)
    img = cell.image
    out = {}
    for k in range(30):
        t = k * SCAN_S
        force = MAT_PRESSED_N + 1.0 if k <= 4 else 0.0
        frame.values = [0.0] * cell.plant.m.nsensordata
        frame.values[mat.adr] = force
        mat.read(t, img)
        out[k] = bool(img["safety.mat_pressed"])
    assert MAT_RELEASE_DELAY_S == pytest.approx(0.1)
    assert all(out[k] for k in range(0, 14)) and not any(out[k] for k in range(15, 30))


def test_the_buttons(cell: Cell) -> None:
    """The reset button held 0.2 s from a press at 1 s (scenarios/safety_estop.toml's pulse);
    the e-stop latched until released."""
    img = cell.image
    reset = _block(cell, ResetButtonIO)
    estop = _block(cell, EStopIO)
    assert reset.pulse_s == pytest.approx(0.2)
    held = {}
    for t in (0.99, 1.0, 1.19, 1.21):
        if t == 1.0:
            reset.press(t)
        reset.read(t, img)
        held[t] = bool(img["safety.reset"])
    assert held == {0.99: False, 1.0: True, 1.19: True, 1.21: False}
    estop.press()
    estop.read(2.0, img)
    pressed = bool(img["safety.estop_ok"])
    estop.read(3.0, img)   # a latching button: still pressed a second later
    still_pressed = bool(img["safety.estop_ok"])
    estop.release()
    estop.read(3.5, img)
    assert (pressed, still_pressed, bool(img["safety.estop_ok"])) == (False, False, True)


def test_the_drives_lose_torque_and_brake_then_get_their_gains_back(cell: Cell) -> None:
    drives = _block(cell, DrivePowerIO)
    m, c, img = cell.plant.m, cell.cmap, cell.image
    act, dof = np.asarray(c.robot_act), np.asarray(c.robot_dof)
    gain, friction = m.actuator_gainprm[act, 0].copy(), m.dof_frictionloss[dof].copy()
    assert np.all(gain > 0.0)
    img["safety.power_on"] = False
    drives.write(0.0, img, SCAN_S)
    assert np.all(m.actuator_gainprm[act, 0] == 0.0)
    assert m.dof_frictionloss[dof] == pytest.approx(np.asarray(load_arm6().torque, dtype=float))
    img["safety.power_on"] = True
    drives.write(SCAN_S, img, SCAN_S)
    assert np.array_equal(m.actuator_gainprm[act, 0], gain)
    assert np.array_equal(m.dof_frictionloss[dof], friction)
    assert drives.report(SCAN_S) == {"power_cuts": 1}
