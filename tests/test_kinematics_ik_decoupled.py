"""Closed-form IK of the polar, cylindrical and cartesian configurations (kinematic decoupling).

Outside references: the `tcp` site of each MuJoCo model (moved off the flange by a tool offset)
at seeded random joint vectors; the notes' closed forms for the arm's positioning joints
(cylindrical: height and radius; polar: atan2, elevation and radial length = norm).
"""

from __future__ import annotations

import math
import zlib

import mujoco
import numpy as np
import pytest

from cell.build.dh_model import robot_spec
from cell.errors import UnreachableError
from cell.kinematics import DHLink, DHRobot, NoClosedFormError
from cell.kinematics.robot_kinds import CONFIGURATIONS, kind_robot, load_table

POSE_TOL = 1e-9
N_POSES = 40
# flange_T_tcp of the test: a tool 0.11 m long with a 20 mm side offset, turned 30 deg (chosen).
TOOL = np.array([[math.cos(0.5236), -math.sin(0.5236), 0.0, 0.02],
                 [math.sin(0.5236), math.cos(0.5236), 0.0, 0.0],
                 [0.0, 0.0, 1.0, 0.11],
                 [0.0, 0.0, 0.0, 1.0]])


def _tool_model(kind: str) -> mujoco.MjModel:
    spec = robot_spec(kind)
    site, flange = spec.site("tcp"), spec.site("flange")
    R = np.zeros(9)
    mujoco.mju_quat2Mat(R, np.array(flange.quat))
    R = R.reshape(3, 3)
    site.pos = (np.array(flange.pos) + R @ TOOL[:3, 3]).tolist()
    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, (R @ TOOL[:3, :3]).reshape(9))
    site.quat = q.tolist()
    return spec.compile()


def _tcp(model: mujoco.MjModel, data: mujoco.MjData, q: np.ndarray) -> np.ndarray:
    data.qpos[:] = q
    mujoco.mj_kinematics(model, data)
    T = np.eye(4)
    T[:3, :3] = data.site("tcp").xmat.reshape(3, 3)
    T[:3, 3] = data.site("tcp").xpos
    return T


@pytest.mark.parametrize("kind", CONFIGURATIONS)
def test_fk_of_ik_equals_mujoco_tcp(kind: str) -> None:
    model, t = _tool_model(kind), load_table(kind)
    data = mujoco.MjData(model)
    robot = kind_robot(kind, tool=TOOL)
    rng = np.random.default_rng(zlib.crc32(kind.encode()))
    for q in rng.uniform(t.qlim[:, 0], t.qlim[:, 1], size=(N_POSES, 6)):
        T = _tcp(model, data, q)
        sols = robot.ik(T, q_near=q)
        assert sols, kind
        assert np.allclose(sols[0], q, atol=1e-8)   # the branch nearest q is q itself
        for s in sols:
            assert robot.within_limits(s, tol=1e-12)
            assert np.allclose(_tcp(model, data, s), T, atol=POSE_TOL)


@pytest.mark.parametrize("kind", CONFIGURATIONS)
def test_every_wrist_branch_is_found(kind: str) -> None:
    """Away from the limits both wrist branches (q5 and -q5) come back."""
    t = load_table(kind)
    robot = kind_robot(kind)
    q = t.qlim.mean(axis=1)
    q[3:] = (0.3, 0.8, -0.4)
    sols = robot.ik(robot.fk(q), q_near=q)
    assert any(np.isclose(s[4], -0.8) for s in sols) and any(np.isclose(s[4], 0.8) for s in sols)


def test_cylindrical_positioning_closed_form() -> None:
    """Wrist centre at radius r, height z, angle phi: q1 = phi, q2 = z - d1, q3 = r."""
    robot = kind_robot("cylindrical")
    r, z, phi = 0.6, 0.9, 0.7
    T = np.eye(4)
    T[:3, :3] = np.diag([1.0, -1.0, -1.0])      # flange down: wrist centre d6 above it
    T[:3, 3] = [r * math.cos(phi), r * math.sin(phi), z - robot.links[5].d]
    q = robot.ik(T, q_near=np.array([0.7, 0.5, 0.5, 0.0, 1.5, 0.0]))[0]
    assert q[:3] == pytest.approx([phi, z - robot.links[0].d, r], abs=1e-12)


def test_polar_positioning_closed_form() -> None:
    """theta1 = atan2(y, x), elevation = atan2(z - d1, rho), radial length = norm."""
    robot = kind_robot("polar")
    p = np.array([0.5, -0.3, 0.55])
    T = np.eye(4)
    T[:3, :3] = np.diag([1.0, -1.0, -1.0])
    T[:3, 3] = p - [0.0, 0.0, robot.links[5].d]
    q = robot.ik(T, q_near=np.array([-0.5, 0.2, 0.6, 0.0, 1.2, 0.0]))[0]
    rel = p - [0.0, 0.0, robot.links[0].d]
    assert q[0] == pytest.approx(math.atan2(p[1], p[0]), abs=1e-12)
    assert -q[1] == pytest.approx(math.atan2(rel[2], math.hypot(rel[0], rel[1])), abs=1e-12)
    assert q[2] == pytest.approx(np.linalg.norm(rel), abs=1e-12)


def test_cartesian_positioning_is_the_slides() -> None:
    robot = kind_robot("cartesian")
    T = np.eye(4)
    T[:3, :3] = np.diag([1.0, -1.0, -1.0])
    T[:3, 3] = [0.4, -0.7, 2.0 - 0.9 - robot.links[5].d]   # rails at 2.0 m, wrist 0.9 m below
    q = robot.ik(T, q_near=np.array([0.0, 0.0, 0.5, 0.0, 1.5, 0.0]))[0]
    assert q[:3] == pytest.approx([0.4, -0.7, 0.9], abs=1e-12)


@pytest.mark.parametrize("kind", CONFIGURATIONS)
def test_out_of_reach_raises(kind: str) -> None:
    robot = kind_robot(kind)
    T = np.eye(4)
    T[:3, 3] = [5.0, 0.0, 1.0]
    with pytest.raises(UnreachableError):
        robot.ik(T)


def test_prismatic_chain_without_closed_form_raises() -> None:
    robot = DHRobot([DHLink(0.3, 0.1, 0.4), DHLink(0.0, 0.0, -math.pi / 2, prismatic=True),
                     DHLink(0.0, 0.0, 0.0, prismatic=True), DHLink(0, 0, -math.pi / 2),
                     DHLink(0, 0, math.pi / 2), DHLink(0.1, 0, 0)])
    with pytest.raises(NoClosedFormError):
        robot.ik(np.eye(4))
