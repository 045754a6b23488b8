"""Each named interlock: the controller waits while it is unmet and proceeds once it is met.

The fake plant runs the cell until a given state; then a force (a stuck sensor, a PLC force)
holds the interlock's signal unmet for `hold_s`. While held, the controller stays in one state,
reports that interlock as the one it waits at, accumulates the wait, and does not issue the output
the interlock protects. Once released, the controller leaves that state and the cell completes
another part, with no physical violation in the plant.
"""

from __future__ import annotations

from dataclasses import dataclass

import pytest

from controllers.cell_controller import CellConfig, CellController
from controllers.machine import MachineConfig, MachineController
from harness import SCAN_S, Force, Harness


@dataclass(frozen=True)
class Case:
    interlock: str
    variant: str
    who: str  # "cell" or "machine": whose interlock
    reach: tuple[str, str] | None  # (controller, state) to reach before forcing; None = t 0
    signal: str
    value: bool
    held: tuple[str, bool | str]  # an output that must keep its value during the hold
    hold_s: float = 3.0


CASES = [
    Case("robot_ready", "single", "cell", None, "r1.fault", True, ("r1.start", False)),
    Case("raw_part_present", "single", "cell", None, "cv1.part_present", False,
         ("r1.job", "home")),
    Case("robot_done", "single", "cell", ("cell", "picking"), "r1.done", False,
         ("r1.gA.close", False)),
    # (at the pick a missing grasp is retried: tests/test_controllers_faults.py)
    Case("grasp_sensed.gA", "single", "cell", ("cell", "grasping_finished"), "r1.gA.grasp_ok",
         False, ("mc1.unclamp_req", False)),
    Case("machine_ready", "single", "cell", ("cell", "pick_retracting"), "mc1.door_open", False,
         ("r1.job", "pick_retract")),
    Case("fixture_empty", "single", "cell", ("cell", "pick_retracting"), "mc1.part_present", True,
         ("r1.job", "pick_retract")),
    Case("part_clamped", "single", "cell", ("cell", "clamping"), "mc1.clamp_closed", False,
         ("r1.gA.close", True)),
    Case("gripper_open.gA", "single", "cell", ("cell", "releasing_in_fixture"), "r1.gA.open",
         False, ("r1.job", "load.mc1")),
    Case("robot_clear", "single", "cell", ("cell", "load_retracting"), "r1.in_zone.mc1", True,
         ("mc1.cycle_start", False)),
    Case("cycle_acknowledged", "single", "cell", ("cell", "cycle_starting"), "mc1.cycle_running",
         False, ("r1.job", "load_retract.mc1")),
    Case("cycle_complete", "single", "cell", ("cell", "to_machine"), "mc1.cycle_complete", False,
         ("r1.job", "wait_machine.mc1"), hold_s=14.0),
    Case("part_in_fixture", "single", "cell", ("cell", "unloading"), "mc1.part_present", False,
         ("r1.gA.close", False)),
    Case("part_unclamped", "single", "cell", ("cell", "unclamping"), "mc1.clamp_open", False,
         ("r1.job", "unload.mc1")),
    Case("pallet_present", "single", "cell", ("cell", "unload_retracting"), "pal1.present", False,
         ("r1.job", "unload_retract.mc1")),
    Case("slot_free", "single", "cell", ("cell", "unload_retracting"), "pal1.slot0", True,
         ("r1.job", "unload_retract.mc1")),
    Case("grasp_sensed.gB", "double", "cell", ("cell", "grasping_finished"), "r1.gB.grasp_ok",
         False, ("mc1.unclamp_req", False)),
    Case("gripper_open.gB", "double", "cell", ("cell", "releasing_on_pallet"), "r1.gB.open",
         False, ("r1.job", "place.0")),
    Case("fixture_empty", "double", "cell", ("cell", "unload_retracting"), "mc1.part_present",
         True, ("r1.job", "unload_retract.mc1")),
    # The machine's own interlocks (reported as mc1.<name>).
    Case("robot_clear", "single", "machine", ("cell", "cycle_starting"), "r1.in_zone.mc1", True,
         ("mc1.door_cmd", True)),
    Case("door_closed", "single", "machine", ("machine", "door_closing"), "mc1.door_closed",
         False, ("mc1.spindle_cmd", False)),
    Case("part_clamped", "single", "machine", ("machine", "door_closing"), "mc1.clamp_closed",
         False, ("mc1.spindle_cmd", False)),
    Case("spindle_stopped", "single", "machine", ("machine", "spindle_stopping"),
         "mc1.spindle_running", True, ("mc1.door_cmd", False)),
    Case("door_open", "single", "machine", ("machine", "door_opening"), "mc1.door_open", False,
         ("mc1.cycle_complete", False)),
    Case("clamp_closed", "single", "machine", ("machine", "clamping"), "mc1.clamp_closed", False,
         ("mc1.cycle_running", False)),
    Case("clamp_is_open", "single", "machine", ("machine", "unclamping"), "mc1.clamp_open", False,
         ("mc1.state", "unclamping")),
]


