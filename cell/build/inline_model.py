"""The in-line cell's model: a transfer along x, the robots beside it, a pool of parts; its ids.

Built in code with MjSpec: the floor, the transfer (its kind's model, cell.build.inline_transfers:
the walking beam, instance `<transfer>/`), each robot on its pedestal (`<robot>/`) with a sealing
nozzle at its flange (`<robot>/t/`, cell.devices.nozzle), and a pool of free box parts parked in
the store outside the line (no sleeping islands: the beam lifts resting parts every cycle).
`InlineMap` holds every id the plant needs by name, looked up once after compiling, and each
nest's pose in the world (the part frame of a part registered there: its centre on the rests,
x along the transfer).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np

from cell.build.assemble import (PEDESTAL_HALF_XY_M, RAW_RGBA, _add_pedestal_robot,
                                 park_position, part_half_extents, polygons_overlap)
from cell.build.cellmap import RobotMap, _id, _subtree
from cell.build.frames import rot_z
from cell.build.inline_transfers import transfer_model
from cell.devices.nozzle import build_nozzle
from cell.errors import ModelError, ScenarioError
from cell.scenario import RobotSpec, Scenario
from cell.scenario.inline_check import nest_count

# Parts in the pool beyond one per nest: the one being loaded and one leaving (chosen).
SPARE_PARTS = 2
# The transfer's footprint reaches this far past the load and unload nests' parts, m (the
# rails' overrun, cell.devices.walking_beam).
TRANSFER_OVERRUN_M = 0.05


def part_pool(scenario: Scenario) -> int:
    """Parts the line can hold at once: one per nest, and spares."""
    tf = scenario.transfer
    return nest_count(tf.length_m, tf.pitch_m) + SPARE_PARTS


def world_T_transfer(scenario: Scenario) -> np.ndarray:
    """The transfer's frame in the world: origin at nest 0 on the floor, x along the transfer."""
    tf = scenario.transfer
    T = np.eye(4)
    T[:3, :3] = rot_z(np.radians(tf.yaw_deg))
    T[:2, 3] = tf.start_xy
    return T


def nest_poses(scenario: Scenario) -> list[np.ndarray]:
    """world_T_part of a part registered at each nest: its centre above the rests."""
    tf = scenario.transfer
    half = part_half_extents(scenario)
    base = world_T_transfer(scenario)
    out = []
    for k in range(nest_count(tf.length_m, tf.pitch_m)):
        local = np.eye(4)
        local[:3, 3] = (k * tf.pitch_m, 0.0, tf.height_m + half[2])
        out.append(base @ local)
    return out


def check_inline_layout(scenario: Scenario) -> None:
    """ScenarioError naming the key when a robot's pedestal stands on the transfer (the band of
    the part's width along it) or on another's."""
    file = scenario.source or scenario.name
    part, tf = scenario.part, scenario.transfer
    half_x, half_y = part.size_m[0] / 2 + TRANSFER_OVERRUN_M, part.size_m[1] / 2
    band = np.array([[-half_x, -half_y], [tf.length_m + half_x, -half_y],
                     [tf.length_m + half_x, half_y], [-half_x, half_y]])
    T = world_T_transfer(scenario)
    band = band @ T[:2, :2].T + T[:2, 3]
    h = PEDESTAL_HALF_XY_M
    square = np.array([[-h, -h], [h, -h], [h, h], [-h, h]])
    placed: list[tuple[str, np.ndarray]] = [(f"transfer {tf.name}", band)]
    for k, rb in enumerate(scenario.robots):
        mine = square + np.asarray(rb.base_xyz[:2], dtype=float)
        for what, theirs in placed:
            if polygons_overlap(mine, theirs):
                raise ScenarioError(f"{file}: robots[{k}].base_xyz: robot {rb.name}'s pedestal at "
                                    f"{list(rb.base_xyz)} overlaps {what} on the floor; expected "
                                    "the footprints apart")
        placed.append((f"robot {rb.name}'s pedestal", mine))


def line_spec(scenario: Scenario) -> mujoco.MjSpec:
    """An empty in-line cell: options, the floor and the light (every transfer kind's start)."""
    spec = mujoco.MjSpec()
    spec.modelname = scenario.name
    spec.option.timestep = scenario.run.physics_dt_s
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.visual.global_.offwidth = 640
    spec.visual.global_.offheight = 480
    spec.worldbody.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0, 0, 0.05],
                            rgba=[0.55, 0.57, 0.6, 1])
    spec.worldbody.add_light(name="sun", pos=[0, 0, 4], dir=[0, 0, -1],
                             type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL)
    return spec


def add_nozzle(spec: mujoco.MjSpec, robot: RobotSpec) -> None:
    """The sealing nozzle (`<robot>/t/`) on a robot's flange; ModelError without a flange."""
    flange = spec.site(f"{robot.name}/flange")
    if flange is None:
        raise ModelError(f"models/{robot.model}: the robot has no 'flange' site")
    spec.attach(build_nozzle(), prefix=f"{robot.name}/t/", site=flange)


def add_pedestal_robots(spec: mujoco.MjSpec, scenario: Scenario) -> None:
    """Each robot on its pedestal at its `base_xyz`, a nozzle on its flange."""
    for robot in scenario.robots:
        _add_pedestal_robot(spec, robot, np.array(robot.base_xyz, dtype=float))
        add_nozzle(spec, robot)


