"""Safety device models: one source each (the fence, curtain and mat are built in code, the
operator is its XML file); the scene files written from the builders are current; every device
attaches with a prefix."""

from __future__ import annotations

from collections.abc import Callable

import mujoco
import numpy as np
import pytest

from cell.devices import attach_device
from cell.devices.fence import FenceGeometry
from cell.devices.floor_mat import FloorMatGeometry
from cell.devices.light_curtain import LightCurtainGeometry
from cell.devices.scenes import BUILT_IN_CODE, scene_path, scene_spec
from cell.errors import ScenarioError
from cell.paths import MODELS_DIR

MODELS = MODELS_DIR
DEVICES = ["light_curtain", "floor_mat", "fence", "operator"]


def _spec(device: str) -> mujoco.MjSpec:
    """The device's one source: its builder's default, or models/<device>/<device>.xml."""
    if device in BUILT_IN_CODE:
        return BUILT_IN_CODE[device]()
    return mujoco.MjSpec.from_file(str(MODELS / device / f"{device}.xml"))


def _load(device: str) -> mujoco.MjModel:
    return _spec(device).compile()


def _signature(m: mujoco.MjModel) -> dict[str, np.ndarray]:
    """Everything that defines the device: names, geometry, joints, sensors, actuators."""
    names = {
        f"{obj}:{i}": np.array([getattr(m, obj)(i).name], dtype=object)
        for obj, n in (("body", m.nbody), ("geom", m.ngeom), ("site", m.nsite),
                       ("joint", m.njnt), ("sensor", m.nsensor), ("actuator", m.nu))
        for i in range(n)
    }
    arrays = {k: np.asarray(getattr(m, k)).copy() for k in (
        "geom_type", "geom_size", "geom_pos", "geom_quat", "geom_contype", "geom_conaffinity",
        "geom_group", "site_type", "site_pos", "site_quat", "site_size", "body_pos", "body_quat", "body_mass",
        "jnt_type", "jnt_axis", "jnt_range", "dof_damping", "sensor_type", "sensor_objid",
        "actuator_gainprm", "actuator_biasprm", "actuator_ctrlrange",
    )}
    # a sphere site uses size[0] only; MJCF fills the unused entries with its own defaults
    sphere = arrays["site_type"] == mujoco.mjtGeom.mjGEOM_SPHERE
    arrays["site_size"][sphere, 1:] = 0.0
    return {**names, **arrays}


@pytest.mark.parametrize("device", sorted(BUILT_IN_CODE))
def test_a_device_built_in_code_has_no_model_file(device: str) -> None:
    assert not (MODELS / device / f"{device}.xml").exists()
    assert "built in code" in (MODELS / device / "README.md").read_text()


@pytest.mark.parametrize("device", sorted(BUILT_IN_CODE))
def test_scene_file_is_what_the_builder_writes(device: str) -> None:
    """models/<device>/scene.xml is current: rewrite it with `python -m cell.devices.scenes`."""
    a = _signature(mujoco.MjModel.from_xml_path(str(scene_path(device))))
    b = _signature(scene_spec(device).compile())
    assert a.keys() == b.keys()
    for key in a:
        if a[key].dtype == object:
            assert a[key].tolist() == b[key].tolist(), key
        else:
            # MjSpec.to_xml writes 6 significant digits (1.5708 for pi / 2)
            np.testing.assert_allclose(a[key], b[key], rtol=5e-6, atol=1e-6, err_msg=key)


@pytest.mark.parametrize("device", DEVICES)
def test_one_root_body_named_after_the_device(device: str) -> None:
    roots = [b.name for b in _spec(device).worldbody.bodies]
    assert roots == [device]


