"""Compile the cell and look up, once, every id the plant needs by name.

The `CellMap` is the only place that knows MuJoCo names; the plant indexes MjData arrays with the
ids and addresses it holds (cached views keep the per-scan cost low).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import mujoco
import numpy as np

from cell.build.frames import mat_to_quat, quat_to_mat
from cell.build.assemble import GRIPPERS, ToolNames, build_spec, part_pool_size
from cell.errors import ModelError
from cell.scenario import Scenario


@dataclass
class ToolMap:
    """Ids of one gripper (gA or gB) in the compiled model."""
    name: str
    tcp_site: int
    actuator: int
    sensor_adr: tuple[int, ...]
    position_adr: int | None
    vacuum: bool
    palm_body: int
    welds: np.ndarray              # eq id of the weld to part i, for each pool part
    ctrl_open: float
    ctrl_closed: float
    pad_geoms: frozenset[int]


@dataclass
class MachineMap:
    """Ids of one machining centre in the compiled model."""
    name: str
    door_act: int
    door_pos_adr: int
    door_range: tuple[float, float]
    clamp_act: int
    clamp_pos_adr: int
    clamp_range: tuple[float, float]
    spindle_act: int
    spindle_vel_adr: int
    fixture_touch_adr: int
    fixture_site: int
    approach_site: int
    lamp_geom: int
    bodies: frozenset[int]


@dataclass(frozen=True)
class RobotMap:
    """Ids of one robot and its gripper in the compiled model."""
    name: str
    qpos: np.ndarray
    dof: np.ndarray
    act: np.ndarray
    bodies: frozenset[int]
    tcp_site: int
    flange_site: int
    tools: dict[str, ToolMap]
    home_q: np.ndarray


@dataclass(frozen=True)
class RailMap:
    """Ids of one floor track: its slide joint, servo, sensors and carriage (cell.devices.rail)."""
    name: str
    qpos_adr: int
    act: int
    pos_adr: int
    vel_adr: int
    carriage_body: int
    travel_m: tuple[float, float]


@dataclass(frozen=True)
class PalletMap:
    """Ids of one output pallet: its slot sites, row-major."""
    name: str
    slot_sites: np.ndarray


@dataclass
class CellMap:
    """Ids by name for the compiled cell.

    `robots` holds every robot in scenario order (`RobotMap`); `robot_qpos`, `robot_dof`,
    `robot_act` and `home_q` are all robots' joints one after the other (what the plant reads,
    commands and resets), `robot_bodies` the bodies of them all. `tcp_site`, `flange_site` and
    `tools` are the first robot's: code for one robot takes `view(robot)`, the cell as that
    robot sees it. `machines` holds every machining centre in scenario order (`MachineMap`),
    `machine_bodies` the bodies of them all; `pallets` every pallet, `slot_sites` all their slots
    one pallet after the other.
    """
    model: mujoco.MjModel
    robot_qpos: np.ndarray
    robot_dof: np.ndarray
    robot_act: np.ndarray
    robot_bodies: frozenset[int]
    tcp_site: int
    flange_site: int
    tools: dict[str, ToolMap]
    belt_geom: int
    eye_adr: int
    pick_site: int
    infeed_site: int
    slot_sites: np.ndarray
    part_bodies: np.ndarray
    part_geoms: np.ndarray
    part_qpos: np.ndarray
    part_dof: np.ndarray
    machine_bodies: frozenset[int]
    conveyor_bodies: frozenset[int]
    machines: tuple[MachineMap, ...] = ()
    home_q: np.ndarray = field(default_factory=lambda: np.zeros(6))
    robots: tuple[RobotMap, ...] = ()
    pallets: tuple[PalletMap, ...] = ()
    rails: tuple[RailMap, ...] = ()   # the floor track of a mobile cell (its joint is the robot's first)

    def robot(self, name: str) -> RobotMap:
        """The robot called `name`."""
        for rm in self.robots:
            if rm.name == name:
                return rm
        raise ModelError(f"the cell model has no robot named '{name}'")

    def view(self, robot: str, machines: tuple[str, ...] | None = None,
             pallet: str | None = None) -> "CellMap":
        """The cell as robot `robot` sees it: its joints, bodies, sites and tools in the robot
        fields, the machines it serves and its pallet's slots (all of them when not given)."""
        rm = self.robot(robot)
        mcs = self.machines if machines is None else tuple(
            mm for mm in self.machines if mm.name in machines)
        pals = self.pallets if pallet is None else tuple(
            pm for pm in self.pallets if pm.name == pallet)
        return dataclasses.replace(
            self, robot_qpos=rm.qpos, robot_dof=rm.dof, robot_act=rm.act,
            robot_bodies=rm.bodies, tcp_site=rm.tcp_site, flange_site=rm.flange_site,
            tools=rm.tools, home_q=rm.home_q, robots=(rm,), machines=mcs,
            machine_bodies=frozenset().union(*(mm.bodies for mm in mcs)), pallets=pals,
            slot_sites=np.concatenate([pm.slot_sites for pm in pals]).astype(int))


