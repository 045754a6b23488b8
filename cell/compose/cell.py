"""Compose a cell from its scenario: the one place where model, device blocks, the robot's program
and the controllers are put together (scenario -> MjModel + CellMap -> plant blocks -> controllers).

Nothing else composes: cell.sim holds the plant and the loop and imports no controllers;
controllers/ see only the signal image. `build_cell` returns the `Cell` that cell.runner runs.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from cell.build.cellmap import CellMap, compile_cell
from cell.build.payload import cell_payload_check
from cell.build.program import Program, build_program, track_stations
from cell.build.safety_layout import WATCH_GROUPS, watch_groups
from cell.compose.safety import CellSafety, build_safety
from cell.devices.rail import RAIL_RATED_FORCE_N
from cell.kinematics.robot_kinds import kind_spec
from cell.compose.robots import RobotGroup
from cell.scenario import RobotSpec, Scenario
from cell.signals import SignalImage
from cell.sim.faults import FaultInjector
from cell.sim.loop import Simulation
from cell.sim.plant import Plant
from cell.trajectory.payload_check import PayloadCheck
from controllers.cell_controller import CellConfig, CellController
from controllers.fault_config import FaultConfig
from controllers.machine import MachineConfig
from controllers.robot import RobotController
from controllers.scan import Controllers, build_controllers
from controllers.zone import ZoneConfig

GROUPS = {1: "robot", 2: "machine", 3: "conveyor", 4: "pallet"}


@dataclass
class Cell:
    """Everything one run needs, composed from a scenario.

    `robots`, `programs` and `payload_checks` hold one entry per robot in scenario order;
    `robot`, `program` and `payload_check` are the first's (the one robot of a one-robot cell).
    """
    scenario: Scenario
    cmap: CellMap
    program: Program
    plant: Plant
    image: SignalImage
    controllers: Controllers
    robot: RobotController
    sim: Simulation
    events: list[dict[str, Any]] = field(default_factory=list)
    safety: CellSafety | None = None   # when [safety] is enabled
    payload_check: PayloadCheck | None = None   # the robot's payload check (cell.build.payload)
    robots: list[RobotController] = field(default_factory=list)
    programs: list[Program] = field(default_factory=list)
    payload_checks: list[PayloadCheck] = field(default_factory=list)


def event_log(recorder: Any = None) -> tuple[list[dict[str, Any]],
                                                Callable[[float, str, str, str], None]]:
    """The run's event list and the `log(t, level, kind, detail)` that appends to it (and to
    the recording, when there is one); every composition hands `log` to its blocks."""
    events: list[dict[str, Any]] = []

    def log(t: float, level: str, kind: str, detail: str) -> None:
        events.append({"t": round(float(t), 6), "kind": kind, "detail": detail, "level": level})
        if recorder is not None:
            recorder.event(t, level, kind, detail)

    return events, log


def _watch(cmap: CellMap) -> tuple[np.ndarray, dict[int, str]]:
    """Geom -> group id for the contact check (each robot and its gripper vs machine, conveyor,
    pallet, the safety devices and the other robots). The first robot is group 1, each further
    robot a group of its own after the safety devices' (all named "robot")."""
    m = cmap.model
    mask = np.zeros(m.ngeom, dtype=np.int8)
    names = {**GROUPS, **WATCH_GROUPS}
    robot_group: dict[int, int] = {}
    for k, rm in enumerate(cmap.robots):
        group = 1 if k == 0 else max(names) + 1
        names[group] = "robot"
        root = min(rm.bodies)   # the arm's base, bolted to its pedestal
        robot_group.update({b: group for b in rm.bodies if b != root})
    for g in range(m.ngeom):
        b = int(m.geom_bodyid[g])
        if b in robot_group:
            mask[g] = robot_group[b]
        elif b in cmap.robot_bodies:
            continue
        elif b in cmap.machine_bodies:
            mask[g] = 2
        elif b in cmap.conveyor_bodies:
            mask[g] = 3
    for g, group in watch_groups(m).items():   # fence, operator, light curtain, floor mat
        mask[g] = group
    return mask, names


@dataclass
class _RobotParts:
    """One robot's share of the composition: its program, controllers and payload check."""
    program: Program
    robot: RobotController
    cell: CellConfig
    machines: list[MachineConfig]
    check: PayloadCheck


