"""The `mobile` section of the report: the robot's travel on the floor track, the machines' wait
for the robot, and the machine-interference estimate, all measured from the run.

Machine interference (the mobile cell's design problem in the lecture notes: "to find the optimum
number of stations or machines for the robot to service"): one robot serves n machines; a machine
runs Tm automatically, then needs the robot for its service Ts (unload and load), and the robot
spends Tr per machine cycle elsewhere (repositioning: travel on the track, pick, place). The robot
keeps the machines busy while n (Ts + Tr) <= Tm + Ts, so the ideal number of machines is
    n = (Tm + Ts) / (Ts + Tr).
Measured here: Tm = machine busy time per machining cycle (door travel, clamping, spindle: the
machine's own states counted busy), Ts = robot time in the sequence's service states (unload and
load, up to the cycle start) with the carriage at that machine (`<rail>.zone.<machine>`: the
travel to it is not service) per load, Tr = the rest of the robot's busy time per load. A
machine waits for the robot whenever it is neither busy nor being served.
A cell without a floor track reports the section with None and empty values.
"""

from __future__ import annotations

from typing import Any

from controllers.cell_controller import CellController

# States of the cell controller's sequences in which the robot serves the machine it targets:
# unloading the finished part, loading the raw part, up to the cycle start (controllers.sequences).
SERVICE_STATES = frozenset({
    "unloading", "grasping_finished", "unclamping", "unload_retracting",
    "loading", "clamping", "releasing_in_fixture", "load_retracting", "cycle_starting"})

MOBILE_KEYS = ("rail", "coordinated", "machines", "travel_time_s", "travel_share", "track_moves",
               "track_distance_m", "machine_cycles", "machine_wait_for_robot_s",
               "automatic_time_s", "service_time_s", "repositioning_time_s", "interference_n")


def empty_mobile_section(n_machines: int) -> dict[str, Any]:
    """The section of a cell whose robot stands on a fixed base."""
    out: dict[str, Any] = {k: None for k in MOBILE_KEYS}
    out.update(machines=n_machines, machine_cycles={}, machine_wait_for_robot_s={})
    return out


def _targets(cell: Any, cc: CellController) -> list[tuple[float, str]]:
    """(t, machine) each time the cell controller's target machine changed, from t = 0."""
    marks = [(0.0, cc.config.all_machines[0])]
    for t, name, value in cell.image.changes:
        if name == cc.target_signal:
            marks.append((float(t), str(value)))
    return marks


def _target_at(marks: list[tuple[float, str]], t: float) -> str:
    current = marks[0][1]
    for tm, machine in marks:
        if tm > t:
            break
        current = machine
    return current


def _machine_cycles(timeline: list[dict[str, Any]],
                    machines: list[str]) -> tuple[dict[str, float], dict[str, int]]:
    """Per machine the busy time of its completed machining cycles (each stretch of busy states
    holding a `machining` state and followed by a non-busy one: the door opening at power-on
    and a cycle cut off by the end of the run are left out) and their number."""
    busy = {mc: 0.0 for mc in machines}
    cycles = {mc: 0 for mc in machines}
    stretch = {mc: [0.0, False] for mc in machines}   # busy time so far, machining seen
    for iv in timeline:
        mc = iv["lane"]
        if iv["role"] != "machine" or mc not in busy:
            continue
        run = stretch[mc]
        if iv["category"] == "busy":
            run[0] += iv["t1"] - iv["t0"]
            run[1] = run[1] or iv["state"] == "machining"
            continue
        if run[1]:
            busy[mc] += run[0]
            cycles[mc] += 1
        stretch[mc] = [0.0, False]
    return busy, cycles


def _zone_spans(cell: Any, rail: str, machines: list[str]) -> dict[str, list[tuple[float, float]]]:
    """Per machine the spans (t0, t1) the carriage was in its track segment (`<rail>.zone.<mc>`)."""
    names = {f"{rail}.zone.{mc}": mc for mc in machines}
    spans: dict[str, list[tuple[float, float]]] = {mc: [] for mc in machines}
    since: dict[str, float] = {}
    for t, name, value in cell.image.changes:
        mc = names.get(name)
        if mc is None:
            continue
        if value and mc not in since:
            since[mc] = float(t)
        elif not value and mc in since:
            spans[mc].append((since.pop(mc), float(t)))
    for mc, t0 in since.items():
        spans[mc].append((t0, float(cell.sim.t)))
    return spans


def _overlap(t0: float, t1: float, spans: list[tuple[float, float]]) -> float:
    """How long [t0, t1] lies inside the spans, s."""
    return sum(max(0.0, min(t1, b) - max(t0, a)) for a, b in spans)


def mobile_section(cell: Any, timeline: list[dict[str, Any]]) -> dict[str, Any]:
    """The section for a run of `cell` (cell.compose.cell.Cell) with its `timeline` intervals."""
    scenario = cell.scenario
    machines = [mc.name for mc in scenario.all_machines]
    if not scenario.mobile:
        return empty_mobile_section(len(machines))
    rail = cell.plant.rails[0]
    cc = next(iter(cell.controllers.of_type(CellController)))
    marks = _targets(cell, cc)
    at_machine = _zone_spans(cell, rail.name, machines)
    busy, cycles = _machine_cycles(timeline, machines)
    idle = {mc: 0.0 for mc in machines}
    service = {mc: 0.0 for mc in machines}
    robot_busy = 0.0
    for iv in timeline:
        dt = iv["t1"] - iv["t0"]
        if iv["role"] == "machine" and iv["lane"] in idle and iv["category"] != "busy":
            idle[iv["lane"]] += dt
        elif iv["role"] == "robot" and iv["category"] == "busy":
            robot_busy += dt
            if iv["state"] in SERVICE_STATES:   # at the machine: the carriage in its segment
                mc = _target_at(marks, iv["t0"])
                service[mc] += _overlap(iv["t0"], iv["t1"], at_machine[mc])
    n_cycles = sum(cycles.values())
    loads = cc.loads
    sim_t = float(cell.sim.t)
    out = empty_mobile_section(len(machines))
    out.update(
        rail=rail.name, coordinated=scenario.rail.coordinated,
        travel_time_s=rail.travel_s, travel_share=rail.travel_s / sim_t if sim_t > 0 else None,
        track_moves=rail.moves, track_distance_m=rail.distance_m, machine_cycles=cycles,
        machine_wait_for_robot_s={mc: max(0.0, idle[mc] - service[mc]) for mc in machines})
    if n_cycles and loads:
        tm = sum(busy.values()) / n_cycles
        ts = sum(service.values()) / loads
        tr = (robot_busy - sum(service.values())) / loads
        out.update(automatic_time_s=tm, service_time_s=ts, repositioning_time_s=tr,
                   interference_n=(tm + ts) / (ts + tr) if ts + tr > 0 else None)
    return out
