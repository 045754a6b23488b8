"""Compose the safety half of a cell from its scenario: controller, devices' IO, drives, check.

`build_safety` is what cell.compose.cell.build_cell calls: it returns None for a scenario without
`[safety] enabled = true` (after checking it has no safety events), or a `CellSafety` with the
safety controller (to scan first), the plant-side IO block, the robot's servo through its drives,
and the verdict of the load-time ISO 13855 check of the light curtain.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Callable

import mujoco
import numpy as np

from cell.build.cellmap import CellMap
from cell.build.safety_layout import check_curtain, robot_reach_m
from cell.safety_distance import DistanceVerdict, SeparationParameters
from cell.scenario import Scenario
from cell.sim.safety_io import SafetyIO, safety_events
from cell.sim.safety_power import PoweredServo
from controllers.safety import SafetyController
from controllers.safety_config import SafetyConfig, SsmConfig


@dataclass
class CellSafety:
    """The safety parts of a built cell."""
    controller: SafetyController
    io: SafetyIO
    servo: PoweredServo
    curtain_check: DistanceVerdict

    def report(self, sim_time_s: float, parts_completed: int) -> dict[str, Any]:
        """The `safety` section of the report, with the ISO 13855 verdict."""
        section = self.io.report(self.controller, sim_time_s, parts_completed)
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
    verdict = check_curtain(scenario, robot.braking_time_s, reach, log)
    controller = SafetyController(safety_config(scenario))
    io = SafetyIO(cmap, scenario, plant.d, robot, log)
    mujoco.mj_forward(cmap.model, plant.d)
    return CellSafety(controller, io, PoweredServo(robot, io.power), verdict)
