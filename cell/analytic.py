"""The element-time (analytic) estimate of the cycle, as a commercial tool would add it up.

Robot motion times come from the same trajectory planner the robot controller runs (each job
planned from where the previous one ends in the steady cycle); device element times are the
nominal figures of the device READMEs. What it leaves out is what the simulation adds: I/O
handshakes, PLC scan latency, sensor dwell, grasp sensing, waits at interlocks.

Single gripper, everything in series:
    T = robot motion (pick .. place_retract) + 2 (close + open) + 2 clamp + machine
Double gripper, the machine cycle overlaps the robot's place-and-fetch:
    T = swap motion (unload .. load_retract) + close + open + 2 clamp
        + max(machine, outside motion (place .. wait_machine) + close + open)
with machine = door close + machining time + spindle run-down + door open.

Several machines, served in turn (controllers/sequences.py): in one round the robot visits each
machine k once, for R_k = its robot work there (the travel to machine k, the moves and the grips);
machine k stands idle, waiting for the robot, for S_k of it (single gripper: from cycle complete
to the next cycle start, the whole visit; double gripper: the swap). The round takes the longer
of the robot's work and the slowest machine's cycle, and yields one part per machine:
    T = max(sum_k R_k, max_k (machine_k + S_k)) / N
With one machine this is the formula above.
"""

from __future__ import annotations

import dataclasses
from types import SimpleNamespace

from typing import Any

import numpy as np

from controllers.sequences import MACHINE_JOBS, machine_job

# Nominal element times, s (models/machining_centre/README.md "Measured",
# models/gripper_parallel/README.md).
DOOR_TRAVEL_S = 1.0        # door open -> closed (or closed -> open): "about 1 s each"
SPINDLE_RUNDOWN_S = 0.94   # spindle to 5 % of its speed after stop; the door opens after it
CLAMP_TRAVEL_S = 0.25      # clamp jaw to the seated part: 0.255 s
GRIPPER_OPEN_S = 0.10      # fingers from grip to the open limit

# The robot jobs of one steady cycle, in the order the cell controller starts them
# (controllers/sequences.py); slot 0 stands for every pallet slot.
SINGLE_CYCLE_JOBS = ("pick", "pick_retract", "load", "load_retract", "wait_machine", "unload",
                     "unload_retract", "place.0", "place_retract.0")
# wait_machine runs while the machine cycles (single gripper: from the door, to the door).
SINGLE_SERIES_JOBS = tuple(j for j in SINGLE_CYCLE_JOBS if j != "wait_machine")
DOUBLE_SWAP_JOBS = ("unload", "unload_retract", "load", "load_retract")
DOUBLE_OUTSIDE_JOBS = ("place.0", "place_retract.0", "pick", "pick_retract", "wait_machine")
DOUBLE_CYCLE_JOBS = DOUBLE_SWAP_JOBS + DOUBLE_OUTSIDE_JOBS


def machine_element_s(machining_time_s: float) -> float:
    """Door close + machining + spindle run-down + door open, s."""
    return 2 * DOOR_TRAVEL_S + machining_time_s + SPINDLE_RUNDOWN_S


def _named(jobs: tuple[str, ...], machine: str) -> list[str]:
    """`jobs` with the machine jobs named for `machine` (`load` -> `load.mc1`)."""
    return [machine_job(j, machine) if j in MACHINE_JOBS else j for j in jobs]


def cycle_jobs(double: bool, machines: tuple[str, ...] = ("mc1",)) -> tuple[str, ...]:
    """The robot jobs of one steady cycle, in order; with several `machines`, of one round (a
    visit to each machine in turn)."""
    if len(machines) > 1:
        return tuple(j for m in machines for j in _visit_jobs(m, len(machines), double)[0])
    return tuple(_named(DOUBLE_CYCLE_JOBS if double else SINGLE_CYCLE_JOBS, machines[0]))


def cycle_start_q(rc: Any, double: bool, machines: tuple[str, ...] = ("mc1",)) -> np.ndarray:
    """Joint vector at which a steady cycle's (or round's) first job starts (where the last one
    ends)."""
    jobs = cycle_jobs(double, machines)
    return end_of_jobs(rc, list(jobs), end_of_jobs(rc, list(jobs)))


