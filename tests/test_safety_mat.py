"""Floor mat: the touch sensor reads the weight standing on it (MuJoCo contact forces)."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from cell.devices.floor_mat import MAT_PRESSED_N, FloorMatGeometry, add_floor_mat, mat_pressed
from cell.paths import MODELS_DIR

MODELS = MODELS_DIR
G = 9.81
OPERATOR_KG = 75.0
MAT_AT = (1.0, 0.0, 0.0)


def _operator_scene() -> tuple[mujoco.MjModel, mujoco.MjData]:
    spec = mujoco.MjSpec.from_file(str(MODELS / "operator" / "scene.xml"))
    spec.option.gravity = [0.0, 0.0, -G]
    add_floor_mat(spec, "mat1/", FloorMatGeometry(), pos=MAT_AT)
    m = spec.compile()
    return m, mujoco.MjData(m)


def _stand(m: mujoco.MjModel, d: mujoco.MjData, x: float, seconds: float) -> float:
    d.ctrl[m.actuator("x").id] = x
    mujoco.mj_step(m, d, nstep=round(seconds / m.opt.timestep))
    return float(d.sensor("mat1/mat").data[0])


def test_operator_weight_on_the_mat_and_none_off_it() -> None:
    m, d = _operator_scene()
    assert m.body("operator").mass[0] == pytest.approx(OPERATOR_KG)
    off = _stand(m, d, 0.0, 1.0)
    on = _stand(m, d, MAT_AT[0], 1.5)  # walks 1 m onto the mat and stands
    assert off == pytest.approx(0.0, abs=1e-9)
    assert on == pytest.approx(OPERATOR_KG * G, rel=0.01)
    assert mat_pressed(on) and not mat_pressed(off)
    left = _stand(m, d, MAT_AT[0] + 1.5, 1.5)  # beyond the mat (0.6 m half length)
    assert left == pytest.approx(0.0, abs=1e-9)


@pytest.mark.parametrize("mass_kg", [5.0, 15.0, 25.0, 40.0])
def test_a_free_load_reads_its_weight_and_the_threshold_sorts_it(mass_kg: float) -> None:
    spec = mujoco.MjSpec()
    spec.option.gravity = [0.0, 0.0, -G]
    spec.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_PLANE, size=[3.0, 3.0, 0.1])
    add_floor_mat(spec, "mat1/")
    box = spec.worldbody.add_body(name="load", pos=[0.1, -0.2, 0.1])
    box.add_freejoint()
    box.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.1, 0.1, 0.05], mass=mass_kg)
    m = spec.compile()
    d = mujoco.MjData(m)
    mujoco.mj_step(m, d, nstep=round(1.0 / m.opt.timestep))
    force = float(d.sensor("mat1/mat").data[0])
    assert force == pytest.approx(mass_kg * G, rel=0.01)
    # EN ISO 13856-1: persons over 20 kg (196 N) are detected; lighter loads are not
    assert mat_pressed(force) == (mass_kg * G > MAT_PRESSED_N)


def test_mat_plate_rests_on_the_floor() -> None:
    m, d = _operator_scene()
    mujoco.mj_step(m, d, nstep=100)
    plate = m.geom("mat1/plate").id
    bottom = d.geom_xpos[plate][2] - m.geom_size[plate][2]
    assert bottom == pytest.approx(0.0, abs=2e-4)
    np.testing.assert_allclose(d.qvel[m.joint("mat1/mat").dofadr[0]], 0.0, atol=1e-3)
