"""Inverse dynamics: DHRobot.rne == Lagrange-Euler == MuJoCo (mj_inverse, mj_fullM) to 1e-6 N m
for the jointed arm (arm6), a polar (R-R-P), a cylindrical (R-P-P) and a cartesian (P-P-P) arm,
with gravity and with a payload at the tool, on seeded random states."""

from __future__ import annotations

import dataclasses

import mujoco
import numpy as np
import pytest
from dynamics_cases import box_inertia, cylinder_inertia, random_state

from cell.kinematics import DHRobot, Payload, dh_model, lagrange_euler, lagrange_terms
from cell.kinematics.arm6_dynamics import ARM6_XML, arm6_dynamic_robot, arm6_link_dynamics
from cell.kinematics.arm_types import cartesian_arm, cylindrical_arm, spherical_arm
from cell.kinematics.transforms import rotx, roty, rotz, trans

ATOL_NM = 1e-6
BASE = trans(0.3, -0.2, 0.45) @ rotz(0.7)
TOOL = trans(0.0, 0.0, 0.12) @ roty(0.2)
# A gripper with a part: 2.5 kg, centre of mass 6 cm along the tool z and off-axis, box 0.1 x 0.08 x 0.12 m.
PAYLOAD = Payload(2.5, (0.01, -0.015, -0.06), box_inertia(2.5, 0.10, 0.08, 0.12))


def _with(robot: DHRobot, params: list[tuple[float, tuple[float, float, float], np.ndarray]]) -> DHRobot:
    links = [dataclasses.replace(lk, m=m, r=r, I=I) for lk, (m, r, I) in zip(robot.links, params)]
    return DHRobot(links, robot.base, robot.tool, robot.qlim, robot.name)


def polar() -> DHRobot:
    """Polar (spherical) R-R-P, stated masses: 20 kg turret (cylinder r 0.15, h 0.3, axis z0 =
    -y1, 0.15 m below the pivot), 8 kg pivot housing (box 0.2 m), 6 kg telescoping boom (cylinder
    r 0.05 m, l 1.0 m, ending at frame 3)."""
    robot = spherical_arm().with_base(BASE).with_tool(TOOL)
    return _with(robot, [
        (20.0, (0.0, 0.15, 0.0), cylinder_inertia(20.0, 0.15, 0.3, axis=1)),
        (8.0, (0.0, 0.0, -0.05), box_inertia(8.0, 0.2, 0.2, 0.2)),
        (6.0, (0.0, 0.0, -0.5), cylinder_inertia(6.0, 0.05, 1.0, axis=2)),
    ])


def cylindrical() -> DHRobot:
    """Cylindrical R-P-P, stated masses: 30 kg column (cylinder r 0.12, h 0.5, centre 0.25 m
    below frame 1), 10 kg vertical carriage (box 0.25 x 0.2 x 0.3), 5 kg radial arm (cylinder
    r 0.04 m, l 1.2 m, ending at frame 3)."""
    robot = cylindrical_arm().with_base(BASE).with_tool(TOOL)
    return _with(robot, [
        (30.0, (0.0, 0.0, -0.25), cylinder_inertia(30.0, 0.12, 0.5, axis=2)),
        (10.0, (0.02, 0.0, 0.05), box_inertia(10.0, 0.25, 0.2, 0.3)),
        (5.0, (0.0, 0.0, -0.6), cylinder_inertia(5.0, 0.04, 1.2, axis=2)),
    ])


def cartesian() -> DHRobot:
    """Cartesian P-P-P gantry, stated masses: 40 kg first slide (box 1.2 x 0.3 x 0.3), 15 kg
    second slide (box 0.4 x 0.3 x 0.2), 8 kg quill (box 0.1 x 0.1 x 0.8 along its stroke)."""
    robot = cartesian_arm().with_base(BASE).with_tool(TOOL)
    return _with(robot, [
        (40.0, (0.3, 0.0, -0.1), box_inertia(40.0, 1.2, 0.3, 0.3)),
        (15.0, (0.0, 0.05, -0.1), box_inertia(15.0, 0.4, 0.3, 0.2)),
        (8.0, (0.0, 0.0, -0.4), box_inertia(8.0, 0.1, 0.1, 0.8)),
    ])


ROBOTS = {
    "jointed_arm6": lambda: arm6_dynamic_robot(base=BASE, tool=TOOL),
    "polar": polar,
    "cylindrical": cylindrical,
    "cartesian": cartesian,
}
PAYLOADS = {"no_payload": None, "payload": PAYLOAD}


def _mujoco_inverse(model: mujoco.MjModel, q, qd, qdd) -> tuple[np.ndarray, np.ndarray]:
    data = mujoco.MjData(model)
    data.qpos[:], data.qvel[:], data.qacc[:] = q, qd, qdd
    mujoco.mj_inverse(model, data)
    M = np.zeros((model.nv, model.nv))
    mujoco.mj_fullM(model, data, M)
    return data.qfrc_inverse.copy(), M


