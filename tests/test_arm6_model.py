"""models/arm6: the MJCF agrees with its DH table, its limits and its README, and its servos work.

Outside references: MuJoCo's own kinematics (site pose, mj_jacSite) against the DH chain of
cell.kinematics; dh.toml read with tomllib; the lecture notes' cubic (eq. 6) as the setpoint.
"""

from __future__ import annotations

import re
import tomllib
from pathlib import Path

import mujoco
import numpy as np
import pytest

from cell.kinematics import arm6_robot
from cell.paths import MODELS_DIR
from cell.trajectory import cubic_coefficients

ARM6_DIR: Path = MODELS_DIR / "arm6"
N_JOINTS = 6
FK_TOL_M = 1e-9  # issue 2: "FK from the DH table equals MuJoCo's flange site pose to 1e-9 m"
ROT_TOL = 1e-9  # rotation matrix entries, same bound
JAC_TOL = 1e-9
HOLD_TOL_RAD = 1e-3  # gravity compensation: home held within 1 mrad after 1 s
SLOW_MOVE_TOL_RAD = 5e-3  # servo tracking of a slow cubic move
PATH_RATE_HZ = 250.0  # path-update rate of the robot controller (issue 2 default)
N_RANDOM_CONFIGS = 24


def _dh() -> dict:
    with (ARM6_DIR / "dh.toml").open("rb") as f:
        return tomllib.load(f)


DH = _dh()
LINKS = DH["link"]
QLIM = np.radians([link["qlim_deg"] for link in LINKS])
TORQUE = np.array([link["torque_nm"] for link in LINKS])


@pytest.fixture(scope="module")
def model() -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_path(str(ARM6_DIR / "arm6.xml"))


@pytest.fixture()
def data(model: mujoco.MjModel) -> mujoco.MjData:
    return mujoco.MjData(model)


def _random_q(seed: int) -> np.ndarray:
    return np.random.default_rng(seed).uniform(QLIM[:, 0], QLIM[:, 1])


def _joint_ids(model: mujoco.MjModel) -> list[int]:
    return [model.joint(f"joint{i}").id for i in range(1, N_JOINTS + 1)]


def _set_q(model: mujoco.MjModel, data: mujoco.MjData, q: np.ndarray) -> None:
    for jid, qi in zip(_joint_ids(model), q):
        data.qpos[model.jnt_qposadr[jid]] = qi
    mujoco.mj_forward(model, data)


# ----------------------------------------------------------------------------- structure
def test_model_options_and_names(model: mujoco.MjModel) -> None:
    assert model.opt.timestep == 0.002
    assert model.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    assert model.nq == model.nv == model.nu == N_JOINTS
    assert model.body("arm6").jntnum[0] == 0  # bolted to its parent, no free joint
    for i in range(1, N_JOINTS + 1):
        joint = model.joint(f"joint{i}")
        assert joint.type[0] == mujoco.mjtJoint.mjJNT_HINGE
        assert model.body(int(joint.bodyid[0])).name == f"link{i}"
        np.testing.assert_array_equal(joint.pos, [0.0, 0.0, 0.0])
        np.testing.assert_array_equal(joint.axis, [0.0, 0.0, 1.0])
        assert model.actuator(f"act{i}").trnid[0] == joint.id
        assert model.actuator(f"act{i}").trntype[0] == mujoco.mjtTrn.mjTRN_JOINT
    for name in ("flange", "tcp"):
        assert model.site(name).bodyid[0] == model.body("link6").id


def test_total_mass_is_of_the_6kg_class(model: mujoco.MjModel) -> None:
    assert 50.0 <= model.body("arm6").subtreemass[0] <= 60.0


def test_visual_and_collision_classes(model: mujoco.MjModel) -> None:
    for gid in range(model.ngeom):
        geom = model.geom(gid)
        if geom.group[0] == 2:
            assert geom.contype[0] == 0 and geom.conaffinity[0] == 0, geom.name
        else:
            assert geom.group[0] == 3, geom.name
            assert geom.contype[0] != 0 and geom.conaffinity[0] != 0, geom.name
            assert mujoco.mjtGeom(int(geom.type[0])) in (mujoco.mjtGeom.mjGEOM_CAPSULE,
                                                         mujoco.mjtGeom.mjGEOM_CYLINDER)


# ----------------------------------------------------------------------------- kinematics
@pytest.mark.parametrize("seed", range(N_RANDOM_CONFIGS))
def test_flange_pose_equals_dh_fk(model: mujoco.MjModel, data: mujoco.MjData, seed: int) -> None:
    q = _random_q(seed)
    _set_q(model, data, q)
    world_T_flange = arm6_robot().fk(q)
    site = data.site("flange")
    np.testing.assert_allclose(site.xpos, world_T_flange[:3, 3], rtol=0, atol=FK_TOL_M)
    np.testing.assert_allclose(site.xmat.reshape(3, 3), world_T_flange[:3, :3], rtol=0,
                               atol=ROT_TOL)