@pytest.mark.parametrize("device", DEVICES)
def test_attaches_twice_with_prefixes_into_a_frame_and_compiles(device: str) -> None:
    parent = mujoco.MjSpec()
    parent.compiler.degree = False
    holder = parent.worldbody.add_body(name="holder", pos=[1.0, 2.0, 0.0])
    for k in (1, 2):
        child = _spec(device)
        attach_device(parent, child, f"{device[:2]}{k}/", body=holder, pos=(3.0 * k, 0.0, 0.0))
    m = parent.compile()
    for k in (1, 2):
        body = m.body(f"{device[:2]}{k}/{device}")
        d = mujoco.MjData(m)
        mujoco.mj_forward(m, d)
        np.testing.assert_allclose(d.xpos[body.id], [1.0 + 3.0 * k, 2.0, 0.0], atol=1e-12)


@pytest.mark.parametrize(
    ("device", "sensors", "actuators", "joints"),
    [
        ("light_curtain", [f"beam{k}" for k in range(51)], [], []),
        ("floor_mat", ["mat"], [], ["mat"]),
        ("fence", ["gate_pos"], ["gate"], ["gate"]),
        ("operator", ["position"], ["x", "y", "yaw", "x_vel", "y_vel", "yaw_vel"],
         ["x", "y", "z", "yaw"]),
    ],
)
def test_named_elements_of_the_contract(
    device: str, sensors: list[str], actuators: list[str], joints: list[str]
) -> None:
    m = _load(device)
    assert [m.sensor(i).name for i in range(m.nsensor)] == sensors
    assert [m.actuator(i).name for i in range(m.nu)] == actuators
    assert [m.joint(i).name for i in range(m.njnt)] == joints


@pytest.mark.parametrize("device", DEVICES)
def test_geom_classes_follow_the_conventions(device: str) -> None:
    m = _load(device)
    groups = set(m.geom_group.tolist())
    assert groups <= {2, 3}
    visual = m.geom_group == 2
    assert np.all(m.geom_contype[visual] == 0) and np.all(m.geom_conaffinity[visual] == 0)
    assert np.all(m.geom_contype[~visual] == 1)


def test_curtain_default_is_30_mm_over_1_5_m() -> None:
    g = LightCurtainGeometry()
    assert (g.resolution_mm, g.n_beams) == (30.0, 51)
    assert g.top_m - g.bottom_m == pytest.approx(1.5)


@pytest.mark.parametrize(
    "make",
    [
        lambda: LightCurtainGeometry(resolution_mm=10.0),
        lambda: LightCurtainGeometry(width_m=0.0),
        lambda: FloorMatGeometry(width_m=0.5),
        lambda: FenceGeometry(side_m=1.5),
        lambda: FenceGeometry(gate_offset_m=1.8),
    ],
)
def test_bad_geometry_is_a_scenario_error(make: Callable[[], object]) -> None:
    with pytest.raises(ScenarioError, match="expected"):
        make()


def test_gate_opens_on_its_actuator_and_the_switch_follows() -> None:
    from cell.devices.fence import GATE_OPEN_RAD, gate_closed

    m = mujoco.MjModel.from_xml_path(str(MODELS / "fence" / "scene.xml"))
    d = mujoco.MjData(m)
    angle = d.sensor("gate_pos").data
    mujoco.mj_forward(m, d)
    assert gate_closed(float(angle[0]))
    d.ctrl[m.actuator("gate").id] = GATE_OPEN_RAD
    mujoco.mj_step(m, d, nstep=round(1.0 / m.opt.timestep))
    assert float(angle[0]) == pytest.approx(GATE_OPEN_RAD, abs=0.01)
    assert not gate_closed(float(angle[0]))
    # opened outward: the leaf's free edge is outside the fence line (y < -side/2)
    leaf = d.geom("gate").xpos
    assert leaf[1] < -FenceGeometry().side_m / 2.0 - 0.3
    d.ctrl[m.actuator("gate").id] = 0.0
    mujoco.mj_step(m, d, nstep=round(1.0 / m.opt.timestep))
    assert gate_closed(float(angle[0]))
    assert d.ncon == 0  # the leaf touches neither the posts nor the floor