@pytest.mark.parametrize("load", sorted(PAYLOADS))
@pytest.mark.parametrize("name", sorted(ROBOTS))
@pytest.mark.parametrize("seed", range(5))
def test_rne_lagrange_and_mujoco_agree(name: str, load: str, seed: int) -> None:
    robot, payload = ROBOTS[name](), PAYLOADS[load]
    q, qd, qdd = random_state(robot, seed)
    tau_mj, M_mj = _mujoco_inverse(dh_model(robot, payload=payload), q, qd, qdd)
    np.testing.assert_allclose(robot.rne(q, qd, qdd, payload=payload), tau_mj, rtol=0, atol=ATOL_NM)
    tau_le = lagrange_euler(robot, q, qd, qdd, payload=payload)
    np.testing.assert_allclose(tau_le, tau_mj, rtol=0, atol=ATOL_NM)
    np.testing.assert_allclose(robot.inertia(q, payload=payload), M_mj, rtol=0, atol=ATOL_NM)
    np.testing.assert_allclose(lagrange_terms(robot, q, qd, payload=payload).D, M_mj, rtol=0, atol=ATOL_NM)


@pytest.mark.parametrize("name", sorted(ROBOTS))
@pytest.mark.parametrize("seed", range(3))
def test_gravity_and_velocity_terms_match_mujoco_bias(name: str, seed: int) -> None:
    """gravload == qfrc_bias at rest; coriolis_centrifugal == qfrc_bias with gravity off;
    a tilted gravity vector (a robot on a sloping floor) is taken in the base frame."""
    robot = ROBOTS[name]()
    q, qd, _ = random_state(robot, seed)
    model = dh_model(robot, payload=PAYLOAD)
    tilted = np.array([1.2, -0.7, -9.7])
    model.opt.gravity[:] = tilted
    data = mujoco.MjData(model)
    data.qpos[:] = q
    mujoco.mj_forward(model, data)
    np.testing.assert_allclose(robot.gravload(q, tilted, PAYLOAD), data.qfrc_bias, rtol=0, atol=ATOL_NM)
    c = lagrange_terms(robot, q, 0 * qd, tilted, PAYLOAD).c
    np.testing.assert_allclose(c, data.qfrc_bias, rtol=0, atol=ATOL_NM)
    model.opt.gravity[:] = 0.0
    data.qvel[:] = qd
    mujoco.mj_forward(model, data)
    h_ne = robot.coriolis_centrifugal(q, qd, PAYLOAD)
    np.testing.assert_allclose(h_ne, data.qfrc_bias, rtol=0, atol=ATOL_NM)
    h_le = lagrange_terms(robot, q, qd, (0, 0, 0), PAYLOAD).h
    np.testing.assert_allclose(h_le, data.qfrc_bias, rtol=0, atol=ATOL_NM)


@pytest.mark.parametrize("seed", range(4))
def test_arm6_dh_dynamics_equal_arm6_xml(seed: int) -> None:
    """The link dynamics converted into DH frames reproduce mj_inverse on models/arm6/arm6.xml
    itself, with its armature, damping and gravity compensation switched off."""
    robot = arm6_dynamic_robot()
    model = mujoco.MjModel.from_xml_path(str(ARM6_XML))
    model.dof_damping[:] = 0.0
    model.dof_armature[:] = 0.0
    model.body_gravcomp[:] = 0.0
    model.jnt_actgravcomp[:] = 0
    model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONSTRAINT
    q, qd, qdd = random_state(robot, seed)
    tau_mj, M_mj = _mujoco_inverse(model, q, qd, qdd)
    np.testing.assert_allclose(robot.rne(q, qd, qdd), tau_mj, rtol=0, atol=ATOL_NM)
    np.testing.assert_allclose(robot.inertia(q), M_mj, rtol=0, atol=ATOL_NM)


def test_arm6_link_masses_are_the_models() -> None:
    """models/arm6/README.md: 52.8 kg in all, 15 kg of it the fixed base."""
    assert sum(lk.m for lk in arm6_link_dynamics()) == pytest.approx(52.8 - 15.0)


def test_batched_rne_equals_row_by_row() -> None:
    robot = ROBOTS["jointed_arm6"]()
    states = [random_state(robot, s) for s in range(6)]
    Q, QD, QDD = (np.array(x) for x in zip(*states))
    tau = robot.rne(Q, QD, QDD, payload=PAYLOAD)
    assert tau.shape == (6, robot.n)
    for row, (q, qd, qdd) in zip(tau, states):
        np.testing.assert_allclose(row, robot.rne(q, qd, qdd, payload=PAYLOAD), rtol=0, atol=1e-12)