def _id(model: mujoco.MjModel, objtype: mujoco.mjtObj, name: str) -> int:
    i = mujoco.mj_name2id(model, objtype, name)
    if i < 0:
        kind = str(objtype).split("_")[-1].lower()
        raise ModelError(f"the cell model has no {kind} named '{name}'")
    return i


def _sensor_adr(model: mujoco.MjModel, name: str) -> int:
    return int(model.sensor_adr[_id(model, mujoco.mjtObj.mjOBJ_SENSOR, name)])


def _subtree(model: mujoco.MjModel, root: int) -> frozenset[int]:
    out = {root}
    for b in range(model.nbody):
        p = b
        while p > 0:
            if p == root:
                out.add(b)
                break
            p = model.body_parentid[p]
    return frozenset(out)


def compile_cell(scenario: Scenario) -> CellMap:
    """Build and compile the cell of `scenario`; raise ModelError with the cause on failure."""
    spec = build_spec(scenario)
    model = _compile(spec, scenario)
    # The arm's `tcp` site moves to gripper A's tool centre point (flange_T_tcp of the gripper).
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    _, tool_names = GRIPPERS[scenario.gripper.kind]
    for robot in scenario.all_robots:
        r = robot.name
        flange = _id(model, mujoco.mjtObj.mjOBJ_SITE, f"{r}/flange")
        tool = _id(model, mujoco.mjtObj.mjOBJ_SITE, f"{r}/g/{tool_names['gA'].tcp}")
        flange_T_tcp = relative_pose(data, flange, tool)
        site = spec.site(f"{r}/tcp")
        body_T_flange = np.eye(4)
        body_T_flange[:3, :3] = quat_to_mat(model.site_quat[flange])
        body_T_flange[:3, 3] = model.site_pos[flange]
        body_T_tcp = body_T_flange @ flange_T_tcp
        site.pos = body_T_tcp[:3, 3].tolist()
        site.quat = mat_to_quat(body_T_tcp[:3, :3]).tolist()
    return map_cell(_compile(spec, scenario), scenario)


def _compile(spec: mujoco.MjSpec, scenario: Scenario) -> mujoco.MjModel:
    try:
        return spec.compile()
    except ValueError as exc:
        raise ModelError(f"the cell of {scenario.source or scenario.name} does not compile: {exc}") from None


def site_pose(data: mujoco.MjData, site: int) -> np.ndarray:
    """world_T_site (4x4) from MjData after kinematics."""
    T = np.eye(4)
    T[:3, :3] = data.site_xmat[site].reshape(3, 3)
    T[:3, 3] = data.site_xpos[site]
    return T


def relative_pose(data: mujoco.MjData, a: int, b: int) -> np.ndarray:
    """a_T_b for two sites."""
    return np.linalg.inv(site_pose(data, a)) @ site_pose(data, b)


