"""A MuJoCo model of any DHRobot, built from its DH table: `dh_spec(robot)` and `dh_model(robot)`.

The bodies follow models/arm6/arm6.xml: a fixed body `base` at world_T_frame0, then body
`link<i>` carrying `joint<i>` (hinge for a revolute joint, slide for a prismatic one) about its
local z at its origin, so link<i>'s frame is DH frame i-1 turned by Rz(q_i) (or moved by Tz(q_i))
and qpos[i-1] is the DH variable q_i. Body link<i+1> sits in link<i> at A_i(0) = Rz(offset_i)
Tz(d_i) Tx(a_i) Rx(alpha_i); the `flange` site sits in link<n> at A_n(0) (DH frame n) and the
`tcp` site at A_n(0) @ tool. Joint i moves DH frame i rigidly with body link<i>, so link i's
dynamic parameters (m, r, I in DH frame i) go into link<i> as an inertial at A_i(0) r with the
inertia turned by the rotation R of A_i(0): R I R^T. A payload (optional) is a body `payload`
welded at the tool. The model has no actuators, armature, damping, friction or gravity
compensation: qfrc_inverse is the rigid-body inverse dynamics of the DH table.
"""

from __future__ import annotations

import mujoco
import numpy as np
from numpy.typing import NDArray

from cell.kinematics.dh import DHLink, DHRobot
from cell.kinematics.payload import Payload

# MuJoCo refuses a moving body whose mass or inertia is below mjMINVAL ("mass and inertia of
# moving bodies must be larger than mjMINVAL"); massless DH links (kinematic tables) are given
# these floors by the compiler's boundmass / boundinertia. Their effect on joint torques is
# below 1e-8 N m for links within 10 m of their axes and accelerations under 1e3 rad/s^2.
BOUND_MASS_KG = 1e-12
BOUND_INERTIA_KGM2 = 1e-12
GRAVITY_MPS2 = (0.0, 0.0, -9.81)


def _pos_quat(T: NDArray[np.float64]) -> tuple[list[float], list[float]]:
    quat = np.empty(4)
    mujoco.mju_mat2Quat(quat, np.ascontiguousarray(T[:3, :3]).ravel())
    return T[:3, 3].tolist(), quat.tolist()


def _full_inertia(I: NDArray[np.float64]) -> list[float]:  # noqa: E741
    """MuJoCo's fullinertia order: Ixx, Iyy, Izz, Ixy, Ixz, Iyz."""
    return [I[0, 0], I[1, 1], I[2, 2], I[0, 1], I[0, 2], I[1, 2]]


def _set_inertial(body: mujoco.MjsBody, T: NDArray[np.float64], mass: float, com: NDArray[np.float64],
                  inertia: NDArray[np.float64]) -> None:
    """Inertial of a rigid body given in frame T of `body` (com and inertia in T's axes)."""
    R = T[:3, :3]
    body.explicitinertial = True
    body.mass = mass
    body.ipos = (T[:3, :3] @ com + T[:3, 3]).tolist()
    body.iquat = [1.0, 0.0, 0.0, 0.0]
    body.fullinertia = _full_inertia(R @ inertia @ R.T)


def dh_spec(robot: DHRobot, *, name: str | None = None, payload: Payload | None = None) -> mujoco.MjSpec:
    """An MjSpec of `robot` (bodies base, link1..n; joints joint1..n; sites flange, tcp).

    Joint ranges come from robot.qlim (unlimited without it); gravity is GRAVITY_MPS2 in the
    world frame; `payload` (COM and inertia in the tool frame) becomes the body `payload`.
    """
    spec = mujoco.MjSpec()
    spec.modelname = name if name is not None else robot.name
    spec.compiler.degree = False
    spec.compiler.boundmass = BOUND_MASS_KG
    spec.compiler.boundinertia = BOUND_INERTIA_KGM2
    spec.option.gravity = list(GRAVITY_MPS2)
    pos, quat = _pos_quat(robot.base)
    parent = spec.worldbody.add_body(name="base", pos=pos, quat=quat)
    A0 = robot.link_transforms(np.zeros(robot.n))
    T_parent = np.eye(4)  # placement of link<i> in its parent body
    for i, link in enumerate(robot.links):
        pos, quat = _pos_quat(T_parent)
        body = parent.add_body(name=f"link{i + 1}", pos=pos, quat=quat)
        jtype = mujoco.mjtJoint.mjJNT_SLIDE if link.prismatic else mujoco.mjtJoint.mjJNT_HINGE
        joint = body.add_joint(name=f"joint{i + 1}", type=jtype, axis=[0.0, 0.0, 1.0], pos=[0.0, 0.0, 0.0])
        if robot.qlim is not None:
            joint.limited = mujoco.mjtLimited.mjLIMITED_TRUE
            joint.range = robot.qlim[i].tolist()
        _add_link_inertial(body, A0[i], link)
        parent, T_parent = body, A0[i]
    pos, quat = _pos_quat(T_parent)
    parent.add_site(name="flange", pos=pos, quat=quat)
    T_tcp = T_parent @ robot.tool
    pos, quat = _pos_quat(T_tcp)
    parent.add_site(name="tcp", pos=pos, quat=quat)
    if payload is not None and payload.mass_kg > 0.0:
        load = parent.add_body(name="payload", pos=pos, quat=quat)
        _set_inertial(load, np.eye(4), payload.mass_kg, payload.com, payload.inertia_mat)
    return spec


def _add_link_inertial(body: mujoco.MjsBody, A0: NDArray[np.float64], link: DHLink) -> None:
    """Link i's dynamic parameters (DH frame i = A_i(0) in body link<i>) on body link<i>."""
    if link.has_mass:
        _set_inertial(body, A0, link.m, link.r_vec, link.I_mat)
    else:
        body.explicitinertial = True
        body.mass = 0.0
        body.ipos = [0.0, 0.0, 0.0]
        body.fullinertia = [0.0] * 6


def dh_model(robot: DHRobot, *, name: str | None = None, payload: Payload | None = None) -> mujoco.MjModel:
    """dh_spec(robot, ...) compiled."""
    return dh_spec(robot, name=name, payload=payload).compile()
