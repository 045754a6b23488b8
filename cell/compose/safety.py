"""Compose the safety half of a cell from its scenario: controller, device blocks, drives, check.

`build_safety` is what cell.compose.cell.build_cell calls: it returns None for a scenario without
`[safety] enabled = true` (after checking it has no safety events), or a `CellSafety` with the
safety controller (to scan first), the safety devices' plant side (`SafetyIO`), the robot's servo
through its drives, and the verdict of the load-time ISO 13855 check of the light curtain.

A mobile cell's devices stand around its whole track (cell.build.safety_track_layout); its
drives' power and stops act on the carriage too (the track is the robot's first joint).

The safety devices are device blocks (cell.sim.blocks: light curtain, floor mat, fence gate,
e-stop and reset buttons, the SSM scanner when `[safety.ssm]` is enabled, the drives' power);
the operator's walk, the scenario's safety events and the safety log are not devices
(cell.sim.operator_drive, cell.sim.safety_events, cell.sim.safety_record). `SafetyIO` runs them
as one of the loop's io blocks (cell.sim.loop.PlantIO), right after the plant's own blocks.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Callable

import mujoco
import numpy as np

from cell.build.cellmap import CellMap
from cell.build.safety_layout import (CURTAIN, FENCE, OPERATOR, check_curtain,
                                      curtain_geometry, mat_prefixes, robot_reach_m)
from cell.build.safety_track_layout import check_track_curtain
from cell.safety_distance import DistanceVerdict, SeparationParameters
from cell.scenario import Scenario
from cell.signals import SignalImage
from cell.sim.blocks.base import DeviceIO
from cell.sim.blocks.buttons import EStopIO, ResetButtonIO
from cell.sim.blocks.drive_power import DrivePowerIO
from cell.sim.blocks.floor_mat import FloorMatIO
from cell.sim.blocks.gate import GateIO
from cell.sim.blocks.light_curtain import LightCurtainIO
from cell.sim.blocks.safety_scanner import SafetyScannerIO
from cell.sim.operator_drive import OperatorDrive
from cell.sim.plant import Plant
from cell.sim.safety_events import SafetyEvents, safety_events
from cell.sim.safety_power import DrivePower, PoweredServo
from cell.sim.safety_record import SafetyRecord
from controllers.safety import SafetyController
from controllers.safety_config import SafetyConfig, SsmConfig


class SafetyIO:
    """The safety devices' plant side, one io block of the loop (cell.sim.loop.PlantIO).

    Per scan, `read`: the safety events due (they press buttons, move the gate, start a walk),
    then every device block's `read` in `blocks` order (the order of the image's change records),
    then the scan's time lost. `write`: the operator's servos, every block's `write`, then the log
    of a safety state change.
    """

    def __init__(self, events: SafetyEvents, operator: OperatorDrive, blocks: list[DeviceIO],
                 record: SafetyRecord, power: DrivePowerIO, scan_s: float) -> None:
        self.events, self.operator, self.record = events, operator, record
        self.blocks = blocks
        self.power = power
        self.scan_s = scan_s

    def declare(self, image: SignalImage) -> None:
        """Declare every block's signals (cell.io_decl); the safety controller declares the ones
        it watches too, and the image raises if the two disagree on a kind or a type."""
        for block in self.blocks:
            block.declare(image)

    def read(self, t: float, image: SignalImage) -> None:
        self.events.apply_due(t)
        for block in self.blocks:
            block.read(t, image)
        self.record.account(str(image["safety.state"]))

    def write(self, t: float, image: SignalImage) -> None:
        self.operator.write(t)
        for block in self.blocks:
            block.write(t, image, self.scan_s)
        self.record.log_state(t, image)


@dataclass
class CellSafety:
    """The safety parts of a built cell."""
    controller: SafetyController
    io: SafetyIO
    servo: PoweredServo
    curtain_check: DistanceVerdict

    def report(self, sim_time_s: float, parts_completed: int) -> dict[str, Any]:
        """The `safety` section of the report, with the ISO 13855 verdict."""
        cuts = self.io.power.report(sim_time_s)["power_cuts"]
        section = {"enabled": True, **self.controller.report(),
                   **self.io.record.figures(cuts, sim_time_s, parts_completed)}
        v = self.curtain_check
        section["iso13855"] = {"required_mm": round(v.required_mm, 1),
                               "distance_mm": round(v.distance_mm, 1),
                               "stopping_time_s": round(v.stopping_time_s, 4), "ok": v.ok,
                               "message": v.message}
        return section


def safety_config(scenario: Scenario) -> SafetyConfig:
    """The safety controller's configuration from `[safety]`."""
    sf = scenario.safety
    ssm = None
    if sf.ssm.enabled:
        s = sf.ssm
        ssm = SsmConfig(
            separation=SeparationParameters(
                reaction_time_s=s.reaction_time_s, braking_decel_mps2=s.braking_decel_mps2,
                human_speed_mps=s.human_speed_mps, intrusion_m=s.intrusion_m,
                human_uncertainty_m=s.human_uncertainty_m, robot_uncertainty_m=s.robot_uncertainty_m),
            nominal_tcp_speed_mps=s.nominal_tcp_speed_mps, warning_distance_m=s.warning_distance_m,
            min_speed_mps=s.min_speed_mps)
    return SafetyConfig(robots=(scenario.robot.name,), estop_category=sf.estop_category,
                        stop1_delay_s=sf.stop1_delay_s,
                        auto_reset_delay_s=sf.auto_reset_delay_s or None, ssm=ssm)


