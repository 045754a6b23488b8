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
from cell.build.program import Program, build_program
from cell.build.safety_layout import WATCH_GROUPS, watch_groups
from cell.compose.safety import CellSafety, build_safety
from cell.kinematics.robot_kinds import kind_spec
from cell.scenario import Scenario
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

GROUPS = {1: "robot", 2: "machine", 3: "conveyor", 4: "pallet"}


@dataclass
class Cell:
    """Everything one run needs, composed from a scenario."""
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


def _watch(cmap: CellMap) -> tuple[np.ndarray, dict[int, str]]:
    """Geom -> group id for the contact check (robot and gripper vs machine, conveyor, pallet)."""
    m = cmap.model
    mask = np.zeros(m.ngeom, dtype=np.int8)
    robot_root = min(cmap.robot_bodies)   # the arm's base, bolted to its pedestal
    for g in range(m.ngeom):
        b = int(m.geom_bodyid[g])
        if b in cmap.robot_bodies and b != robot_root:
            mask[g] = 1
        elif b in cmap.machine_bodies:
            mask[g] = 2
        elif b in cmap.conveyor_bodies:
            mask[g] = 3
    for g, group in watch_groups(m).items():   # fence, operator, light curtain, floor mat
        mask[g] = group
    return mask, {**GROUPS, **WATCH_GROUPS}


def build_cell(scenario: Scenario, recorder=None,
               make_cell: Callable[[CellConfig], CellController] = CellController) -> Cell:
    """Compose plant, program and controllers for `scenario`; `make_cell` builds the cell
    controller from its config (default the built-in sequencer; cell.gym passes the task
    controller)."""
    cmap = compile_cell(scenario)
    program = build_program(scenario, cmap)
    events: list[dict[str, Any]] = []

    def log(t: float, level: str, kind: str, detail: str) -> None:
        events.append({"t": round(float(t), 6), "kind": kind, "detail": detail, "level": level})
        if recorder is not None:
            recorder.event(t, level, kind, detail)

    plant = Plant(cmap, scenario, log, home_q=program.points["home"])
    spec = kind_spec(scenario.robot.kind)
    rs = scenario.robot
    check = cell_payload_check(scenario, cmap, program, spec.torque)
    robot = RobotController(
        rs.name, program.robot, spec.vmax * rs.joint_speed, spec.amax * rs.joint_accel,
        program.points, program.jobs, tools=program.tools, tcp_speed_mps=rs.tcp_speed_mps,
        tcp_accel_mps2=rs.tcp_accel_mps2, path_rate_hz=scenario.run.path_rate_hz, home="home",
        zones=program.zones, timeout_s=rs.job_timeout_s, q_initial=program.points["home"],
        move_check=check.fit)
    variant = "double" if scenario.gripper.kind == "double" else "single"
    machines = scenario.all_machines
    cell_cfg = CellConfig(robot=rs.name, machine=machines[0].name,
                          machines=tuple(mc.name for mc in machines) if len(machines) > 1 else (),
                          conveyor=scenario.conveyor.name, pallet=scenario.pallet.name,
                          variant=variant, n_slots=len(cmap.slot_sites), name=scenario.name,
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
    controllers = build_controllers(cell_cfg, machine_cfgs, make_cell=make_cell)
    controllers.append(robot)
    safety = build_safety(scenario, cmap, program.tools, plant, robot, log)
    io_blocks = [safety.io] if safety is not None else []
    if safety is not None:
        controllers.insert(0, safety.controller)   # the safety monitor scans first
    image = SignalImage()
    plant.declare(image)
    controllers.declare(image)
    controllers.check_signals(image)
    io_blocks.append(FaultInjector(plant, scenario.events, image, scenario.source or scenario.name))
    servo = safety.servo if safety is not None else robot
    sim = Simulation(plant, image, servo, [controllers], scan_s=scenario.run.scan_s,
                     path_rate_hz=scenario.run.path_rate_hz, source=scenario.source or scenario.name,
                     watch=_watch(cmap), recorder=recorder, io_blocks=io_blocks,
                     skip_quiescent=scenario.run.skip_quiescent, motion=robot)
    return Cell(scenario, cmap, program, plant, image, controllers, robot, sim, events, safety,
                check)
