"""What the robot carries at its flange, from the models and the scenario, and its payload check.

The gripper: every body of the gripper's subtree in the compiled cell (mass, centre of mass and
inertia from its model), lumped into one rigid body in the flange frame (DH frame 6) at the
model's initial finger positions. The part: `part.mass_kg` of the scenario, a solid box or
cylinder of `part.size_m` with its axes along the tool's, centred where the program holds it
(at the TCP for fingers, half its height beyond the TCP for a vacuum cup). The check assumes
the worst load on every move: the gripper with a part at each of its tools (a double gripper
holds a raw and a finished part during the swap).
"""

from __future__ import annotations

import mujoco
import numpy as np

from cell.build.assemble import part_half_extents
from cell.build.cellmap import CellMap, site_pose
from cell.build.program import CUP_PRESS_M, Program
from cell.kinematics.arm6 import load_arm6
from cell.kinematics.arm6_dynamics import arm6_dynamic_robot
from cell.kinematics.payload import Payload, combine
from cell.kinematics.robot_kinds import kind_spec
from cell.scenario import Scenario
from cell.trajectory.payload_check import PayloadCheck


def _subtree(model: mujoco.MjModel, root: int) -> list[int]:
    inside = {root}
    for b in range(root + 1, model.nbody):  # children follow their parents in MuJoCo's order
        if int(model.body_parentid[b]) in inside:
            inside.add(b)
    return sorted(inside)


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


def cell_payload_check(scenario: Scenario, cmap: CellMap, program: Program) -> PayloadCheck:
    """The payload check of the cell's robot: arm6's link dynamics (arm6.xml) with its base in
    the world, the rated torques of models/arm6/dh.toml times `robot.rated_torque_fraction`,
    the gripper and part(s) at the flange, gravity of the compiled model. Another `robot.kind`
    brings its own link dynamics and rated torques (forces) from its dh.toml."""
    if scenario.robot.kind == "arm6":
        robot = arm6_dynamic_robot(base=program.robot.base)
        rated = load_arm6().torque * scenario.robot.rated_torque_fraction
    else:
        robot = program.robot      # its DHLinks carry the masses of models/<kind>/dh.toml
        rated = kind_spec(scenario.robot.kind).torque * scenario.robot.rated_torque_fraction
    return PayloadCheck(robot, rated, cell_payload(scenario, cmap, program),
                        gravity=np.array(cmap.model.opt.gravity))