def map_cell(model: mujoco.MjModel, scenario: Scenario) -> CellMap:
    """Look up every id of `model` that the plant uses."""
    J, B, S, G = (mujoco.mjtObj.mjOBJ_JOINT, mujoco.mjtObj.mjOBJ_BODY, mujoco.mjtObj.mjOBJ_SITE,
                  mujoco.mjtObj.mjOBJ_GEOM)
    cv = scenario.conveyor.name
    n_parts = part_pool_size(scenario)
    part_bodies = np.array([_id(model, B, f"part{i}") for i in range(n_parts)])
    part_joints = [_id(model, J, f"part{i}") for i in range(n_parts)]
    robots = tuple(_robot_map(model, rb.name, rb.kind, scenario.gripper.kind, n_parts, rb.rail)
                   for rb in scenario.all_robots)
    rails = (_rail_map(model, scenario.rail.name),) if scenario.mobile else ()
    machines = tuple(_machine_map(model, mc.name) for mc in scenario.all_machines)
    pallets = tuple(PalletMap(p.name, np.array([_id(model, S, f"{p.name}/slot{k}")
                                                for k in range(p.rows * p.cols)]))
                    for p in scenario.all_pallets)
    first = robots[0]
    return CellMap(
        model=model,
        robot_qpos=np.concatenate([rm.qpos for rm in robots]),
        robot_dof=np.concatenate([rm.dof for rm in robots]),
        robot_act=np.concatenate([rm.act for rm in robots]),
        robot_bodies=frozenset().union(*(rm.bodies for rm in robots)),
        tcp_site=first.tcp_site,
        flange_site=first.flange_site,
        tools=first.tools,
        belt_geom=_id(model, G, f"{cv}/belt"),
        eye_adr=_sensor_adr(model, f"{cv}/part_present"),
        pick_site=_id(model, S, f"{cv}/pick"),
        infeed_site=_id(model, S, f"{cv}/infeed"),
        slot_sites=np.concatenate([pm.slot_sites for pm in pallets]),
        part_bodies=part_bodies,
        part_geoms=np.array([_id(model, G, f"part{i}") for i in range(n_parts)]),
        part_qpos=model.jnt_qposadr[part_joints].copy(),
        part_dof=model.jnt_dofadr[part_joints].copy(),
        machine_bodies=frozenset().union(*(mc.bodies for mc in machines)),
        conveyor_bodies=_subtree(model, _id(model, B, f"{cv}/conveyor")),
        machines=machines,
        home_q=np.concatenate([rm.home_q for rm in robots]),
        robots=robots,
        pallets=pallets,
        rails=rails,
    )


def _rail_map(model: mujoco.MjModel, rail: str) -> RailMap:
    """The ids of floor track `rail` (its model's names under `<rail>/`)."""
    J, B, A = mujoco.mjtObj.mjOBJ_JOINT, mujoco.mjtObj.mjOBJ_BODY, mujoco.mjtObj.mjOBJ_ACTUATOR
    joint = _id(model, J, f"{rail}/track")
    lo, hi = model.jnt_range[joint]
    return RailMap(name=rail, qpos_adr=int(model.jnt_qposadr[joint]),
                   act=_id(model, A, f"{rail}/track"),
                   pos_adr=_sensor_adr(model, f"{rail}/track_pos"),
                   vel_adr=_sensor_adr(model, f"{rail}/track_vel"),
                   carriage_body=_id(model, B, f"{rail}/carriage"), travel_m=(float(lo), float(hi)))


def _robot_map(model: mujoco.MjModel, r: str, kind: str, gripper: str, n_parts: int,
               rail: str = "") -> RobotMap:
    """The ids of robot `r` (its model's names under `<r>/`) and of its gripper (`<r>/g/`).

    A robot on floor track `rail` has the track as its first joint (the seventh axis, its
    servo the first actuator) and the carriage with everything on it as its bodies."""
    J, B, S, A = (mujoco.mjtObj.mjOBJ_JOINT, mujoco.mjtObj.mjOBJ_BODY, mujoco.mjtObj.mjOBJ_SITE,
                  mujoco.mjtObj.mjOBJ_ACTUATOR)
    track = [f"{rail}/track"] if rail else []
    joints = [_id(model, J, name) for name in track + [f"{r}/joint{i}" for i in range(1, 7)]]
    _, tool_names = GRIPPERS[gripper]
    palm = _id(model, B, f"{r}/g/gripper")
    gripper_bodies = _subtree(model, palm)
    tools = {tool: _tool_map(model, r, tool, names, palm, n_parts, gripper_bodies)
             for tool, names in tool_names.items()}
    key = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_KEY, f"{r}/home")
    qadr = model.jnt_qposadr[joints].copy()
    root = f"{rail}/carriage" if rail else f"{r}/{kind}"
    return RobotMap(
        name=r, qpos=qadr, dof=model.jnt_dofadr[joints].copy(),
        act=np.array([_id(model, A, name)
                      for name in track + [f"{r}/act{i}" for i in range(1, 7)]]),
        bodies=_subtree(model, _id(model, B, root)),
        tcp_site=_id(model, S, f"{r}/tcp"), flange_site=_id(model, S, f"{r}/flange"),
        tools=tools, home_q=(model.key_qpos[key][qadr].copy() if key >= 0 else np.zeros(len(joints))))


