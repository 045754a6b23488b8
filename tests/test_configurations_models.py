"""models/polar, models/cylindrical, models/cartesian: the MuJoCo models built from their DH tables.

Outside references: MuJoCo's own kinematics (flange site pose, mj_jacSite) against the DH chain;
dh.toml read with tomllib; the written <kind>.xml files loaded by MuJoCo against the builder.
"""

from __future__ import annotations

import math
import tomllib
import zlib

import mujoco
import numpy as np
import pytest

from cell.build.dh_model import robot_spec
from cell.kinematics.robot_kinds import CONFIGURATIONS, kind_robot, load_table
from cell.paths import MODELS_DIR

FK_TOL = 1e-9
HOLD_TOL = 1e-3       # home held within 1 mrad / 1 mm after 1 s under gravity compensation
N_CONFIGS = 24


@pytest.fixture(scope="module", params=CONFIGURATIONS)
def kind(request) -> str:
    return request.param


@pytest.fixture(scope="module")
def model(kind: str) -> mujoco.MjModel:
    return robot_spec(kind).compile()


def _random_qs(kind: str, n: int = N_CONFIGS) -> np.ndarray:
    t = load_table(kind)
    rng = np.random.default_rng(zlib.crc32(kind.encode()))
    return rng.uniform(t.qlim[:, 0], t.qlim[:, 1], size=(n, t.n))


def _site_pose(model: mujoco.MjModel, data: mujoco.MjData, name: str) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = data.site(name).xmat.reshape(3, 3)
    T[:3, 3] = data.site(name).xpos
    return T


def test_fk_equals_mujoco_flange(kind: str, model: mujoco.MjModel) -> None:
    robot = kind_robot(kind)
    data = mujoco.MjData(model)
    for q in _random_qs(kind):
        data.qpos[:] = q
        mujoco.mj_kinematics(model, data)
        assert np.allclose(robot.fk(q), _site_pose(model, data, "flange"), atol=FK_TOL)


def test_jacobian_equals_mujoco(kind: str, model: mujoco.MjModel) -> None:
    robot = kind_robot(kind)
    data = mujoco.MjData(model)
    site = model.site("flange").id
    jp, jr = np.zeros((3, model.nv)), np.zeros((3, model.nv))
    for q in _random_qs(kind, 8):
        data.qpos[:] = q
        mujoco.mj_forward(model, data)
        mujoco.mj_jacSite(model, data, jp, jr, site)
        assert np.allclose(robot.jacobian(q), np.vstack([jp, jr]), atol=FK_TOL)


def test_prismatic_joints_are_slides(kind: str, model: mujoco.MjModel) -> None:
    t = load_table(kind)
    types = [model.jnt_type[model.joint(f"joint{i}").id] for i in range(1, t.n + 1)]
    assert types == [mujoco.mjtJoint.mjJNT_SLIDE if p else mujoco.mjtJoint.mjJNT_HINGE
                     for p in t.prismatic]
    assert any(t.prismatic)


def test_limits_torques_masses_follow_dh_toml(kind: str, model: mujoco.MjModel) -> None:
    raw = tomllib.loads((MODELS_DIR / kind / "dh.toml").read_text())["link"]
    for i, link in enumerate(raw, 1):
        prismatic = link.get("type") == "prismatic"
        unit = 1.0 if prismatic else math.pi / 180.0
        qlim = np.array(link["qlim_m" if prismatic else "qlim_deg"]) * unit
        rated = link["force_n" if prismatic else "torque_nm"]
        j, a = model.joint(f"joint{i}").id, model.actuator(f"act{i}").id
        assert np.allclose(model.jnt_range[j], qlim, atol=1e-12)
        assert np.allclose(model.actuator_ctrlrange[a], qlim, atol=1e-12)
        assert np.allclose(model.actuator_forcerange[a], [-rated, rated])
        assert np.allclose(model.jnt_actfrcrange[j], [-rated, rated])
        assert model.body_mass[model.body(f"link{i}").id] == pytest.approx(link["mass_kg"])
        assert np.allclose(sorted(model.body_inertia[model.body(f"link{i}").id]),
                           sorted(link["inertia_kgm2"]))


def test_written_xml_equals_builder(kind: str, model: mujoco.MjModel) -> None:
    """models/<kind>/<kind>.xml is what the builder writes (MjSpec.to_xml: 6 significant digits)."""
    written = mujoco.MjModel.from_xml_path(str(MODELS_DIR / kind / f"{kind}.xml"))
    for field in ("nbody", "njnt", "ngeom", "nu", "nsensor", "nsite", "nkey"):
        assert getattr(written, field) == getattr(model, field), field
    for field in ("body_pos", "body_quat", "body_mass", "body_ipos", "jnt_range", "geom_size",
                  "geom_pos", "actuator_gainprm", "actuator_biasprm", "site_pos", "key_qpos"):
        assert np.allclose(getattr(written, field), getattr(model, field), atol=1e-5), field


def test_home_is_held_under_gravity(kind: str, model: mujoco.MjModel) -> None:
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    mujoco.mj_step(model, data, nstep=round(1.0 / model.opt.timestep))
    assert np.max(np.abs(data.qpos - model.key_qpos[0])) < HOLD_TOL


def test_home_points_the_flange_down(kind: str) -> None:
    t = load_table(kind)
    assert np.allclose(kind_robot(kind).fk(t.home)[:3, 2], [0.0, 0.0, -1.0], atol=1e-12)


def test_servo_lags_are_equal(kind: str) -> None:
    """kv + damping = kp T with the same lag T on every joint (the rule of models/arm6)."""
    lags = [(s.kv + s.damping) / s.kp for s in load_table(kind).servos]
    assert np.allclose(lags, 0.014, atol=0.0005)


def test_rne_of_the_table_equals_mujoco_inverse_dynamics(kind: str) -> None:
    """DHRobot.rne on the table's link masses (DH frames) = mj_inverse on the model built from
    the same table, plus the joints' armature and viscous damping (MuJoCo adds both), to 1e-6."""
    spec = robot_spec(kind)
    spec.option.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT
    model = spec.compile()
    data = mujoco.MjData(model)
    t = load_table(kind)
    robot = kind_robot(kind)
    armature = np.array([s.armature for s in t.servos])
    damping = np.array([s.damping for s in t.servos])
    rng = np.random.default_rng(zlib.crc32(f"rne {kind}".encode()))
    for q in _random_qs(kind, 10):
        qd, qdd = rng.normal(size=t.n), rng.normal(size=t.n)
        data.qpos[:], data.qvel[:], data.qacc[:] = q, qd, qdd
        mujoco.mj_inverse(model, data)
        tau = robot.rne(q, qd, qdd, gravity=model.opt.gravity) + armature * qdd + damping * qd
        assert np.allclose(tau, data.qfrc_inverse, atol=1e-6)