def _robot_parts(scenario: Scenario, cmap: CellMap, rs: RobotSpec, zone: str) -> _RobotParts:
    """Program, robot controller, cell controller config and machine configs of robot `rs`."""
    sub = scenario.sub_cell(rs)
    machines = scenario.served_machines(rs)
    pallet = scenario.robot_pallet(rs)
    view = cmap.view(rs.name, tuple(mc.name for mc in machines), pallet.name)
    program = build_program(sub, view)
    vmax, amax, torque = robot_limits(scenario, rs)
    check = cell_payload_check(sub, view, program, torque)
    robot = RobotController(
        rs.name, program.robot, vmax, amax,
        program.points, program.jobs, tools=program.tools, tcp_speed_mps=rs.tcp_speed_mps,
        tcp_accel_mps2=rs.tcp_accel_mps2, path_rate_hz=scenario.run.path_rate_hz, home="home",
        zones=program.zones, timeout_s=rs.job_timeout_s, q_initial=program.points["home"],
        move_check=check.fit)
    variant = "double" if scenario.gripper.kind == "double" else "single"
    several = len(scenario.all_robots) > 1
    cell_cfg = CellConfig(robot=rs.name, machine=machines[0].name,
                          machines=tuple(mc.name for mc in machines) if len(machines) > 1 else (),
                          conveyor=scenario.conveyor.name, pallet=pallet.name,
                          variant=variant, n_slots=len(view.slot_sites),
                          name=f"{scenario.name}.{rs.name}" if several else scenario.name,
                          zone=zone, alarms=f"alarm.{rs.name}" if several else "alarm",
                          faults=FaultConfig(grasp_retries=scenario.gripper.grasp_retries,
                                             machining_time_s=max(mc.machining_time_s
                                                                  for mc in machines),
                                             grasp_timeout_s=scenario.faults.grasp_timeout_s,
                                             auto_recover_s=scenario.faults.auto_recover_s,
                                             debounce_s=scenario.faults.debounce_s,
                                             timeouts_s=dict(scenario.faults.interlock_timeouts_s)))
    machine_cfgs = [MachineConfig(name=mc.name, machining_time_s=mc.machining_time_s,
                                  robot_zones=(f"{rs.name}.in_zone.{mc.name}",))
                    for mc in machines]
    return _RobotParts(program, robot, cell_cfg, machine_cfgs, check)


def robot_limits(scenario: Scenario, rs: RobotSpec) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Robot `rs`'s joint speed (rad/s or m/s) and acceleration limits of its moves, scaled by
    its `joint_speed` and `joint_accel`, and its rated torques (N m, or N for a slide); a robot
    on the floor track has the track first: `rail.speed_mps`, `rail.accel_mps2`, rated thrust."""
    spec = kind_spec(rs.kind)
    vmax, amax, torque = spec.vmax * rs.joint_speed, spec.amax * rs.joint_accel, spec.torque
    if rs.rail:
        rail = scenario.rail
        vmax = np.concatenate([[rail.speed_mps], vmax])
        amax = np.concatenate([[rail.accel_mps2], amax])
        torque = np.concatenate([[RAIL_RATED_FORCE_N], torque])
    return vmax, amax, torque


def build_cell(scenario: Scenario, recorder=None,
               make_cell: Callable[[CellConfig], CellController] = CellController) -> Cell:
    """Compose plant, programs and controllers for `scenario` (one or several robots);
    `make_cell` builds each robot's cell controller from its config (default the built-in
    sequencer; cell.gym passes the task controller). An in-line cell (layout = in_line) is
    composed by cell.compose.inline."""
    if scenario.in_line:
        from cell.compose.inline import build_inline_cell
        return build_inline_cell(scenario, recorder=recorder)
    cmap = compile_cell(scenario)
    events, log = event_log(recorder)

    robots = scenario.all_robots
    # Robots that share the conveyor's pick take turns in its zone (controllers.zone).
    zone = ZoneConfig(scenario.conveyor.name, tuple(r.name for r in robots)) \
        if len(robots) > 1 else None
    parts = [_robot_parts(scenario, cmap, rs, zone.name if zone else "") for rs in robots]
    first = parts[0]
    stations = {rm.name: track_stations(first.program, cmap, scenario.conveyor.name)
                for rm in cmap.rails}
    plant = Plant(cmap, scenario, log,
                  home_q=np.concatenate([p.program.points["home"] for p in parts]),
                  rail_stations=stations)
    controllers = build_controllers([p.cell for p in parts],
                                    [mc for p in parts for mc in p.machines],
                                    zones=[zone] if zone else [], make_cell=make_cell)
    for p in parts:
        controllers.append(p.robot)
    safety = build_safety(scenario, cmap, first.program.tools, plant, first.robot, log)
    io_blocks = [safety.io] if safety is not None else []
    if safety is not None:
        controllers.insert(0, safety.controller)   # the safety monitor scans first
    image = SignalImage()
    plant.declare(image)
    controllers.declare(image)
    if safety is not None:
        safety.io.declare(image)   # the safety devices' signals (cell.io_decl), as the controller's
    controllers.check_signals(image)
    io_blocks.append(FaultInjector(plant, scenario.events, image, scenario.source or scenario.name))
    if safety is not None:
        servo = safety.servo
    else:
        servo = first.robot if len(parts) == 1 else RobotGroup([p.robot for p in parts])
    sim = Simulation(plant, image, servo, [controllers], scan_s=scenario.run.scan_s,
                     path_rate_hz=scenario.run.path_rate_hz, source=scenario.source or scenario.name,
                     watch=_watch(cmap), recorder=recorder, io_blocks=io_blocks,
                     skip_quiescent=scenario.run.skip_quiescent,
                     motion=first.robot if len(parts) == 1 else servo)
    return Cell(scenario, cmap, first.program, plant, image, controllers, first.robot, sim,
                events, safety, first.check, robots=[p.robot for p in parts],
                programs=[p.program for p in parts], payload_checks=[p.check for p in parts])