def analytic_cycle(cell: Any) -> tuple[float, dict[str, float]]:
    """(cycle time s, breakdown by element) for the cell's steady state.

    With several robots each robot's own cell (its machines, its pallet) is estimated alone and
    the robots work in parallel: the cell's cycle is 1 / sum(1 / T_r), the breakdown by robot
    (`r1.robot_motion_s`). The shared pick zone and the conveyor's supply are left out: the
    simulation shows what they cost.
    """
    if getattr(cell, "inline", False):   # Tc = max(station times) + index time
        return cell.analytic()
    sc = cell.scenario
    robots = list(getattr(cell, "robots", None) or [cell.robot])
    if len(robots) > 1:
        rate, breakdown = 0.0, {}
        for rc, rs in zip(robots, sc.all_robots):
            machines = sc.served_machines(rs)
            own = SimpleNamespace(robot=rc, scenario=dataclasses.replace(
                sc, robot=rs, robots=(), machine=machines[0],
                machines=machines if len(machines) > 1 else ()))
            t, parts = analytic_cycle(own)
            rate += 1.0 / t
            breakdown.update({f"{rs.name}.{k}": v for k, v in parts.items()})
        return 1.0 / rate, breakdown
    if len(sc.all_machines) > 1:
        return _analytic_several(cell)
    rc = cell.robot
    close = sc.gripper.close_time_s
    machine = machine_element_s(sc.machine.machining_time_s)
    clamp = 2 * CLAMP_TRAVEL_S
    double = sc.gripper.kind == "double"
    mc = sc.machine.name
    q0 = cycle_start_q(rc, double, (mc,))
    if double:
        swap_jobs = _named(DOUBLE_SWAP_JOBS, mc)
        swap = sum(rc.plan_sequence(swap_jobs, q0))
        q_out = end_of_jobs(rc, swap_jobs, q0)
        outside = sum(rc.plan_sequence(_named(DOUBLE_OUTSIDE_JOBS, mc), q_out))
        grip = close + GRIPPER_OPEN_S          # close B on the finished part, open A in the fixture
        outside_grip = close + GRIPPER_OPEN_S  # close A on the raw part, open B on the pallet
        total = swap + grip + clamp + max(machine, outside + outside_grip)
        return total, {"robot_swap_s": swap, "robot_outside_s": outside,
                       "gripper_s": grip + outside_grip, "clamp_s": clamp, "machine_s": machine}
    robot = sum(rc.plan_sequence(_named(SINGLE_SERIES_JOBS, mc), q0))
    grip = 2 * close + 2 * GRIPPER_OPEN_S
    total = robot + grip + machine + clamp
    return total, {"robot_motion_s": robot, "gripper_s": grip, "clamp_s": clamp,
                   "machine_s": machine}


def end_of_jobs(rc: Any, jobs: list[str], start: np.ndarray | None = None) -> np.ndarray:
    """Joint vector at the end of a job sequence planned from `start` (default: home)."""
    q = rc.q_home if start is None else np.asarray(start, dtype=float)
    for name in jobs:
        plans = rc.planner.plan_job(rc.jobs[name], q)
        if plans:
            q = plans[-1].trajectory.q_end
    return q


def _visit_jobs(machine: str, n: int, double: bool) -> tuple[list[str], list[str]]:
    """(jobs of one visit at `machine` in the order they run, the jobs the machine waits for)."""
    def mj(job: str) -> str:
        return machine_job(job, machine, n)
    swap = [mj("unload"), mj("unload_retract"), mj("load"), mj("load_retract")]
    if double:
        return [mj("wait_machine"), *swap, "place.0", "place_retract.0", "pick",
                "pick_retract"], swap
    visit = [mj("unload"), mj("unload_retract"), "place.0", "place_retract.0", "pick",
             "pick_retract", mj("load"), mj("load_retract")]
    return [mj("wait_machine"), *visit], visit


def _analytic_several(cell: Any) -> tuple[float, dict[str, float]]:
    """Round robin over N machines: see the module docstring."""
    sc, rc = cell.scenario, cell.robot
    machines = sc.all_machines
    n = len(machines)
    double = sc.gripper.kind == "double"
    close = sc.gripper.close_time_s
    clamp = 2 * CLAMP_TRAVEL_S
    # Grips of one visit: close on and release the finished and the raw part.
    grip = 2 * close + 2 * GRIPPER_OPEN_S
    waiting_grip = (close + GRIPPER_OPEN_S) if double else grip   # the machine waits for these
    visits = [_visit_jobs(mc.name, n, double) for mc in machines]
    q = cycle_start_q(rc, double, tuple(mc.name for mc in machines))
    robot = 0.0
    slowest = 0.0
    for mc, (jobs, waited) in zip(machines, visits):
        times = dict(zip(jobs, rc.plan_sequence(jobs, q)))
        q = end_of_jobs(rc, jobs, q)
        robot += sum(times.values()) + grip + clamp
        slowest = max(slowest, machine_element_s(mc.machining_time_s)
                      + sum(times[j] for j in waited) + waiting_grip + clamp)
    total = max(robot, slowest) / n
    return total, {"robot_round_s": robot, "machine_round_s": slowest,
                   "gripper_s": grip * n, "clamp_s": clamp * n,
                   "machine_s": max(machine_element_s(mc.machining_time_s) for mc in machines)}