# Interlocks whose wait cannot be made by holding one signal from a state on: where their test is.
COVERED_ELSEWHERE = {
    ("cell", "single", "pick_plausible"):
        "test_controllers_faults.py::test_stuck_photo_eye_blocks_the_pick_and_alarms",
    ("cell", "single", "lost_gripper_open"):
        "test_controllers_faults.py::test_a_part_dropped_in_transfer_stops_the_robot_and_...",
}


def _id(c: Case) -> str:
    return f"{c.who}-{c.variant}-{c.interlock}"


def _sm(h: Harness, who: str):  # noqa: ANN202
    return h.cell.sm if who == "cell" else h.machine.sm


@pytest.mark.parametrize("case", CASES, ids=_id)
def test_waits_while_unmet_and_proceeds_when_met(case: Case) -> None:
    h = Harness(case.variant)
    if case.reach is not None:
        who, state = case.reach
        assert h.run_until(lambda x: _sm(x, who).state == state, 60.0), f"never reached {state}"
    t_on = h.t
    h.forcer.forces.append(Force(case.signal, case.value, t_on, t_on + case.hold_s))
    sm = _sm(h, case.who)
    wait0 = sm.wait_time_s[case.interlock]
    h.run_for(1.0)
    waiting_state = sm.state
    held_name, held_value = case.held
    placed_before = h.cell.places
    scans_waiting = 0
    wait1 = sm.wait_time_s[case.interlock]
    for _ in range(round((case.hold_s - 1.2) / SCAN_S)):
        scans_waiting += sm.waiting_for == case.interlock  # blocking during the coming scan
        h.step()
        assert sm.state == waiting_state
        assert h.image[held_name] == held_value
    assert sm.waiting_for == case.interlock
    assert scans_waiting * SCAN_S >= 1.0
    # the accumulated wait equals the scans counted as blocked at this interlock
    assert sm.wait_time_s[case.interlock] - wait1 == pytest.approx(scans_waiting * SCAN_S,
                                                                   abs=1e-6)
    assert sm.wait_time_s[case.interlock] >= wait0
    assert h.cell.places == placed_before
    # released: the controller moves on and the cell completes another part
    assert h.run_until(lambda x: sm.state != waiting_state, t_on + case.hold_s + 2.0)
    assert h.run_until(lambda x: x.cell.places > placed_before, h.t + 60.0)
    assert h.plant.violations == []


def test_every_interlock_of_every_table_has_a_case() -> None:
    covered = {(c.who, c.variant, c.interlock) for c in CASES} | set(COVERED_ELSEWHERE)
    covered |= {(w, "double", n) for w, v, n in covered if v == "single"}
    missing = []
    for variant in ("single", "double"):
        cell = CellController(CellConfig(variant=variant))
        machine = MachineController(MachineConfig())
        for who, sm in (("cell", cell.sm), ("machine", machine.sm)):
            used = {tr.on for tr in sm.table.transitions} | {
                g for tr in sm.table.transitions for g in tr.guards} | {
                g for tr in sm.table.transitions for a in tr.actions for g in sm.actions[a].guards}
            for name in sorted(used):
                cond = sm.conditions.get(name)
                if cond is not None and cond.interlock and (who, variant, name) not in covered:
                    missing.append((who, variant, name))
    assert missing == []