def _machine_map(model: mujoco.MjModel, mc: str) -> MachineMap:
    """The ids of machining centre `mc` (its model's names under the prefix `<mc>/`)."""
    J, B, S, A, G = (mujoco.mjtObj.mjOBJ_JOINT, mujoco.mjtObj.mjOBJ_BODY, mujoco.mjtObj.mjOBJ_SITE,
                     mujoco.mjtObj.mjOBJ_ACTUATOR, mujoco.mjtObj.mjOBJ_GEOM)
    door_j = _id(model, J, f"{mc}/door")
    clamp_j = _id(model, J, f"{mc}/clamp")
    return MachineMap(
        name=mc,
        door_act=_id(model, A, f"{mc}/door"),
        door_pos_adr=_sensor_adr(model, f"{mc}/door_pos"),
        door_range=tuple(model.jnt_range[door_j]),
        clamp_act=_id(model, A, f"{mc}/clamp"),
        clamp_pos_adr=_sensor_adr(model, f"{mc}/clamp_pos"),
        clamp_range=tuple(model.jnt_range[clamp_j]),
        spindle_act=_id(model, A, f"{mc}/spindle"),
        spindle_vel_adr=_sensor_adr(model, f"{mc}/spindle_vel"),
        fixture_touch_adr=_sensor_adr(model, f"{mc}/part_present"),
        fixture_site=_id(model, S, f"{mc}/fixture"),
        approach_site=_id(model, S, f"{mc}/approach"),
        lamp_geom=_id(model, G, f"{mc}/lamp"),
        bodies=_subtree(model, _id(model, B, f"{mc}/machining_centre")),
    )


def _tool_map(model, r: str, tool: str, names: ToolNames, palm: int, n_parts: int,
              gripper_bodies: frozenset[int]) -> ToolMap:
    S, A, EQ = mujoco.mjtObj.mjOBJ_SITE, mujoco.mjtObj.mjOBJ_ACTUATOR, mujoco.mjtObj.mjOBJ_EQUALITY
    act = _id(model, A, f"{r}/g/{names.actuator}")
    lo, hi = model.actuator_ctrlrange[act]
    sensors = tuple(_sensor_adr(model, f"{r}/g/{s}") for s in names.sensors)
    pad_geoms = set()
    for s in names.sensors:
        site = model.sensor_objid[_id(model, mujoco.mjtObj.mjOBJ_SENSOR, f"{r}/g/{s}")]
        body = model.site_bodyid[site]
        pad_geoms.update(g for g in range(model.ngeom) if model.geom_bodyid[g] == body)
    welds = np.array([_id(model, EQ, f"{r}/{tool}/hold{i}") for i in range(n_parts)])
    # Parallel fingers: ctrl = finger opening; open at the top of the range, closed at the bottom.
    # Vacuum cup: ctrl = adhesion; off at 0, on at the top of the range.
    open_ctrl, closed_ctrl = (float(lo), float(hi)) if names.vacuum else (float(hi), float(lo))
    return ToolMap(
        name=tool, tcp_site=_id(model, S, f"{r}/g/{names.tcp}"), actuator=act, sensor_adr=sensors,
        position_adr=(_sensor_adr(model, f"{r}/g/{names.position}") if names.position else None),
        vacuum=names.vacuum, palm_body=palm, welds=welds, ctrl_open=open_ctrl,
        ctrl_closed=closed_ctrl, pad_geoms=frozenset(pad_geoms))