@pytest.mark.parametrize("seed", range(N_RANDOM_CONFIGS))
def test_link_frames_equal_dh_frames(model: mujoco.MjModel, data: mujoco.MjData, seed: int) -> None:
    """Body link<i+1> sits at DH frame i (before its own joint turns it): frame 1..5."""
    q = _random_q(1000 + seed)
    _set_q(model, data, q)
    frames = arm6_robot().fk_all(q)
    for i in range(1, N_JOINTS):
        body = data.body(f"link{i + 1}")
        R_body = body.xmat.reshape(3, 3)
        # the body frame has turned by q_{i+1} about its z: undo it to compare with frame i
        c, s = np.cos(q[i]), np.sin(q[i])
        Rz_q = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
        np.testing.assert_allclose(body.xpos, frames[i][:3, 3], rtol=0, atol=FK_TOL_M)
        np.testing.assert_allclose(R_body @ Rz_q.T, frames[i][:3, :3], rtol=0, atol=ROT_TOL)


@pytest.mark.parametrize("seed", range(N_RANDOM_CONFIGS))
def test_flange_jacobian_equals_dh_jacobian(model: mujoco.MjModel, data: mujoco.MjData,
                                           seed: int) -> None:
    q = _random_q(2000 + seed)
    _set_q(model, data, q)
    jacp = np.zeros((3, model.nv))
    jacr = np.zeros((3, model.nv))
    mujoco.mj_jacSite(model, data, jacp, jacr, model.site("flange").id)
    dofs = [model.jnt_dofadr[j] for j in _joint_ids(model)]
    J_mujoco = np.vstack([jacp[:, dofs], jacr[:, dofs]])
    np.testing.assert_allclose(J_mujoco, arm6_robot().jacobian(q), rtol=0, atol=JAC_TOL)


def test_tcp_starts_at_the_flange(model: mujoco.MjModel) -> None:
    np.testing.assert_array_equal(model.site("tcp").pos, model.site("flange").pos)
    np.testing.assert_array_equal(model.site("tcp").quat, model.site("flange").quat)


# ----------------------------------------------------------------------------- limits
@pytest.mark.parametrize("i", range(N_JOINTS))
def test_limits_equal_dh_toml(model: mujoco.MjModel, i: int) -> None:
    joint = model.joint(f"joint{i + 1}")
    actuator = model.actuator(f"act{i + 1}")
    assert joint.limited[0] and actuator.ctrllimited[0] and actuator.forcelimited[0]
    np.testing.assert_allclose(joint.range, QLIM[i], rtol=0, atol=1e-15)
    np.testing.assert_allclose(actuator.ctrlrange, QLIM[i], rtol=0, atol=1e-15)
    np.testing.assert_array_equal(actuator.forcerange, [-TORQUE[i], TORQUE[i]])
    # the total at the joint (servo + gravity compensation) has the same bound
    assert model.jnt_actfrclimited[joint.id]
    np.testing.assert_array_equal(model.jnt_actfrcrange[joint.id], [-TORQUE[i], TORQUE[i]])


def test_home_keyframe_within_limits_and_pointing_down(model: mujoco.MjModel,
                                                       data: mujoco.MjData) -> None:
    key = model.key("home")
    assert np.all(key.qpos >= QLIM[:, 0]) and np.all(key.qpos <= QLIM[:, 1])
    np.testing.assert_array_equal(key.ctrl, key.qpos)
    mujoco.mj_resetDataKeyframe(model, data, key.id)
    mujoco.mj_forward(model, data)
    tool_z = data.site("tcp").xmat.reshape(3, 3)[:, 2]
    np.testing.assert_allclose(tool_z, [0.0, 0.0, -1.0], atol=1e-12)
    assert data.site("tcp").xpos[0] > 0.3  # in front of the robot
    assert data.ncon == 0


# ----------------------------------------------------------------------------- README
def _markdown_table(text: str, first_header: str) -> list[list[str]]:
    """Body rows of the first markdown table whose header starts with `first_header`."""
    lines = text.splitlines()
    for k, line in enumerate(lines):
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if line.lstrip().startswith("|") and cells[0] == first_header:
            rows = []
            for body in lines[k + 2:]:
                if not body.lstrip().startswith("|"):
                    break
                rows.append([c.strip() for c in body.strip().strip("|").split("|")])
            return rows
    raise AssertionError(f"README.md has no table whose header starts with {first_header!r}")


def _number(cell: str) -> float:
    return float(re.sub(r"[^0-9eE.+-]", "", cell.replace("\u2212", "-")))


README = (ARM6_DIR / "README.md").read_text()


def test_readme_dh_table_equals_dh_toml() -> None:
    rows = _markdown_table(README, "i")
    assert [int(r[0]) for r in rows] == list(range(1, N_JOINTS + 1))
    for row, link in zip(rows, LINKS):
        assert [_number(c) for c in row[1:5]] == [link["d"], link["a"], link["alpha_deg"],
                                                  link["offset_deg"]]


