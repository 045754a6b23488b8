"""The continuous in-line cell's model: a belt that never stops along x, robots beside it, parts.

Built in code with MjSpec, as the intermittent line's (cell.build.inline_model), with the
tracking belt (cell.devices.tracking_belt, instance `<transfer>/`) instead of the walking beam.
Each robot carries a sealing nozzle at its flange (`<robot>/t/`). With `transfer.baseline =
"moving"` each robot stands on a rail of its own parallel to the belt (cell.devices.rail, instance
`<robot>_rail/`): the carriage at RAIL_HOME_M of its travel puts the robot's base at its
`base_xyz`, and the travel runs downstream. Parts are free boxes parked in the store until the
loader puts them on the belt; parts carried by a running belt never sleep.
`ContinuousMap` holds every id the plant needs, looked up once after compiling.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from cell.build.assemble import _add_pedestal_robot, device_spec
from cell.build.cellmap import RobotMap, _id, _sensor_adr, _subtree
from cell.build.frames import yaw_quat
from cell.build.inline_model import (LineRobots, add_nozzle, add_part_pool, compile_line,
                                     line_spec, part_ids, world_T_transfer)
from cell.devices import attach_device
from cell.devices.rail import build_rail
from cell.devices.tracking_belt import build_tracking_belt
from cell.scenario import Scenario

# A moving-baseline robot's carriage waits this far along its rail's travel (m, chosen: a little
# room upstream for the blend onto a part, the rest of the travel to ride with it).
RAIL_HOME_M = 0.1
# Parts in the pool beyond those the belt holds at once (chosen: the one being loaded, one leaving).
SPARE_PARTS = 2


def part_pool(scenario: Scenario) -> int:
    """Parts the belt can hold at once, a pitch apart from load to unload, and spares."""
    tf = scenario.transfer
    return int(tf.length_m / tf.pitch_m) + 1 + SPARE_PARTS


def rail_name(robot: str) -> str:
    return f"{robot}_rail"


def rail_start_xy(scenario: Scenario, base_xyz: tuple[float, ...]) -> np.ndarray:
    """Where a moving-baseline robot's rail starts: RAIL_HOME_M upstream of its base."""
    x_dir = world_T_transfer(scenario)[:2, 0]
    return np.asarray(base_xyz[:2], dtype=float) - RAIL_HOME_M * x_dir


def build_continuous_spec(scenario: Scenario) -> mujoco.MjSpec:
    """The whole continuous in-line cell as an MjSpec (not yet compiled)."""
    tf = scenario.transfer
    spec = line_spec(scenario)
    belt = build_tracking_belt(tf.length_m, tf.height_m, float(scenario.part.size_m[1]),
                               tf.speed_mps, tf.sync_sensor_m)
    attach_device(spec, belt, f"{tf.name}/", pos=(*tf.start_xy, 0.0),
                  quat=tuple(yaw_quat(np.radians(tf.yaw_deg))))
    for robot in scenario.robots:
        base = np.array(robot.base_xyz, dtype=float)
        if tf.baseline == "moving":
            rail = build_rail(tf.rail_length_m, float(base[2]))
            attach_device(spec, rail, f"{rail_name(robot.name)}/",
                          pos=(*rail_start_xy(scenario, robot.base_xyz), 0.0),
                          quat=tuple(yaw_quat(np.radians(tf.yaw_deg))))
            carriage = spec.body(f"{rail_name(robot.name)}/carriage")
            attach_device(spec, device_spec(robot.model),
                          f"{robot.name}/", body=carriage, pos=(0.0, 0.0, float(base[2])),
                          quat=tuple(yaw_quat(np.radians(robot.base_yaw_deg - tf.yaw_deg))))
        else:
            _add_pedestal_robot(spec, robot, base)
        add_nozzle(spec, robot)
    add_part_pool(spec, scenario, part_pool(scenario))
    return spec


@dataclass
class BeltMap:
    """Ids of the tracking belt: its belt geom, its bodies and its sync eye site."""
    name: str
    belt_geom: int
    sync_site: int
    bodies: frozenset[int]


@dataclass
class RobotRail:
    """Ids of a moving-baseline robot's rail: joint, servo, sensors, carriage; travel (m)."""
    name: str
    qpos_adr: int
    act: int
    pos_adr: int
    vel_adr: int
    carriage_body: int
    travel_m: tuple[float, float]