def add_part_pool(spec: mujoco.MjSpec, scenario: Scenario, pool: int) -> None:
    """`pool` free box parts `part<i>` parked in the store, raw."""
    half = part_half_extents(scenario)
    part = scenario.part
    for i in range(pool):
        body = spec.worldbody.add_body(name=f"part{i}", pos=park_position(i, half[2]).tolist())
        body.add_freejoint(name=f"part{i}")
        geom = body.add_geom(name=f"part{i}", type=mujoco.mjtGeom.mjGEOM_BOX, size=half.tolist())
        geom.mass = part.mass_kg
        geom.friction = [part.friction, 0.005, 0.0001]
        geom.rgba = RAW_RGBA
        geom.condim = 4


def part_ids(model: mujoco.MjModel, pool: int) -> dict[str, np.ndarray]:
    """The pool's `part_bodies`, `part_qpos`, `part_dof` and `part_geoms`, by part index."""
    J, B, G = mujoco.mjtObj.mjOBJ_JOINT, mujoco.mjtObj.mjOBJ_BODY, mujoco.mjtObj.mjOBJ_GEOM
    joints = [_id(model, J, f"part{i}") for i in range(pool)]
    return {"part_bodies": np.array([_id(model, B, f"part{i}") for i in range(pool)]),
            "part_qpos": model.jnt_qposadr[joints].copy(),
            "part_dof": model.jnt_dofadr[joints].copy(),
            "part_geoms": np.array([_id(model, G, f"part{i}") for i in range(pool)])}


class LineRobots:
    """The robots' joints of a line's map, one robot after the other (`robots`: RobotMap)."""
    robots: list[Any]

    @property
    def robot_qpos(self) -> np.ndarray:
        return np.concatenate([r.qpos for r in self.robots])

    @property
    def robot_act(self) -> np.ndarray:
        return np.concatenate([r.act for r in self.robots])


def build_inline_spec(scenario: Scenario) -> mujoco.MjSpec:
    """The whole in-line cell as an MjSpec (not yet compiled)."""
    check_inline_layout(scenario)
    spec = line_spec(scenario)
    add_transfer, _ = transfer_model(scenario)
    add_transfer(spec, scenario)
    add_pedestal_robots(spec, scenario)
    add_part_pool(spec, scenario, part_pool(scenario))
    return spec


@dataclass
class InlineMap(LineRobots):
    """Every id of the compiled in-line cell by name; `robots` in scenario order."""
    model: mujoco.MjModel
    robots: list[RobotMap]
    transfer: Any                   # the transfer kind's ids (cell.build.inline_transfers)
    part_bodies: np.ndarray
    part_qpos: np.ndarray
    part_dof: np.ndarray
    part_geoms: np.ndarray
    nests: list[np.ndarray]         # world_T_part at each nest
    machines: tuple = ()            # none: what the recorder looks for in a cell with machines

    def working_points(self) -> np.ndarray:
        """World points the 3D view opens on: the robots' bases and every nest."""
        d = mujoco.MjData(self.model)
        mujoco.mj_kinematics(self.model, d)
        roots = [min(r.bodies) for r in self.robots]
        return np.vstack([d.xpos[roots], [T[:3, 3] for T in self.nests]])


def _robot(model: mujoco.MjModel, r: str) -> RobotMap:
    J, B, S, A = (mujoco.mjtObj.mjOBJ_JOINT, mujoco.mjtObj.mjOBJ_BODY, mujoco.mjtObj.mjOBJ_SITE,
                  mujoco.mjtObj.mjOBJ_ACTUATOR)
    joints = [_id(model, J, f"{r}/joint{i}") for i in range(1, 7)]
    key = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_KEY, f"{r}/home")
    qadr = model.jnt_qposadr[joints].copy()
    return RobotMap(name=r, qpos=qadr, dof=model.jnt_dofadr[joints].copy(),
                    act=np.array([_id(model, A, f"{r}/act{i}") for i in range(1, 7)]),
                    bodies=_subtree(model, _id(model, B, f"{r}/arm6")),
                    tcp_site=_id(model, S, f"{r}/t/tcp"),
                    flange_site=_id(model, S, f"{r}/flange"), tools={},
                    home_q=(model.key_qpos[key][qadr].copy() if key >= 0 else np.zeros(6)))


def compile_line(spec: mujoco.MjSpec, scenario: Scenario, what: str) -> mujoco.MjModel:
    """`spec` compiled; ModelError naming the scenario and `what` when MuJoCo refuses it."""
    try:
        return spec.compile()
    except ValueError as exc:
        raise ModelError(f"{scenario.source or scenario.name}: {what}'s model does "
                         f"not compile: {exc}") from None


def compile_inline(scenario: Scenario) -> InlineMap:
    """Compile the in-line cell and look up its ids."""
    model = compile_line(build_inline_spec(scenario), scenario, "the in-line cell")
    _, transfer_map = transfer_model(scenario)
    transfer = transfer_map(model, scenario)
    return InlineMap(model=model, robots=[_robot(model, r.name) for r in scenario.robots],
                     transfer=transfer, nests=nest_poses(scenario),
                     **part_ids(model, part_pool(scenario)))