def safety_io(scenario: Scenario, cmap: CellMap, plant: Plant, robot: Any,
              log: Callable[[float, str, str, str], None]) -> SafetyIO:
    """The safety devices' blocks, the operator, the events and the log, put together.

    The blocks are built in this order because building them touches the model and the data:
    the beam caster computes the kinematics, the drives set their brake constraints, and the
    operator is placed last, with the forward dynamics after it.
    """
    m, d, sf = cmap.model, plant.d, scenario.safety
    geometry = curtain_geometry(sf)
    curtain = LightCurtainIO(CURTAIN, m, d, geometry.n_beams, geometry.width_m)
    mat = FloorMatIO(mat_prefixes(m), m, plant.frame)   # a mobile cell's rows: one mat system
    gate = GateIO(FENCE, m, d, plant.frame)
    estop, reset = EStopIO(), ResetButtonIO(sf.reset_pulse_s)
    scanner = (SafetyScannerIO(m, d, OPERATOR, cmap.robot_bodies, cmap.tcp_site)
               if sf.ssm.enabled else None)
    power = DrivePowerIO(DrivePower(m, cmap))
    operator = OperatorDrive(OPERATOR, m, d, sf.operator_xy, sf.operator_speed_mps)
    record = SafetyRecord(robot, scenario.run.scan_s, log)
    events = SafetyEvents(scenario, operator, estop, reset, gate, record)
    blocks: list[DeviceIO] = [curtain, mat, gate, estop, reset,
                              *([scanner] if scanner is not None else []), power]
    return SafetyIO(events, operator, blocks, record, power, scenario.run.scan_s)


def build_safety(scenario: Scenario, cmap: CellMap, tools: dict[str, np.ndarray], plant: Any,
                 robot: Any, log: Callable[[float, str, str, str], None]) -> CellSafety | None:
    """The safety parts of the cell, or None when `[safety]` is not enabled."""
    safety_events(scenario)   # safety events without safety devices are an error
    if not scenario.safety.enabled:
        return None
    half = scenario.part.size_m
    part_half_diag = 0.5 * math.sqrt(sum(float(v) ** 2 for v in half))
    reach = robot_reach_m([float(np.linalg.norm(np.asarray(T)[:3, 3])) for T in tools.values()],
                          part_half_diag)
    if scenario.mobile:   # the curtain against the reach zone of the whole travel
        verdict = check_track_curtain(scenario, cmap, robot.braking_time_s, log)
    else:
        verdict = check_curtain(scenario, robot.braking_time_s, reach, log)
    controller = SafetyController(safety_config(scenario))
    io = safety_io(scenario, cmap, plant, robot, log)
    mujoco.mj_forward(cmap.model, plant.d)
    return CellSafety(controller, io, PoweredServo(robot, io.power.power), verdict)