@dataclass
class ContinuousMap(LineRobots):
    """Every id of the compiled continuous line by name; `robots` in scenario order (a robot
    on a rail has the rail's joint first)."""
    model: mujoco.MjModel
    robots: list[RobotMap]
    transfer: BeltMap
    rails: list[RobotRail]
    part_bodies: np.ndarray
    part_qpos: np.ndarray
    part_dof: np.ndarray
    part_geoms: np.ndarray
    world_T_transfer: np.ndarray
    nests: tuple = ()               # none: parts are not registered at nests on a belt
    machines: tuple = ()            # none: what the recorder looks for in a cell with machines

    def working_points(self) -> np.ndarray:
        """World points the 3D view opens on: the robots' bases and the belt's two ends."""
        d = mujoco.MjData(self.model)
        mujoco.mj_kinematics(self.model, d)
        roots = [min(r.bodies) for r in self.robots]
        ends = [self.world_T_transfer[:3, 3], self.world_T_transfer[:3, 3]
                + self.world_T_transfer[:3, 0] * 1.0]
        return np.vstack([d.xpos[roots], ends])


def _robot(model: mujoco.MjModel, r: str, rail: str) -> RobotMap:
    J, B, S, A = (mujoco.mjtObj.mjOBJ_JOINT, mujoco.mjtObj.mjOBJ_BODY, mujoco.mjtObj.mjOBJ_SITE,
                  mujoco.mjtObj.mjOBJ_ACTUATOR)
    track = [f"{rail}/track"] if rail else []
    joints = [_id(model, J, n) for n in track + [f"{r}/joint{i}" for i in range(1, 7)]]
    acts = [_id(model, A, n) for n in track + [f"{r}/act{i}" for i in range(1, 7)]]
    root = f"{rail}/carriage" if rail else f"{r}/arm6"
    key = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_KEY, f"{r}/home")
    qadr = model.jnt_qposadr[joints].copy()
    home = np.zeros(len(joints))
    if key >= 0:
        home[len(track):] = model.key_qpos[key][qadr[len(track):]]
    return RobotMap(name=r, qpos=qadr, dof=model.jnt_dofadr[joints].copy(), act=np.array(acts),
                    bodies=_subtree(model, _id(model, B, root)),
                    tcp_site=_id(model, S, f"{r}/t/tcp"),
                    flange_site=_id(model, S, f"{r}/flange"), tools={}, home_q=home)


def compile_continuous(scenario: Scenario) -> ContinuousMap:
    """Compile the continuous line and look up its ids."""
    model = compile_line(build_continuous_spec(scenario), scenario, "the continuous line")
    J, B, A, G, S = (mujoco.mjtObj.mjOBJ_JOINT, mujoco.mjtObj.mjOBJ_BODY,
                     mujoco.mjtObj.mjOBJ_ACTUATOR, mujoco.mjtObj.mjOBJ_GEOM,
                     mujoco.mjtObj.mjOBJ_SITE)
    tf = scenario.transfer
    p = f"{tf.name}/"
    belt = BeltMap(name=tf.name, belt_geom=_id(model, G, p + "belt"),
                   sync_site=_id(model, S, p + "sync_eye"),
                   bodies=_subtree(model, _id(model, B, p + "tracking_belt")))
    moving = tf.baseline == "moving"
    rails = []
    if moving:
        for r in scenario.robots:
            q = rail_name(r.name) + "/"
            joint = _id(model, J, q + "track")
            lo, hi = model.jnt_range[joint]
            rails.append(RobotRail(rail_name(r.name), int(model.jnt_qposadr[joint]),
                                   _id(model, A, q + "track"), _sensor_adr(model, q + "track_pos"),
                                   _sensor_adr(model, q + "track_vel"),
                                   _id(model, B, q + "carriage"), (float(lo), float(hi))))
    robots = [_robot(model, r.name, rail_name(r.name) if moving else "") for r in scenario.robots]
    return ContinuousMap(model=model, robots=robots, transfer=belt, rails=rails,
                         world_T_transfer=world_T_transfer(scenario),
                         **part_ids(model, part_pool(scenario)))
