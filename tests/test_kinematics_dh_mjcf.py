"""dh_spec / dh_model: the MuJoCo model built from a DH table has the DHRobot's site poses,
Jacobian, joint limits and link inertials (checked against MuJoCo's own kinematics)."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from dynamics_cases import random_state, with_random_dynamics

from kinematics_cases import BASE, TOOL
from kinematics_cases import ROBOTS as TABLES

from cell.kinematics import DHLink, DHRobot, Payload, dh_model, dh_spec
from cell.kinematics.arm_types import planar2_arm, planar3_arm

ROBOTS = {
    **TABLES,
    "planar2": lambda: planar2_arm(0.7, 0.4, base=BASE),
    "planar3": lambda: planar3_arm(0.5, 0.4, 0.2),
    # a mixed chain with offsets on both joint kinds
    "RPRP": lambda: DHRobot(
        [DHLink(0.2, 0.1, 0.4, offset=0.3), DHLink(0.1, -0.2, -1.1, offset=-0.5, prismatic=True),
         DHLink(-0.1, 0.3, 0.9, offset=1.2), DHLink(0.05, 0.0, 0.0, offset=0.2, prismatic=True)],
        base=BASE, tool=TOOL, name="RPRP"),
}


def _kinematics(robot: DHRobot, q: np.ndarray) -> tuple[mujoco.MjModel, mujoco.MjData]:
    model = dh_model(robot)
    data = mujoco.MjData(model)
    data.qpos[:] = q
    mujoco.mj_forward(model, data)
    return model, data


@pytest.mark.parametrize("name", sorted(ROBOTS))
@pytest.mark.parametrize("seed", range(4))
def test_site_poses_equal_fk(name: str, seed: int) -> None:
    robot = ROBOTS[name]()
    q, _, _ = random_state(robot, seed)
    _, data = _kinematics(robot, q)
    T = robot.fk(q)
    np.testing.assert_allclose(data.site("tcp").xpos, T[:3, 3], atol=1e-12)
    np.testing.assert_allclose(data.site("tcp").xmat.reshape(3, 3), T[:3, :3], atol=1e-12)
    F = robot.fk_all(q)[-1]
    np.testing.assert_allclose(data.site("flange").xpos, F[:3, 3], atol=1e-12)
    np.testing.assert_allclose(data.site("flange").xmat.reshape(3, 3), F[:3, :3], atol=1e-12)


@pytest.mark.parametrize("name", sorted(ROBOTS))
@pytest.mark.parametrize("seed", range(4))
def test_mj_jac_equals_jacobian(name: str, seed: int) -> None:
    robot = ROBOTS[name]()
    q, _, _ = random_state(robot, seed)
    model, data = _kinematics(robot, q)
    jacp, jacr = np.zeros((3, model.nv)), np.zeros((3, model.nv))
    mujoco.mj_jacSite(model, data, jacp, jacr, model.site("tcp").id)
    np.testing.assert_allclose(np.vstack([jacp, jacr]), robot.jacobian(q), atol=1e-12)


@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_joint_kinds_and_limits(name: str) -> None:
    robot = ROBOTS[name]()
    model = dh_model(robot)
    assert model.nq == model.nv == robot.n
    assert model.nu == 0 and not np.any(model.dof_damping) and not np.any(model.dof_armature)
    for i, link in enumerate(robot.links):
        jnt = model.joint(f"joint{i + 1}")
        kind = mujoco.mjtJoint.mjJNT_SLIDE if link.prismatic else mujoco.mjtJoint.mjJNT_HINGE
        assert jnt.type[0] == kind
        if robot.qlim is None:
            assert not jnt.limited[0]
        else:
            assert jnt.limited[0]
            np.testing.assert_array_equal(jnt.range, robot.qlim[i])


@pytest.mark.parametrize("name", ["arm6", "spherical", "cylindrical", "cartesian", "RPRP"])
@pytest.mark.parametrize("seed", range(3))
def test_link_inertials_are_in_dh_frames(name: str, seed: int) -> None:
    """Body link<i>'s mass, centre of mass and world inertia are DH link i's m, r, I carried
    by DH frame i (MuJoCo's xipos and ximat diag(body_inertia) ximat^T)."""
    robot = with_random_dynamics(ROBOTS[name](), 1)
    q, _, _ = random_state(robot, seed)
    model = dh_model(robot)
    data = mujoco.MjData(model)
    data.qpos[:] = q
    mujoco.mj_forward(model, data)
    frames = robot.fk_all(q)
    for i, link in enumerate(robot.links):
        body = data.body(f"link{i + 1}")
        R, o = frames[i + 1][:3, :3], frames[i + 1][:3, 3]
        assert model.body(f"link{i + 1}").mass[0] == pytest.approx(link.m, rel=1e-12)
        np.testing.assert_allclose(body.xipos, o + R @ link.r_vec, atol=1e-12)
        Ri = body.ximat.reshape(3, 3)
        world_inertia = Ri @ np.diag(model.body(f"link{i + 1}").inertia) @ Ri.T
        np.testing.assert_allclose(world_inertia, R @ link.I_mat @ R.T, atol=1e-12)


def test_payload_body_sits_at_the_tool() -> None:
    robot = ROBOTS["arm6"]()
    load = Payload(2.5, (0.01, -0.02, 0.05), np.diag([0.01, 0.02, 0.015]))
    model = dh_model(robot, payload=load)
    data = mujoco.MjData(model)
    q, _, _ = random_state(robot, 3)
    data.qpos[:] = q
    mujoco.mj_forward(model, data)
    T = robot.fk(q)
    assert model.body("payload").mass[0] == pytest.approx(2.5)
    np.testing.assert_allclose(data.body("payload").xipos, T[:3, :3] @ load.com + T[:3, 3], atol=1e-12)
    assert model.body("payload").parentid[0] == model.body("link6").id


def test_spec_name_and_massless_links_compile() -> None:
    spec = dh_spec(planar2_arm(1.0, 1.0), name="two_link")
    model = spec.compile()
    assert spec.modelname == "two_link" and model.nbody == 4
    assert np.all(model.body_mass[2:] < 1e-9)
