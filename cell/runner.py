"""Compose a cell from a scenario and run it: scenario -> model -> controllers -> run -> report.

This is the one place where the plant (cell.sim), the robot's program (cell.build) and the
controllers are put together.
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from cell.analytic import analytic_cycle
from cell.build.cellmap import CellMap, compile_cell
from cell.build.program import Program, build_program
from cell.kinematics.robot_kinds import kind_spec
from cell.report import build_report
from cell.scenario import Scenario, load
from cell.signals import SignalImage
from cell.fault_report import faults_section
from cell.sim.faults import FaultInjector
from cell.sim.loop import Simulation
from cell.sim.plant import Plant
from cell.sim.safety_setup import build_safety
from cell.build.safety_layout import WATCH_GROUPS, watch_groups
from cell.timeline import timeline_intervals
from controllers.cell_controller import CellConfig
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
    safety: Any = None   # cell.sim.safety_setup.CellSafety when [safety] is enabled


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


def build_cell(scenario: Scenario, recorder=None) -> Cell:
    """Compose plant, program and controllers for `scenario`."""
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
    robot = RobotController(
        rs.name, program.robot, spec.vmax * rs.joint_speed, spec.amax * rs.joint_accel,
        program.points, program.jobs, tools=program.tools, tcp_speed_mps=rs.tcp_speed_mps,
        tcp_accel_mps2=rs.tcp_accel_mps2, path_rate_hz=scenario.run.path_rate_hz, home="home",
        zones=program.zones, timeout_s=rs.job_timeout_s, q_initial=program.points["home"])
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
    controllers = build_controllers(cell_cfg, machine_cfgs)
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
    return Cell(scenario, cmap, program, plant, image, controllers, robot, sim, events, safety)


def run_cell(cell: Cell, parts: int, duration_s: float, progress: bool = False,
             chunk_s: float = 1.0) -> dict[str, Any]:
    """Run until `parts` are finished (0: no limit) or `duration_s` has passed; return the report."""
    sim, ledger = cell.sim, cell.plant.ledger
    wall0 = time.perf_counter()
    bar = _progress(progress, parts, duration_s)
    t = 0.0
    while t < duration_s - 1e-9:
        t = min(duration_s, sim.t + chunk_s)
        sim.advance(t)
        done = ledger.counts()["parts_completed"]
        if bar is not None:
            bar.update(done, sim.t)
        if parts and done >= parts:
            break
    if bar is not None:
        bar.close()
    wall = time.perf_counter() - wall0
    return make_report(cell, wall)


def make_report(cell: Cell, wall_time_s: float) -> dict[str, Any]:
    """The report of a cell that has run."""
    sim_t = cell.sim.t
    analytic, breakdown = analytic_cycle(cell)
    waits = cell.controllers.interlock_waits_s()
    events = sorted(cell.events, key=lambda e: e["t"])
    extra = {"seed": cell.scenario.run.seed,
             "contacts": [{"t": t, "a": a, "b": b} for (a, b), t in cell.sim.contacts.pairs.items()],
             "timing_s": {"physics": cell.sim.wall_physics_s, "logic_and_signals": cell.sim.wall_logic_s},
             "signal_changes": len(cell.image.changes),
             "timeline": timeline_intervals(cell)}
    if cell.safety is not None:
        extra["safety"] = cell.safety.report(sim_t, cell.plant.ledger.counts()["parts_completed"])
    extra["faults"] = faults_section(cell)
    return build_report(scenario=cell.scenario.name, ledger=cell.plant.ledger, sim_time_s=sim_t,
                        wall_time_s=wall_time_s, utilization=cell.controllers.utilization(sim_t),
                        interlock_waits_s=waits, analytic_cycle_time_s=analytic,
                        analytic_breakdown=breakdown, events=events, extra=extra)


def scenario_with(scenario: Scenario, parts: int | None, duration_s: float | None,
                  seed: int | None) -> Scenario:
    """The scenario with the CLI's overrides of run.parts, run.duration_s and run.seed."""
    run = scenario.run
    changes = {k: v for k, v in (("parts", parts), ("duration_s", duration_s), ("seed", seed))
               if v is not None}
    if "parts" in changes and "duration_s" not in changes and changes["parts"] > 0:
        # Enough time for the parts asked for: a generous bound, the part count stops the run.
        changes["duration_s"] = max(run.duration_s, 120.0 * changes["parts"])
    return dataclasses.replace(scenario, run=dataclasses.replace(run, **changes))


def run_scenario(name: str | None = None, *, parts: int | None = None,
                 duration_s: float | None = None, seed: int | None = None,
                 rrd: str | None = None, rrd_rate_hz: float = 30.0,
                 progress: bool = False) -> dict[str, Any]:
    """Load, build and run a scenario; the report as a dict (see cell.report)."""
    scenario = scenario_with(load(name), parts, duration_s, seed)
    recorder = None
    if rrd:
        from cell.recording.session import make_recorder
        recorder = make_recorder(scenario, rrd, rate_hz=rrd_rate_hz)
    cell = build_cell(scenario, recorder=recorder)
    if recorder is not None:
        from cell.recording.session import attach_recorder
        attach_recorder(cell, recorder)
    report = run_cell(cell, scenario.run.parts, scenario.run.duration_s, progress=progress)
    if recorder is not None:
        from cell.recording.session import finish_recording
        finish_recording(cell, recorder, report, rrd)
    return report


class _Bar:
    """A rich progress bar over parts (or simulated time when no part count is given)."""

    def __init__(self, parts: int, duration_s: float) -> None:
        from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn
        self.parts = parts
        self.p = Progress(TextColumn("[progress.description]{task.description}"), BarColumn(),
                          TextColumn("{task.completed:.0f}/{task.total:.0f}"), TimeElapsedColumn(),
                          transient=True)
        self.task = self.p.add_task("parts" if parts else "sim s", total=parts or duration_s)
        self.p.start()

    def update(self, done: int, t: float) -> None:
        self.p.update(self.task, completed=done if self.parts else t,
                      description=f"t={t:7.1f} s parts {done}")

    def close(self) -> None:
        self.p.stop()


def _progress(enabled: bool, parts: int, duration_s: float) -> _Bar | None:
    return _Bar(parts, duration_s) if enabled else None
