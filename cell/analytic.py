"""The element-time (analytic) estimate of the cycle, as a commercial tool would add it up.

Robot motion times come from the same trajectory planner the robot controller runs; device
element times are the nominal figures of the device READMEs. What it leaves out is what the
simulation adds: I/O handshakes, PLC scan latency, sensor dwell, grasp sensing, waits at
interlocks. Single gripper: everything in series. Double gripper: the machine cycle overlaps the
robot's place-and-fetch, so the cycle is the swap at the machine plus the longer of the two.
"""

from __future__ import annotations

from typing import Any

# Nominal element times, s (models/machining_centre/README.md, models/gripper_*/README.md).
DOOR_TRAVEL_S = 1.2        # door open -> closed (or closed -> open), full 0.40 m stroke
CLAMP_TRAVEL_S = 0.25      # clamp jaw travel to the part
GRIPPER_OPEN_S = 0.10      # fingers from grip to the open limit


def analytic_cycle(cell: Any) -> tuple[float, dict[str, float]]:
    """(cycle time s, breakdown by element) for the cell's steady state."""
    sc = cell.scenario
    rc = cell.robot
    close = sc.gripper.close_time_s
    machining = sc.machine.machining_time_s
    if sc.gripper.kind == "double":
        swap_jobs = ["unload", "unload_retract", "load", "load_retract"]
        outside_jobs = ["place.0", "place_retract.0", "pick", "pick_retract", "wait_machine"]
        start = _end_of(rc, ["wait_machine"])
        swap = sum(rc.plan_sequence(swap_jobs, start))
        outside = sum(rc.plan_sequence(outside_jobs, _end_of(rc, ["load_retract"], start)))
        grip = 2 * close + 2 * GRIPPER_OPEN_S
        machine = 2 * DOOR_TRAVEL_S + machining
        total = swap + grip + 2 * CLAMP_TRAVEL_S + max(machine, outside + close + GRIPPER_OPEN_S)
        return total, {"robot_swap_s": swap, "robot_outside_s": outside, "gripper_s": grip,
                       "clamp_s": 2 * CLAMP_TRAVEL_S, "machine_s": machine}
    jobs = ["pick", "pick_retract", "load", "load_retract", "unload", "unload_retract",
            "place.0", "place_retract.0"]
    start = _end_of(rc, ["place.0", "place_retract.0"])
    robot = sum(rc.plan_sequence(jobs, start))
    grip = 2 * close + 2 * GRIPPER_OPEN_S
    machine = 2 * DOOR_TRAVEL_S + machining
    clamp = 2 * CLAMP_TRAVEL_S
    total = robot + grip + machine + clamp
    return total, {"robot_motion_s": robot, "gripper_s": grip, "clamp_s": clamp,
                   "machine_s": machine}


def _end_of(rc: Any, jobs: list[str], start=None):
    """Joint vector at the end of a job sequence planned from `start` (default: home)."""
    q = rc.q_home if start is None else start
    for name in jobs:
        plans = rc.planner.plan_job(rc.jobs[name], q)
        if plans:
            q = plans[-1].trajectory.q_end
    return q