def test_readme_limits_table_equals_dh_toml() -> None:
    rows = _markdown_table(README, "joint")
    assert [int(r[0]) for r in rows] == list(range(1, N_JOINTS + 1))
    for row, link in zip(rows, LINKS):
        assert [_number(c) for c in row[1:6]] == [*link["qlim_deg"], link["vmax_deg_s"],
                                                  link["amax_deg_s2"], link["torque_nm"]]


# ----------------------------------------------------------------------------- servos
@pytest.mark.parametrize("seed", range(8))
def test_gravity_is_compensated_through_the_actuators(model: mujoco.MjModel,
                                                      data: mujoco.MjData, seed: int) -> None:
    """At rest with ctrl = q the joint torque equals the gravity torque of MuJoCo's RNE."""
    q = _random_q(3000 + seed)
    _set_q(model, data, q)
    data.ctrl[:] = q
    mujoco.mj_forward(model, data)
    gravity = np.zeros(model.nv)
    mujoco.mj_rne(model, data, 0, gravity)  # bias forces at qvel = 0: gravity only
    np.testing.assert_allclose(data.qfrc_actuator, gravity, rtol=0, atol=1e-9)
    np.testing.assert_allclose(data.qfrc_passive, 0.0, atol=1e-12)


def test_home_is_held_under_gravity(model: mujoco.MjModel, data: mujoco.MjData) -> None:
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    home = data.qpos.copy()
    mujoco.mj_step(model, data, nstep=round(1.0 / model.opt.timestep))
    assert np.max(np.abs(data.qpos - home)) < HOLD_TOL_RAD


def test_servo_lag_is_equal_on_every_joint(model: mujoco.MjModel) -> None:
    """(kv + damping) / kp is the same time constant on all joints: a move lags in time only."""
    kp = model.actuator_gainprm[:, 0]
    kv = -model.actuator_biasprm[:, 2]
    np.testing.assert_array_equal(-model.actuator_biasprm[:, 1], kp)
    lag_s = (kv + model.dof_damping) / kp
    np.testing.assert_allclose(lag_s, lag_s[0], rtol=1e-9)


def _track_cubic(model: mujoco.MjModel, data: mujoco.MjData, dq: np.ndarray,
                 tf: float) -> float:
    """Max |q_set(t) - q(t)| (rad) over a cubic move from home by dq in tf s, setpoint at 250 Hz."""
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    q0 = data.qpos.copy()
    a0, a1, a2, a3 = cubic_coefficients(q0, q0 + dq, tf)
    steps_per_tick = round(1.0 / PATH_RATE_HZ / model.opt.timestep)
    n_steps = round((tf + 0.2) / model.opt.timestep)

    def setpoint(t: float) -> np.ndarray:
        t = min(t, tf)
        return a0 + a1 * t + a2 * t**2 + a3 * t**3

    worst = 0.0
    for k in range(n_steps):
        if k % steps_per_tick == 0:
            data.ctrl[:] = setpoint(data.time)
        mujoco.mj_step(model, data)
        worst = max(worst, float(np.max(np.abs(setpoint(data.time) - data.qpos))))
    return worst


SLOW_MOVES = {f"joint{i + 1}": np.eye(N_JOINTS)[i] * 0.3 for i in range(N_JOINTS)}
SLOW_MOVES["all"] = np.array([0.3, 0.3, -0.3, 0.3, -0.3, 0.3])


@pytest.mark.parametrize("dq", SLOW_MOVES.values(), ids=SLOW_MOVES.keys())
def test_servo_tracks_a_slow_cubic_move(model: mujoco.MjModel, data: mujoco.MjData,
                                        dq: np.ndarray) -> None:
    assert _track_cubic(model, data, dq, tf=3.0) < SLOW_MOVE_TOL_RAD


VMAX = np.radians([link["vmax_deg_s"] for link in LINKS])
AMAX = np.radians([link["amax_deg_s2"] for link in LINKS])


@pytest.mark.parametrize("seed", range(32))
def test_torque_limits_cover_the_bare_arm_at_vmax_and_amax(model: mujoco.MjModel,
                                                           data: mujoco.MjData,
                                                           seed: int) -> None:
    """Inverse dynamics (mj_inverse, contacts off) at +-vmax and +-amax on every joint at once."""
    rng = np.random.default_rng(4000 + seed)
    _set_q(model, data, _random_q(4000 + seed))
    data.qvel[:] = VMAX * rng.choice([-1.0, 1.0], N_JOINTS)
    data.qacc[:] = AMAX * rng.choice([-1.0, 1.0], N_JOINTS)
    saved = model.opt.disableflags
    model.opt.disableflags = saved | mujoco.mjtDisableBit.mjDSBL_CONSTRAINT
    try:
        mujoco.mj_inverse(model, data)
    finally:
        model.opt.disableflags = saved
    assert np.all(np.abs(data.qfrc_inverse) <= TORQUE)
