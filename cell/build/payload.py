"""What the robot carries at its flange, from the models and the scenario, and its payload check.

The arm: each link's mass, centre of mass and inertia from the compiled cell (the bodies joint i
moves, gripper excluded), put into DH frame i at the home pose, so the check uses the masses
MuJoCo simulates, for whichever robot the cell has. The gripper: every body of the gripper's
subtree in the compiled cell (mass, centre of mass and inertia from its model), lumped into one
rigid body in the flange frame (DH frame n) at the model's initial finger positions. The part:
`part.mass_kg` of the scenario, a solid box or cylinder of `part.size_m` with its axes along the
tool's, centred where the program holds it (at the TCP for fingers, half its height beyond the
TCP for a vacuum cup). The check assumes the worst load on every move: the gripper with a part
at each of its tools (a double gripper holds a raw and a finished part during the swap).
"""

from __future__ import annotations

import dataclasses

import mujoco
import numpy as np
from numpy.typing import ArrayLike

from cell.build.assemble import part_half_extents
from cell.build.cellmap import CellMap, site_pose
from cell.build.program import CUP_PRESS_M, Program
from cell.kinematics.dh import DHRobot
from cell.kinematics.payload import Payload, combine
from cell.scenario import Scenario
from cell.trajectory.payload_check import PayloadCheck


def _subtree(model: mujoco.MjModel, root: int) -> list[int]:
    inside = {root}
    for b in range(root + 1, model.nbody):  # children follow their parents in MuJoCo's order
        if int(model.body_parentid[b]) in inside:
            inside.add(b)
    return sorted(inside)


def _world_inertial(model: mujoco.MjModel, data: mujoco.MjData, b: int) -> Payload:
    """Body b's mass, centre of mass and inertia in world coordinates (as a Payload record)."""
    R = data.ximat[b].reshape(3, 3)
    return Payload(float(model.body_mass[b]), tuple(data.xipos[b]), R @ np.diag(model.body_inertia[b]) @ R.T)


def robot_link_dynamics(cmap: CellMap, robot: DHRobot, q: ArrayLike) -> DHRobot:
    """`robot` (the cell's DHRobot, base in the world) with each link's m, r, I taken from the
    compiled cell: every robot body is lumped into the link of the nearest joint at or above it
    (bodies above the first joint, the fixed base, carry no joint load), the gripper left out;
    world quantities at joints q become DH frame i's by the DHRobot's own forward kinematics."""
    model = cmap.model
    data = mujoco.MjData(model)
    data.qpos[np.asarray(cmap.robot_qpos)] = q
    mujoco.mj_kinematics(model, data)
    qadr = [int(a) for a in np.asarray(cmap.robot_qpos)]
    joint_body = {int(model.jnt_bodyid[j]): qadr.index(int(model.jnt_qposadr[j]))
                  for j in range(model.njnt) if int(model.jnt_qposadr[j]) in qadr}
    gripper = set(_subtree(model, next(iter(cmap.tools.values())).palm_body))
    per_link: list[list[Payload]] = [[] for _ in robot.links]
    for b in sorted(cmap.robot_bodies):
        if b in gripper:
            continue
        a = b
        while a not in joint_body and a != 0:
            a = int(model.body_parentid[a])
        if a in joint_body:
            per_link[joint_body[a]].append(_world_inertial(model, data, b))
    frames = robot.fk_all(np.asarray(q, dtype=float))
    links = []
    for i, (link, bodies) in enumerate(zip(robot.links, per_link)):
        lump = combine(bodies)
        R, o = frames[i + 1][:3, :3], frames[i + 1][:3, 3]
        links.append(dataclasses.replace(link, m=lump.mass_kg, r=tuple(R.T @ (lump.com - o)),
                                         I=R.T @ lump.inertia_mat @ R))
    return DHRobot(links, robot.base, robot.tool, robot.qlim, robot.name)


def gripper_payload(cmap: CellMap) -> Payload:
    """The gripper's bodies as one rigid body, centre of mass and inertia in the flange frame."""
    model = cmap.model
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    flange_T_world = np.linalg.inv(site_pose(data, cmap.flange_site))
    R_fw, p_fw = flange_T_world[:3, :3], flange_T_world[:3, 3]
    palm = next(iter(cmap.tools.values())).palm_body
    bodies = []
    for b in _subtree(model, palm):
        R = R_fw @ data.ximat[b].reshape(3, 3)
        inertia = R @ np.diag(model.body_inertia[b]) @ R.T
        bodies.append(Payload(float(model.body_mass[b]), tuple(R_fw @ data.xipos[b] + p_fw), inertia))
    return combine(bodies)


def part_inertia(scenario: Scenario) -> np.ndarray:
    """Inertia (kg m^2) of the part about its centre, part axes: a solid box or cylinder (axis z)."""
    m = scenario.part.mass_kg
    hx, hy, hz = part_half_extents(scenario)
    if scenario.part.shape == "box":
        return np.diag(m / 3.0 * np.array([hy**2 + hz**2, hx**2 + hz**2, hx**2 + hy**2]))
    r, h = hx, 2.0 * hz
    across = m * (3.0 * r**2 + h**2) / 12.0
    return np.diag([across, across, m * r**2 / 2.0])


def cell_payload(scenario: Scenario, cmap: CellMap, program: Program) -> Payload:
    """Gripper plus one part at each tool, in the flange frame."""
    half = part_half_extents(scenario)
    grip_z = half[2] - CUP_PRESS_M if scenario.gripper.kind == "vacuum" else 0.0
    parts = []
    for flange_T_tcp in program.tools.values():
        R = flange_T_tcp[:3, :3]
        centre = flange_T_tcp[:3, :3] @ np.array([0.0, 0.0, grip_z]) + flange_T_tcp[:3, 3]
        parts.append(Payload(scenario.part.mass_kg, tuple(centre), R @ part_inertia(scenario) @ R.T))
    return combine([gripper_payload(cmap), *parts])


def cell_payload_check(scenario: Scenario, cmap: CellMap, program: Program,
                       rated_torque_nm: ArrayLike) -> PayloadCheck:
    """The payload check of the cell's robot: its link dynamics from the compiled cell, the
    rated torques (the robot model's dh.toml `torque_nm`) times `robot.rated_torque_fraction`,
    the gripper and part(s) at the flange, gravity of the compiled model."""
    robot = robot_link_dynamics(cmap, program.robot, program.points["home"])
    rated = np.asarray(rated_torque_nm, dtype=float) * scenario.robot.rated_torque_fraction
    return PayloadCheck(robot, rated, cell_payload(scenario, cmap, program),
                        gravity=np.array(cmap.model.opt.gravity))
