"""Whole cycles of the single- and double-gripper cell against the fake plant.

The expected cycle times are the element times of the fake plant added along each variant's
critical path (the robot's serial work for the single gripper, the machine's loop for the double
gripper), plus at most two PLC scans of latency per step.
"""

from __future__ import annotations

import numpy as np
import pytest

from fakeplant import FakeTimes
from harness import SCAN_S, Harness

MACHINING_S = 8.0
RUN_S = 150.0


def _steady_cycle(h: Harness) -> float:
    """Mean time between placed parts after the first two (start-up) parts."""
    t = np.array(h.place_times())
    assert len(t) >= 5
    return float(np.mean(np.diff(t[2:])))


def _machine_cycle_s(ft: FakeTimes) -> float:
    """Cycle start to door open again: door close, machining, spindle run-down, door open."""
    return ft.door_s + MACHINING_S + ft.spindle_stop_s + ft.door_s


def _expected_single(ft: FakeTimes) -> tuple[float, int]:
    j = ft.jobs
    robot = (j["place_retract"] + j["pick"] + j["pick_retract"] + j["load"] + j["load_retract"]
             + j["unload"] + j["unload_retract"] + j["place"])
    grippers = 4 * ft.gripper_s  # close at pick, open in fixture, close at unload, open on pallet
    fixture = 2 * ft.clamp_s  # clamp after load, unclamp before unload
    return robot + grippers + fixture + _machine_cycle_s(ft), 17  # 17 steps on the path


def _expected_double(ft: FakeTimes) -> tuple[float, int]:
    j = ft.jobs
    swap = j["unload"] + j["unload_retract"] + j["load"] + j["load_retract"]
    return swap + 2 * ft.gripper_s + 2 * ft.clamp_s + _machine_cycle_s(ft), 11


def _hidden_s(ft: FakeTimes) -> float:
    """Robot work the double gripper does while the machine runs: place, then fetch the next."""
    j = ft.jobs
    return j["place"] + ft.gripper_s + j["place_retract"] + j["pick"] + ft.gripper_s \
        + j["pick_retract"]


@pytest.fixture(scope="module")
def runs() -> dict[str, Harness]:
    out = {}
    for variant in ("single", "double"):
        h = Harness(variant, n_slots=4, machining_time_s=MACHINING_S)
        h.run_for(RUN_S)
        out[variant] = h
    return out


@pytest.mark.parametrize("variant", ["single", "double"])
def test_cycle_runs_without_violations_and_accounts_for_every_part(
        runs: dict[str, Harness], variant: str) -> None:
    h = runs[variant]
    p, cell = h.plant, h.cell
    assert p.violations == []
    assert cell.places == p.parts_on_pallets() >= 6
    # a part can be in the fixture and in a gripper at once (seated, not yet released)
    in_cell = {g.holding.pid for g in p.grippers.values() if g.holding is not None}
    in_cell |= {p.fixture.pid} if p.fixture is not None else set()
    conveyor = [q.pid for q in p.queue] + ([p.at_pick.pid] if p.at_pick is not None else [])
    done = [q.pid for q in p.slots if q is not None] + [q.pid for x in p.pallets_done for q in x]
    assert sorted([*in_cell, *conveyor, *done]) == list(range(p.parts_released()))
    assert cell.picks - cell.places == len(in_cell)
    assert cell.loads >= cell.unloads >= cell.places


@pytest.mark.parametrize("variant", ["single", "double"])
def test_steady_cycle_time_equals_the_element_times_on_the_critical_path(
        runs: dict[str, Harness], variant: str) -> None:
    ft = FakeTimes()
    expected, steps = (_expected_single if variant == "single" else _expected_double)(ft)
    measured = _steady_cycle(runs[variant])
    assert expected <= measured <= expected + 2 * steps * SCAN_S


def test_double_gripper_is_shorter_by_the_robot_time_the_swap_hides(
        runs: dict[str, Harness]) -> None:
    ft = FakeTimes()
    # precondition: the robot's parallel work fits into the machine cycle (machine-bound cell)
    assert _hidden_s(ft) + ft.jobs["wait_machine"] < _machine_cycle_s(ft)
    saved = _steady_cycle(runs["single"]) - _steady_cycle(runs["double"])
    assert saved == pytest.approx(_hidden_s(ft), abs=6 * 2 * SCAN_S)


@pytest.mark.parametrize("variant", ["single", "double"])
def test_slots_are_filled_in_order(runs: dict[str, Harness], variant: str) -> None:
    h = runs[variant]
    jobs = [v for _, n, v in h.image.changes if n == "r1.job" and str(v).startswith("place.")]
    n = h.cfg.n_slots
    assert jobs == [f"place.{k % n}" for k in range(len(jobs))]


@pytest.mark.parametrize("variant", ["single", "double"])
def test_utilization_fractions_cover_the_run(runs: dict[str, Harness], variant: str) -> None:
    h = runs[variant]
    util = h.controllers.utilization(h.t)
    for dev in ("r1", "mc1", "cv1"):
        assert sum(util[dev].values()) == pytest.approx(1.0, abs=2 * SCAN_S / h.t)
    # machine busy = time in its cycle; one cycle per part, each _machine_cycle_s long
    cycles = h.machine.cycles_completed
    busy = util["mc1"]["busy"] * h.t
    assert busy == pytest.approx(cycles * _machine_cycle_s(FakeTimes()), abs=cycles * 0.05 + 11)


def test_double_gripper_keeps_the_machine_busier(runs: dict[str, Harness]) -> None:
    s = runs["single"].controllers.utilization(RUN_S)
    d = runs["double"].controllers.utilization(RUN_S)
    assert d["mc1"]["busy"] > s["mc1"]["busy"]
    assert d["r1"]["idle"] < s["r1"]["idle"]


def test_pallet_swap_is_hidden_when_shorter_than_the_cycle() -> None:
    h = Harness("single", n_slots=2, machining_time_s=2.0)
    h.run_for(100.0)
    assert h.plant.violations == []
    assert len(h.plant.pallets_done) >= 2
    assert all(len(p) == 2 for p in h.plant.pallets_done)
    assert h.cell.interlock_waits_s()["pallet_present"] == 0.0


def test_a_long_pallet_swap_makes_the_robot_wait_blocked() -> None:
    swap_s = 30.0
    h = Harness("single", n_slots=2, machining_time_s=2.0, times=FakeTimes(swap_s=swap_s))
    h.run_for(120.0)
    assert h.plant.violations == []
    waits = h.cell.interlock_waits_s()
    assert waits["pallet_present"] > 5.0
    # blocked robot time is the pallet waits (pallet_present and slot_free count as blocked)
    blocked = h.cell.time_by_category()["blocked"]
    assert blocked == pytest.approx(waits["pallet_present"] + waits["slot_free"], abs=1e-9)


def test_conveyor_stops_at_a_part_and_runs_after_the_pick() -> None:
    h = Harness("single", arrivals=[0.5 * i for i in range(40)])  # faster than the cell
    runs_with_part = 0
    prev_present = False
    for _ in range(round(60.0 / SCAN_S)):
        h.step()
        present, run = h.image["cv1.part_present"], h.image["cv1.run"]
        runs_with_part += bool(present and prev_present and run)
        prev_present = bool(present)
    assert runs_with_part == 0
    assert len(h.plant.queue) > 10  # parts accumulate behind the stop
    assert h.plant.violations == []
